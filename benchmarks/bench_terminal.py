"""Benchmark (not a test): the app in a real terminal — tmux at 120×40 on Model III — timed from
a key to what the terminal shows, read back with ``tmux capture-pane``.

    python benchmarks/bench_terminal.py [--repeat 3] [--size 120x40] [--model III] [--code DIR]
                                        [--start-only [--baseline DIR]]

What is timed, each the same way (send the keys with ``tmux send-keys``, poll ``capture-pane``
every ~5 ms until the screen differs from the one before the key, then until it has not changed
for :data:`QUIET` seconds):

* **start**: ``thesis1 FILE --model III`` launched → the first screen showing the stage bar
  (``ABMAT``), and → the screen settled;
* **edit on RUN2**: on RUN2 (three plotext panels), parameter 3 (clearance) switched between
  0.0004 and 0.0009 as a user does it (``3``, enter, the number, enter): from the last enter
  → the first change on the screen, and → settled (the panels drawn);
* **edit on ABMAT**: the same edit with the view on ABMAT (no plot), for scale;
* **bare redraw**: ``?`` (the help screen: Textual redraws, thesis1 computes nothing) → the
  first change; escape closes it;
* **engine alone**: ``thesis1.stages.run`` on the same model in this process (median);
* **bare Textual app**: a Textual app of a DataTable (40 rows, the stage names in its header)
  and a footer, started the same way, interleaved with the app's starts — the floor the
  app's start is compared with (≤ 1.3× is the aim).  ``--start-only`` times only these two
  starts (interleaved, ``--repeat`` rounds) and prints their ratio and the machine's load;
  ``--baseline DIR`` adds another checkout's app to the same rounds (before and after).

The ratio the issue asks for is *edit on RUN2, first change* ÷ *bare redraw, first change*.
A capture costs a few milliseconds (a tmux client process), so both sides of a ratio carry
the same polling error.  Needs tmux; the app is the installed ``thesis1`` of this venv.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: A screen that has not changed for this long is settled.
QUIET = 0.5
#: Give up waiting for a change after this long.
TIMEOUT = 20.0
SESSION = f"thesis1-bench-{os.getpid()}"
#: A tmux server of the benchmark's own (``tmux -L``), apart from any other tmux on the
#: machine; a session that only sleeps keeps it alive between the timed sessions (a server
#: whose last session is killed exits, and a new session started meanwhile fails with
#: "server exited unexpectedly").
SOCKET = SESSION
KEEPER = f"{SESSION}-keep"


def _tmux(*args: str) -> str:
    return subprocess.run(["tmux", "-L", SOCKET, *args], check=True, capture_output=True,
                          text=True).stdout


def _kill(session: str = SESSION) -> None:
    subprocess.run(["tmux", "-L", SOCKET, "kill-session", "-t", session], capture_output=True,
                   check=False)


def _server() -> None:
    """Start the benchmark's tmux server, with the session that keeps it alive."""
    _tmux("new-session", "-d", "-s", KEEPER, "sleep 86400")


def compiled(code: str | None) -> Path:
    """Byte-compile the thesis1 package the app will import (``code``'s, else the installed
    one), so that every start reads its ``.pyc`` files — with PYTHONDONTWRITEBYTECODE set (or
    a fresh checkout) each start would compile the sources again; returns the package's
    folder."""
    env = dict(os.environ, **({"PYTHONPATH": code} if code else {}))
    where = "import os, thesis1; print(os.path.dirname(thesis1.__file__))"
    folder = Path(subprocess.run([sys.executable, "-c", where], env=env, check=True, cwd="/",
                                 capture_output=True, text=True).stdout.strip())
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(folder)], check=True,
                   capture_output=True)
    return folder


def capture() -> str:
    return _tmux("capture-pane", "-p", "-t", SESSION)


def send(*keys: str) -> None:
    _tmux("send-keys", "-t", SESSION, *keys)


