"""Shared by the benchmarks: timing (medians of repetitions) and the machine they ran on."""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable, Sequence

ROOT = Path(__file__).resolve().parent.parent
MODELS = ROOT / "data" / "models.toml"
THESIS_CASES = ("I", "II", "III", "IV")

#: Every figure is a median of at least this many repetitions.
MIN_REPEAT = 5


def median(values: Sequence[float]) -> float:
    return statistics.median(values)


def timed(fn: Callable[[], object], repeat: int = MIN_REPEAT, warmup: int = 1) -> list[float]:
    """Wall times (s) of ``repeat`` calls of ``fn`` after ``warmup`` untimed ones."""
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(max(repeat, MIN_REPEAT)):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def wall(commands: dict[str, list[str]], repeat: int = MIN_REPEAT,
         stdout_dir: Path | None = None, cwd: dict[str, Path] | None = None,
         env: dict[str, dict[str, str]] | None = None) -> dict[str, list[float]]:
    """Whole-process wall times of several commands, interleaved (A B C A B C …) so that they
    share the machine's noise; stdout goes to a file (as ``> out.json`` would)."""
    times: dict[str, list[float]] = {k: [] for k in commands}
    for i in range(max(repeat, MIN_REPEAT) + 1):          # the first round warms the caches
        for name, cmd in commands.items():
            target = (stdout_dir / f"{name}.out") if stdout_dir else Path(os.devnull)
            with open(target, "wb") as f:
                t0 = time.perf_counter()
                proc = subprocess.run(cmd, stdout=f, stderr=subprocess.PIPE,
                                      cwd=(cwd or {}).get(name, ROOT),
                                      env=(env or {}).get(name))
                t = time.perf_counter() - t0
            if proc.returncode not in (0, 1):
                raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): "
                                   f"{proc.stderr.decode(errors='replace')[-500:]}")
            if i:
                times[name].append(t)
    return times


def thesis1_command() -> list[str]:
    """The installed ``thesis1`` script next to this Python, else ``python -m thesis1.cli``."""
    script = Path(sys.executable).with_name("thesis1")
    return [str(script)] if script.exists() else [sys.executable, "-m", "thesis1.cli"]


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in ("numpy", "scipy", "control", "textual", "plotext"):
        try:
            module = __import__(name)
            out[name] = getattr(module, "__version__", "?")
        except ImportError:
            out[name] = "not installed"
    return out


def machine() -> str:
    """One markdown line: the platform, the CPU and the library versions."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        if names:
            cpu = names[0]
    except OSError:
        pass
    v = versions()
    libs = ", ".join(f"{k} {val}" for k, val in v.items())
    return f"{platform.platform()}; {cpu}; {os.cpu_count()} CPUs; {libs}"


def fmt_s(t: float) -> str:
    """Seconds, with a unit that keeps three significant digits."""
    if t >= 1:
        return f"{t:.2f} s"
    if t >= 1e-3:
        return f"{t * 1e3:.1f} ms"
    return f"{t * 1e6:.0f} µs"
