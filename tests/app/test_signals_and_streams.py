"""Real processes (issue 23 §3): Ctrl-C in the first moments of any command is one line and
exit 130; SIGTERM and SIGHUP end the app's engine process and give the terminal back; a
terminal that hangs up ends the app (129) and its engine; the app draws on the terminal when
stderr is a file.

The commands run as ``python -S <venv>/bin/thesis1`` with the worktree and site-packages on
PYTHONPATH: what an installed (not editable) thesis1 does.  An editable install's own import
hook runs in ``site`` before any line of thesis1 can, so an interrupt there is Python's."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import pytest

from tests.pilot_helpers import big_robust_model, copy_models
from tests.thesis_data import MODELS_TOML

ROOT = Path(__file__).resolve().parents[2]
THESIS1 = Path(sys.executable).with_name("thesis1")
PYTHONPATH = os.pathsep.join([str(ROOT), sysconfig.get_paths()["purelib"],
                              sysconfig.get_paths()["platlib"]])
COMMAND = [sys.executable, "-S", str(THESIS1)]
ENV = {**os.environ, "PYTHONPATH": PYTHONPATH}


# -- Ctrl-C at start --------------------------------------------------------------------------

def _importing_numpy(pid: int, seconds: float = 60.0) -> None:
    """Until ``pid`` has numpy's extension mapped: thesis1's first lines have run (numpy is
    imported by a command, never before), the imports that take the first 0.1–0.4 s go on."""
    deadline = time.monotonic() + seconds
    while True:
        try:
            if "_multiarray_umath" in Path(f"/proc/{pid}/maps").read_text():
                return
        except OSError:
            pass
        assert time.monotonic() < deadline, "numpy was never imported"
        time.sleep(0.002)


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs /proc")
@pytest.mark.parametrize("delay", [0.0, 0.02, 0.05, 0.1, 0.2, 0.3])
def test_ctrl_c_in_the_first_moments_of_a_batch_command_is_one_line(delay):
    p = subprocess.Popen([*COMMAND, "run", str(MODELS_TOML), "--format", "json"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    _importing_numpy(p.pid)
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    if p.returncode == 0:
        pytest.skip(f"the run had finished within {delay} s")
    assert (p.returncode, err) == (130, b"thesis1: interrupted\n")


#: A child that runs ``thesis1 run … --format json`` with Ctrl-C pressed at the moment orjson's
#: native module, being initialised, imports one of its Python modules (uuid).
_CTRL_C_IN_ORJSON_INIT = """
import os, signal, sys

class CtrlC:
    def find_spec(self, name, path=None, target=None):
        if name == "uuid" and "orjson" in sys.modules:      # orjson's package is importing
            sys.meta_path.remove(self)
            os.kill(os.getpid(), signal.SIGINT)
        return None

