"""Running a piece of thesis1 as user nobody, for the tests of permissions (root reads and
writes everything, so they need another user)."""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys

#: The command prefix that runs what follows as user nobody.
AS_NOBODY = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"]


@functools.cache
def why_nobody_cannot() -> str | None:
    """None when this process can run thesis1 as user nobody; else why not (the reason a test
    skips with)."""
    if os.geteuid() != 0:
        return "not root: cannot run a process as another user"
    if shutil.which("setpriv") is None:
        return "no setpriv(1) to run a process as another user"
    res = subprocess.run(AS_NOBODY + [sys.executable, "-c", "import thesis1.model"],
                         capture_output=True, text=True, cwd="/", timeout=120)
    if res.returncode != 0:
        last = (res.stderr.strip().splitlines() or ["(no message)"])[-1]
        return ("user nobody cannot run this interpreter or import thesis1 (a folder on the "
                f"way is not open to others, such as a checkout under mktemp -d's 0700): {last}")
    return None
