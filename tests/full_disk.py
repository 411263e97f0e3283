"""A really full disk for the tests of saving: a small tmpfs, filled to the last byte."""

from __future__ import annotations

import contextlib
import errno
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest


@contextlib.contextmanager
def full_tmpfs(kib: int = 256):
    """A tmpfs of ``kib`` KiB mounted on a new folder (mode 0755), yielded with a function
    that fills it to the last byte.  Skips where mounting is not permitted."""
    if not sys.platform.startswith("linux") or shutil.which("mount") is None:
        pytest.skip("a tmpfs needs Linux and mount(8)")
    where = Path(tempfile.mkdtemp(prefix="thesis1-full-", dir="/tmp"))
    where.chmod(0o755)
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k,mode=0755", "tmpfs",
                           str(where)], capture_output=True, text=True)
    if done.returncode != 0:
        where.rmdir()
        pytest.skip(f"cannot mount a tmpfs here (needs root): {done.stderr.strip()}")

    def fill() -> None:
        with open(where / "filler", "ab", buffering=0) as f:
            for block in (4096, 1):
                with contextlib.suppress(OSError):
                    while True:
                        f.write(b"\0" * block)
        # the disk is full: not one more byte goes in
        with pytest.raises(OSError) as e, open(where / "probe", "wb", buffering=0) as probe:
            probe.write(b"x" * 4096)
        assert e.value.errno == errno.ENOSPC
        (where / "probe").unlink(missing_ok=True)

    try:
        yield where, fill
    finally:
        subprocess.run(["umount", str(where)], check=False)
        where.rmdir()
