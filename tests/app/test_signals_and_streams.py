"""Real processes (issue 23 §3): Ctrl-C in the first moments of any command is one line and
exit 130; SIGTERM and SIGHUP end the app's engine process and give the terminal back; the app
draws on the terminal when stderr is a file.

The commands run as ``python -S <venv>/bin/thesis1`` with the worktree and site-packages on
PYTHONPATH: what an installed (not editable) thesis1 does.  An editable install's own import
hook runs in ``site`` before any line of thesis1 can, so an interrupt there is Python's."""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import numpy as np
import pytest

from pilot_helpers import Tmux, copy_models
from thesis_data import MODELS_TOML

ROOT = Path(__file__).resolve().parents[2]
THESIS1 = Path(sys.executable).with_name("thesis1")
PYTHONPATH = os.pathsep.join([str(ROOT), sysconfig.get_paths()["purelib"],
                              sysconfig.get_paths()["platlib"]])
COMMAND = [sys.executable, "-S", str(THESIS1)]
ENV = {**os.environ, "PYTHONPATH": PYTHONPATH}


def _shell_command(*args: str) -> str:
    return "exec env PYTHONPATH=" + shlex.quote(PYTHONPATH) + " " + " ".join(
        shlex.quote(a) for a in [*COMMAND, *args])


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


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs /proc")
def test_ctrl_c_while_the_app_starts_is_one_line(tmp_path):
    path = copy_models(tmp_path)
    outcomes = []
    for k, delay in enumerate((0.0, 0.05, 0.1, 0.2, 0.3)):
        term = Tmux(_shell_command(path.name, "--model", "III"), tmp_path)
        raw = tmp_path / f"raw{k}"
        try:
            term.record(raw)
            _importing_numpy(term.pane_pid())
            time.sleep(delay)
            term.send("C-c")
            deadline = time.monotonic() + 60
            while not term.dead() and "ABMAT" not in term.screen():
                assert time.monotonic() < deadline, term.screen()
                time.sleep(0.02)
            if term.dead():
                assert term.status() == "130"
                written = raw.read_bytes()
                assert b"Traceback" not in written
                assert written.rstrip().endswith(b"thesis1: interrupted"), written[-300:]
                outcomes.append("interrupted")
            else:                       # the app was up: ctrl+c is a key there, not a signal
                outcomes.append("running")
        finally:
            term.close()
    assert "interrupted" in outcomes


# -- SIGTERM, SIGHUP: the engine ended, the terminal given back ---------------------------------

def _big_robust(tmp_path, n=60, m=3):
    """A 60-state model with robust placement: Tits–Yang runs for many seconds in the engine's
    process."""
    rng = np.random.default_rng(1)
    A, B = rng.standard_normal((n, n)).round(3), rng.standard_normal((n, m)).round(3)

    def rows(M):
        return "[" + ", ".join("[" + ", ".join(repr(float(x)) for x in r) + "]"
                               for r in M) + "]"

    poles = [-(1 + 0.5 * k) for k in range(n)]
    src = tmp_path / "big.toml"
    src.write_text(f'[[model]]\nname = "big"\nA = {rows(A)}\nB = {rows(B)}\n'
                   f'poles = {poles}\nmethod = "robust"\n')
    return src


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


def _flags(term: Tmux) -> dict[str, str]:
    """The terminal's modes as tmux keeps them for the pane."""
    names = ["alternate_on", "mouse_any_flag", "mouse_button_flag", "mouse_standard_flag",
             "mouse_sgr_flag"]
    values = term.tmux("display-message", "-p", " ".join(f"#{{{n}}}" for n in names)).split()
    return dict(zip(names, values))


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_ends_the_engine_and_gives_the_terminal_back(tmp_path, sig):
    if not Path("/proc/self/task").exists():
        pytest.skip("needs /proc to see the engine's process")
    src = _big_robust(tmp_path)
    term = Tmux(_shell_command(src.name, "--model", "big"), tmp_path)
    try:
        pid = term.pane_pid()
        term.wait_for(lambda s: "computing" in s and " s" in s.split("computing")[-1][:12],
                      what="the engine computing for over a second")
        deadline = time.monotonic() + 30
        while not (engine := _children(pid)):
            assert time.monotonic() < deadline, "no engine process"
            time.sleep(0.05)
        # the terminal as the app holds it: alternate screen, mouse on
        assert _flags(term)["alternate_on"] == "1" and _flags(term)["mouse_any_flag"] == "1"
        raw = tmp_path / "raw"
        term.record(raw)
        os.kill(pid, sig)
        deadline = time.monotonic() + 10
        while not term.dead():
            assert time.monotonic() < deadline, "the app did not end"
            time.sleep(0.05)
        assert term.status() == str(128 + sig)
        deadline = time.monotonic() + 5
        while any(_alive(c) for c in engine):
            assert time.monotonic() < deadline, f"engine process left: {engine}"
            time.sleep(0.05)
        assert _flags(term) == {"alternate_on": "0", "mouse_any_flag": "0",
                                "mouse_button_flag": "0", "mouse_standard_flag": "0",
                                "mouse_sgr_flag": "0"}
        written = raw.read_bytes()
        assert f"thesis1: ended by {signal.Signals(sig).name}".encode() in written
        # Textual's driver stop: mouse reporting off, the main screen back, the cursor shown
        for sequence in (b"\x1b[?1000l", b"\x1b[?1003l", b"\x1b[?1006l", b"\x1b[?1049l",
                         b"\x1b[?25h"):
            assert sequence in written, sequence
    finally:
        term.close()


# -- stderr to a file ---------------------------------------------------------------------------

def test_the_app_draws_on_the_terminal_when_stderr_is_a_file(tmp_path):
    path = copy_models(tmp_path)
    log = tmp_path / "log"
    term = Tmux(_shell_command(path.name, "--model", "III") + " 2> log", tmp_path)
    try:
        term.wait_for(lambda s: "ABMAT" in s and "CLEARANCE" in s, what="the app on the terminal")
        term.send("q")
        deadline = time.monotonic() + 20
        while not term.dead():
            assert time.monotonic() < deadline, "q did not end the app"
            time.sleep(0.05)
        assert term.status() == "0"
    finally:
        term.close()
    assert log.read_bytes() == b""