sys.meta_path.insert(0, CtrlC())
from thesis1.cli import main
sys.exit(main(["run", sys.argv[1], "--format", "json"]))
"""


def test_ctrl_c_while_a_native_module_initialises_is_one_line_not_a_crash():
    """Ctrl-C as orjson's native module initialises (it imports uuid and json from its C
    init): one line and exit 130.  A KeyboardInterrupt raised inside that init crashed the
    process (SIGSEGV, no line) when orjson was first imported by the JSON writer, after Ctrl-C
    had become a KeyboardInterrupt; batch commands now import it with numpy, while Ctrl-C
    still ends the process at once."""
    p = subprocess.run([sys.executable, "-S", "-c", _CTRL_C_IN_ORJSON_INIT, str(MODELS_TOML)],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV, timeout=60)
    assert (p.returncode, p.stderr) == (130, b"thesis1: interrupted\n")


class Pty:
    """The app on a terminal of its own (a pty, 120×40: stdin, stdout and, unless told
    otherwise, stderr), read and typed into through the master side."""

    def __init__(self, args, cwd, stderr=None, command=COMMAND) -> None:
        import fcntl
        import struct
        import termios

        self.master, slave = os.openpty()
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))
        def controlling_terminal():         # in the child, after setsid: the pty is its
            fcntl.ioctl(0, termios.TIOCSCTTY, 0)    # terminal (ctrl+c there is SIGINT)

        self.process = subprocess.Popen([*command, *args], stdin=slave, stdout=slave,
                                        stderr=stderr if stderr is not None else slave,
                                        cwd=cwd, env={**ENV, "TERM": "xterm-256color"},
                                        start_new_session=True,
                                        preexec_fn=controlling_terminal)
        os.close(slave)
        self.written = b""

    def read_until(self, wanted: bytes, seconds: float = 60.0) -> bytes:
        """Everything written so far, once ``wanted`` is in it (or the program has ended)."""
        import select

        deadline = time.monotonic() + seconds
        while wanted not in self.written:
            left = deadline - time.monotonic()
            assert left > 0, self.written[-500:]
            ready, _, _ = select.select([self.master], [], [], left)
            if ready:
                try:
                    chunk = os.read(self.master, 65536)
                except OSError:
                    break
                if not chunk:
                    break
                self.written += chunk
        return self.written

    def wait(self, seconds: float = 30.0) -> int:
        """The exit status, reading what it writes meanwhile (a full pty would block it)."""
        import select

        deadline = time.monotonic() + seconds
        while self.process.poll() is None:
            left = deadline - time.monotonic()
            assert left > 0, f"still running after {seconds:g} s: {self.written[-300:]!r}"
            ready, _, _ = select.select([self.master], [], [], min(left, 0.1))
            if ready:
                try:
                    chunk = os.read(self.master, 65536)
                except OSError:
                    chunk = b""
                self.written += chunk
        self._drain()
        return self.process.returncode

    def _drain(self) -> None:
        import select

        while select.select([self.master], [], [], 0.2)[0]:
            try:
                chunk = os.read(self.master, 65536)
            except OSError:
                return
            if not chunk:
                return
            self.written += chunk

    def type(self, data: bytes) -> None:
        os.write(self.master, data)

    def hang_up(self, seconds: float = 10.0) -> int:
        """Close the terminal (the master side: what sshd does when an SSH session drops —
        the kernel hangs the terminal up, SIGHUP and SIGCONT to the app); the exit status,
        once the app has ended.  One that outlives its terminal by ``seconds`` (a deadline,
        not a speed) is killed and the test fails."""
        os.close(self.master)
        self.master = None
        try:
            return self.process.wait(seconds)
        except subprocess.TimeoutExpired:
            self.kill()
            pytest.fail(f"the app (pid {self.process.pid}: it, or the shell it runs under) "
                        f"outlived its terminal: still running {seconds:g} s after it hung "
                        f"up; killed with SIGKILL")

    def kill(self) -> None:
        """SIGKILL to the process and to what it started (its session's process group: a
        shell's child too)."""
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.process.pid, signal.SIGKILL)
        self.process.wait()

    def close(self) -> None:
        if self.process.poll() is None:
            self.kill()
        self.process.wait()
        if self.master is not None:
            os.close(self.master)


def _checking_the_file(pid: int, seconds: float = 60.0) -> None:
    """Until the app's start has forked the child that checks its file (numpy is imported
    there, not by the app before its first frame): thesis1's first lines have run, the
    imports of Textual go on."""
    deadline = time.monotonic() + seconds
    while not _children(pid):
        assert time.monotonic() < deadline, "the file's check never started"
        time.sleep(0.002)


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc")
@pytest.mark.parametrize("delay", [0.0, 0.05, 0.1, 0.2, 0.3])
def test_ctrl_c_while_the_app_starts_is_one_line(tmp_path, delay):
    """Ctrl-C typed on the app's terminal while it starts: one line and 130 — or, once the
    app runs (the terminal raw), a key of the app's, not a signal."""
    path = copy_models(tmp_path)
    app = Pty([path.name, "--model", "III"], tmp_path)
    try:
        _checking_the_file(app.process.pid)
        time.sleep(delay)
        app.type(b"\x03")
        app.read_until(b"\x1b[?1049h", seconds=60)    # the app came up, or it had ended
        if app.process.poll() is None and b"\x1b[?1049h" in app.written:
            pytest.skip(f"the app was up within {delay} s: ctrl+c is its key there")
        assert app.wait() == 130
        assert b"Traceback" not in app.written
        assert app.written.replace(b"^C", b"").strip() == b"thesis1: interrupted"
    finally:
        app.close()


# -- SIGTERM, SIGHUP: the engine ended, the terminal given back ---------------------------------

def _children(pid: int) -> set[int]:
    """The processes whose parent is ``pid`` (every thread's children)."""
    out: set[int] = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out |= {int(c) for c in (task / "children").read_text().split()}
        except OSError:
            pass
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _computing_app(tmp_path) -> Pty:
    """The app on a model whose robust placement takes seconds (skipped without /proc, where
    the engine's processes cannot be seen)."""
    if not Path("/proc/self/task").exists():
        pytest.skip("needs /proc to see the engine's process")
    src = big_robust_model(tmp_path)
    return Pty([src.name, "--model", "big"], tmp_path)


def _engine_started(app) -> list:
    """The engine's processes, once the app says it computes and they run (60 s at most)."""
    app.read_until(b"computing")
    deadline = time.monotonic() + 60
    while not (engine := _engine_runs(app.process.pid)):
        assert time.monotonic() < deadline, "no engine process"
        time.sleep(0.05)
    return engine