def watch(before: str, t0: float, until=None) -> tuple[float, float, str]:
    """(first change, settled) in seconds after ``t0``, and the settled screen: the first
    capture that differs from ``before`` (and satisfies ``until``, when given), then the last
    change before the screen stays the same for :data:`QUIET`."""
    first = None
    screen = before
    changed_at = None
    while True:
        now = time.perf_counter()
        if now - t0 > TIMEOUT:
            raise TimeoutError(f"no change within {TIMEOUT} s")
        text = capture()
        now = time.perf_counter()
        if first is None:
            if text != before and (until is None or until(text)):
                first = changed_at = now
                screen = text
        elif text != screen:
            screen, changed_at = text, now
        elif now - changed_at >= QUIET:
            return first - t0, changed_at - t0, screen
        time.sleep(0.004)


def settle() -> str:
    """Wait until the screen has not changed for :data:`QUIET`; return it."""
    screen, since = capture(), time.perf_counter()
    while time.perf_counter() - since < QUIET:
        time.sleep(0.01)
        text = capture()
        if text != screen:
            screen, since = text, time.perf_counter()
    return screen


def pane_cpu() -> float | None:
    """CPU seconds (user + system) the pane's program has used so far, its waited-for children
    included (the app's check of its file in a child process): from /proc, the first process
    under the pane that is not a shell or ``env``; None where /proc cannot tell."""
    try:
        todo = [int(_tmux("display-message", "-p", "-t", SESSION, "#{pane_pid}").strip())]
        while todo:
            pid = todo.pop(0)
            stat = Path(f"/proc/{pid}/stat").read_text()
            comm = stat[stat.index("(") + 1:stat.rindex(")")]
            if comm not in ("sh", "bash", "dash", "env"):
                fields = stat[stat.rindex(")") + 2:].split()
                return sum(int(x) for x in fields[11:15]) / os.sysconf("SC_CLK_TCK")
            for task in Path(f"/proc/{pid}/task").glob("*"):
                todo += [int(c) for c in (task / "children").read_text().split()]
    except (OSError, ValueError, subprocess.CalledProcessError):
        return None
    return None


def first_screen(t0: float, cpu: list[float] | None) -> tuple[float, float]:
    """(first screen showing "ABMAT", settled) after ``t0``; the program's CPU time when the
    first screen is seen appended to ``cpu``."""
    def seen(screen: str) -> bool:
        if "ABMAT" not in screen:
            return False
        if cpu is not None:
            took = pane_cpu()
            if took is not None:
                cpu.append(took)
        return True

    first, settled, _ = watch("", t0, until=seen)
    return first, settled


def start(size: tuple[int, int], model: str, code: str | None = None,
          cpu: list[float] | None = None) -> tuple[float, float]:
    exe = Path(sys.executable).with_name("thesis1")
    cmd = f"{exe} {ROOT / 'data' / 'models.toml'} --model {model}"
    if code:                                     # another checkout's thesis1, same venv
        cmd = f"env PYTHONPATH={code} {cmd}"
    t0 = time.perf_counter()
    _tmux("new-session", "-d", "-s", SESSION, "-x", str(size[0]), "-y", str(size[1]), cmd)
    return first_screen(t0, cpu)


BARE_APP = """
from textual.app import App
from textual.widgets import DataTable, Footer

class Bare(App):
    def compose(self):
        yield DataTable()
        yield Footer()

    def on_mount(self):
        table = self.query_one(DataTable)
        table.add_columns("ABMAT", "EIGEN", "RUN1", "COM", "TMAT", "GAIN", "RUN2")
        for i in range(40):
            table.add_row(*[f"{i * k:.6e}" for k in range(7)])

Bare().run()
"""


def start_bare(size: tuple[int, int], folder: Path, cpu: list[float] | None = None) -> float:
    """A bare Textual app (a DataTable) launched → its first screen."""
    script = folder / "bare_app.py"
    script.write_text(BARE_APP)
    t0 = time.perf_counter()
    _tmux("new-session", "-d", "-s", SESSION, "-x", str(size[0]), "-y", str(size[1]),
          f"{sys.executable} {script}")
    try:
        first, _ = first_screen(t0, cpu)
    finally:
        _kill()
    return first