def _engine_ended(engine: list) -> None:
    """Every one of the engine's processes gone within 5 s."""
    deadline = time.monotonic() + 5
    while any(_alive(c) for c in engine):
        assert time.monotonic() < deadline, f"engine process left: {engine}"
        time.sleep(0.05)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_ends_the_engine_and_gives_the_terminal_back(tmp_path, sig):
    app = _computing_app(tmp_path)
    try:
        engine = _engine_started(app)
        on = app.read_until(b"\x1b[?1049h")
        assert b"\x1b[?1000h" in on and b"\x1b[?25l" in on    # mouse on, cursor hidden
        mark = len(app.written)
        os.kill(app.process.pid, sig)
        assert app.wait(10) == 128 + sig
        _engine_ended(engine)
        after = app.written[mark:]
        # Textual's driver stop: mouse reporting off, the main screen back, the cursor shown
        for sequence in (b"\x1b[?1000l", b"\x1b[?1003l", b"\x1b[?1006l", b"\x1b[?1049l",
                         b"\x1b[?25h"):
            assert sequence in after, sequence
        tail = after[after.rindex(b"\x1b[?1049l"):]
        assert b"\x1b[?1049h" not in tail and b"\x1b[?1000h" not in tail
        assert after.rstrip().endswith(
            f"thesis1: ended by {signal.Signals(sig).name}".encode())
    finally:
        app.close()


def test_the_app_ends_when_its_terminal_hangs_up_while_it_draws(tmp_path):
    """The terminal closed as keys for an edit come, while the app draws its first run: exit
    status 129 (as SIGHUP), and the edit, not saved, written nowhere.  (The hang this checks
    for came about nearly every time, timing permitting: twice.)"""
    path = copy_models(tmp_path)
    before = path.read_bytes()
    for attempt in range(2):
        app = Pty([path.name, "--model", "III"], tmp_path)
        try:
            app.read_until(b"CLEARANCE")
            app.type(b"6\r\x7f600001\r")
            assert app.hang_up() == 128 + signal.SIGHUP
        finally:
            app.close()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.toml"]


def test_the_app_ends_when_its_terminal_hangs_up_without_a_sighup(tmp_path):
    """The app under a shell that ignores SIGHUP and passes none on (the kernel signals the
    session's leader only): the terminal closed, the app still ends, with 129, as a hang-up
    ends it — it sees the terminal gone itself."""
    path = copy_models(tmp_path)
    shell = ["sh", "-c", 'trap "" HUP; "$@"; echo $? > status', "sh", *COMMAND]
    app = Pty([path.name, "--model", "III"], tmp_path, command=shell)
    try:
        app.read_until(b"ABMAT")
        assert app.hang_up() == 0                    # the shell's own status (its echo)
        assert (tmp_path / "status").read_text() == f"{128 + signal.SIGHUP}\n"
    finally:
        app.close()


def test_a_hang_up_ends_the_engine_too(tmp_path):
    """The terminal closed while the engine computes in its process: 129, and no engine
    process left."""
    app = _computing_app(tmp_path)
    try:
        engine = _engine_started(app)
        assert app.hang_up() == 128 + signal.SIGHUP
        _engine_ended(engine)
    finally:
        app.close()


def _engine_runs(pid: int) -> set[int]:
    """The app's engine processes: its own children and its forkserver's (each run is forked
    by the server), but neither the server nor the resource tracker themselves."""
    out = set()
    for child in _children(pid):
        try:
            cmd = Path(f"/proc/{child}/cmdline").read_bytes()
        except OSError:
            continue
        if b"forkserver" in cmd:
            out |= _children(child)
        elif b"resource_tracker" not in cmd:
            out.add(child)
    return out


# -- stderr to a file ---------------------------------------------------------------------------

def test_the_app_draws_on_the_terminal_when_stderr_is_a_file(tmp_path):
    """``thesis1 m.toml 2> log`` on a terminal (stdin and stdout a pty): the app is drawn
    there, q ends it with 0, and the log holds nothing of the screen."""
    path = copy_models(tmp_path)
    with open(tmp_path / "log", "wb") as log:
        app = Pty([path.name, "--model", "III"], tmp_path, stderr=log)
    try:
        drawn = app.read_until(b"CLEARANCE")
        assert b"\x1b[?1049h" in drawn                 # the alternate screen, on the terminal
        app.type(b"q")
        app.read_until(b"\x1b[?1049l")                 # and left again
        assert app.wait() == 0
    finally:
        app.close()
    assert (tmp_path / "log").read_bytes() == b""