def goto(stage: str) -> None:
    """Step with ``n``/``p`` until the stage bar brackets ``stage``."""
    for _ in range(30):
        screen = settle()
        bar = screen.splitlines()[0] if screen else ""
        if f"[{stage}" in bar:
            return
        names = [w.strip("[]!✗ ") for w in bar.split("·")]
        here = next((i for i, w in enumerate(bar.split("·")) if "[" in w), 0)
        want = names.index(stage) if stage in names else len(names) - 1
        send("n" if want > here else "p")
    raise RuntimeError(f"could not reach {stage}")


def edit(value: str) -> tuple[float, float]:
    """Parameter 3 set to ``value``: from the last enter to the first change / settled."""
    send("3")
    settle()
    send("Enter")
    settle()
    send(*value)
    before = settle()
    t0 = time.perf_counter()
    send("Enter")
    first, settled, _ = watch(before, t0)
    return first, settled


def bare_redraw() -> float:
    before = settle()
    t0 = time.perf_counter()
    send("?")
    first, _, _ = watch(before, t0)
    send("Escape")
    settle()
    return first


def engine_alone(model: str, repeat: int) -> float:
    from thesis1.model import bundled_models_path, load_models
    from thesis1.stages import run

    m = next(x for x in load_models(bundled_models_path()) if x.name == model)
    run(m)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        run(m)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _ms(xs: list[float]) -> str:
    return (f"median {statistics.median(xs) * 1e3:6.0f} ms (min {min(xs) * 1e3:.0f}, "
            f"max {max(xs) * 1e3:.0f}; {len(xs)} runs)")


def starts_only(size: tuple[int, int], args) -> None:
    """The app's start against the bare Textual app's (and, with ``--baseline DIR``, another
    checkout's app), interleaved — each round starts them in another order — with the load
    average before and after.  The ratio is given two ways: of the medians, and the median
    of each round's own ratio (the load moves between rounds; within one it is shared)."""
    import tempfile

    folder = Path(tempfile.mkdtemp(prefix="thesis1-bench-"))
    load = os.getloadavg()
    runs: dict[str, list[float]] = {"app": [], "bare": [], "baseline": []}
    cpu: dict[str, list[float]] = {k: [] for k in runs}
    kinds = ["app", "bare"] + (["baseline"] if args.baseline else [])
    for i in range(args.repeat):
        order = kinds[i % len(kinds):] + kinds[:i % len(kinds)]
        for kind in (order if i % 2 == 0 else order[::-1]):
            if kind == "bare":
                runs["bare"].append(start_bare(size, folder, cpu["bare"]))
                continue
            try:
                first, _ = start(size, args.model, args.code if kind == "app" else args.baseline,
                                 cpu[kind])
                runs[kind].append(first)
            finally:
                _kill()
    w, h = size
    after = os.getloadavg()
    print(f"terminal {w}×{h}, Model {args.model}" + (f", code from {args.code}" if args.code
                                                     else "") +
          f"; load average {load[0]:.2f} before, {after[0]:.2f} after ({os.cpu_count()} cores)")
    bare = runs["bare"]
    for kind, label in (("app", "start → first screen           "),
                        ("baseline", f"baseline ({args.baseline}) → first screen")):
        xs = runs[kind]
        if not xs:
            continue
        rounds = statistics.median(x / b for x, b in zip(xs, bare))
        print(f"{label}  {_ms(xs)}  ({statistics.median(xs) / statistics.median(bare):.2f}× "
              f"a bare Textual app; by rounds {rounds:.2f}×)")
    print(f"bare Textual app → first screen  {_ms(bare)}")
    if cpu["bare"] and cpu["app"]:
        b = statistics.median(cpu["bare"])
        print("CPU time to the first screen (the program and its waited-for children, "
              "/proc; 10 ms ticks): " + ", ".join(
                  f"{k} {statistics.median(v) * 1e3:.0f} ms ({statistics.median(v) / b:.2f}×)"
                  for k, v in cpu.items() if v))
    print("raw ms: " + json.dumps({k: [round(x * 1e3, 1) for x in v] for k, v in runs.items()
                                   if v}))
    print("raw CPU ms: " + json.dumps({k: [round(x * 1e3) for x in v] for k, v in cpu.items()
                                       if v}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3,
                    help="sessions (each: 4 edits on RUN2, 2 on ABMAT, 6 help redraws)")
    ap.add_argument("--size", default="120x40")
    ap.add_argument("--model", default="III")
    ap.add_argument("--code", help="run the app from this checkout (PYTHONPATH), e.g. an "
                    "extract of main, to compare before and after in one session")
    ap.add_argument("--start-only", action="store_true",
                    help="time only the app's start against the bare Textual app's")
    ap.add_argument("--baseline", help="with --start-only: also time the app of this checkout "
                    "(PYTHONPATH) in the same rounds, e.g. an extract of main")
    args = ap.parse_args()
    if not shutil.which("tmux"):
        sys.exit("bench_terminal: needs tmux")
    size = tuple(int(v) for v in args.size.split("x"))
    print(f"thesis1 from {compiled(args.code)} (byte-compiled)")
    if args.baseline:
        print(f"baseline thesis1 from {compiled(args.baseline)} (byte-compiled)")
    _server()
    try:
        if args.start_only:
            starts_only(size, args)
        else:
            sessions(size, args)
    finally:
        _kill(KEEPER)                       # the server ends with its last session
        socket = Path(os.environ.get("TMUX_TMPDIR", "/tmp")) / f"tmux-{os.getuid()}" / SOCKET
        socket.unlink(missing_ok=True)


def sessions(size: tuple[int, int], args) -> None:
    """The full benchmark: starts, edits on RUN2 and ABMAT, bare redraws, the engine alone."""
    starts, start_settled, bare_starts = [], [], []
    import tempfile

    folder = Path(tempfile.mkdtemp(prefix="thesis1-bench-"))
    run2_first, run2_settled, abmat_first, abmat_settled, bare = [], [], [], [], []
    values = ("0.0004", "0.0009")
    for i in range(args.repeat):
        bare_starts.append(start_bare(size, folder))     # interleaved with the app's
        try:
            first, settled = start(size, args.model, args.code)
            starts.append(first)
            start_settled.append(settled)
            goto("RUN2")
            for k in range(4):
                f, s = edit(values[k % 2])
                run2_first.append(f)
                run2_settled.append(s)
                bare.append(bare_redraw())
            goto("ABMAT")
            for k in range(2):
                f, s = edit(values[k % 2])
                abmat_first.append(f)
                abmat_settled.append(s)
                bare.append(bare_redraw())
        finally:
            _kill()
        print(f"  round {i + 1}/{args.repeat} done", file=sys.stderr)
    engine = engine_alone(args.model, 9)
    w, h = size
    b = statistics.median(bare)
    print(f"terminal {w}×{h}, Model {args.model}, tmux capture-pane polling"
          + (f", code from {args.code}" if args.code else "") + ":")
    print(f"start → first screen             {_ms(starts)}  "
          f"({statistics.median(starts) / statistics.median(bare_starts):.2f}× a bare Textual "
          f"app)")
    print(f"bare Textual app → first screen  {_ms(bare_starts)}")
    print(f"start → settled                  {_ms(start_settled)}")
    print(f"edit on RUN2 → first change      {_ms(run2_first)}  "
          f"({statistics.median(run2_first) / b:.2f}× the bare redraw)")
    print(f"edit on RUN2 → settled (plots)   {_ms(run2_settled)}  (settled = last change; "
          f"{QUIET * 1e3:.0f} ms quiet after it)")
    print(f"edit on ABMAT → first change     {_ms(abmat_first)}  "
          f"({statistics.median(abmat_first) / b:.2f}× the bare redraw)")
    print(f"edit on ABMAT → settled          {_ms(abmat_settled)}")
    print(f"bare redraw (? help) → change    {_ms(bare)}")
    print(f"engine alone (stages.run)        median {engine * 1e3:6.1f} ms")
    raw = {"start": starts, "bare_start": bare_starts, "run2_first": run2_first, "run2_settled": run2_settled,
           "abmat_first": abmat_first, "abmat_settled": abmat_settled, "bare": bare}
    print("raw ms: " + json.dumps({k: [round(x * 1e3, 1) for x in v] for k, v in raw.items()}))


if __name__ == "__main__":
    main()
