"""Whole output sets under any signal (issue 17, item 1), by real processes.

``thesis1 run --out DIR`` writing a set of forty-three files is sent SIGTERM, SIGHUP, SIGINT
or SIGKILL at spread-out moments — while the runs are computed and the files written, and at the
commit itself (the moment its manifest is complete) — and, during the write and after the
signal, the folder ``DIR/latest`` names must be one whole set, old or new, that its manifest
names: every file the manifest lists and nothing else, the report, the JSON and the traces of
the same runs; and every set folder in DIR is whole (a set is there whole or not at all).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

THESIS1 = Path(sys.executable).parent / "thesis1"
MANIFEST = ".thesis1-manifest.json"
# 40 CSVs, the report, the JSON, written one file after another: the signals land between
# files, inside one, or at the commit as they would in a set of any size (the moments are
# fractions of the measured write)
MODELS = 20
TMP = ".thesis1-tmp-"           # a write under way (or a killed one's)


def _models(prefix: str, steps: int) -> str:
    return "".join(f'''[[model]]
name = "{prefix}{i}"
A = [[0, 1], [-2, -3]]
B = [[0], [1]]
poles = [-1, -2]
numerical_output = false
run1 = {{ steps = {steps} }}
run2 = {{ steps = {steps} }}
''' for i in range(MODELS))


def _whole(folder: Path) -> tuple[str, ...]:
    """Check that ``folder`` is one complete set its manifest names; return its models."""
    manifest = json.loads((folder / MANIFEST).read_bytes())
    files = manifest["files"]
    assert sorted(os.listdir(folder)) == sorted(files + [MANIFEST])
    stems = [r["stem"] for r in manifest["runs"]]
    models = tuple(r["model"] for r in manifest["runs"])
    assert files == (["thesis1-report.txt", "thesis1-results.json"]
                     + [f"{s}-run{k}.csv" for s in stems for k in (1, 2)])
    doc = json.loads((folder / "thesis1-results.json").read_bytes())
    assert [(r["model"], r["stem"]) for r in doc["runs"]] == list(zip(models, stems))
    report = (folder / "thesis1-report.txt").read_text(encoding="utf-8")
    assert tuple(line.split()[1] for line in report.splitlines()
                 if line.startswith(" MODEL ")) == models
    assert report.rstrip().endswith("RESULT: ok")
    steps = {r["model"]: r["stages"]["RUN2"]["steps"] for r in doc["runs"]}
    for model, stem in zip(models, stems):
        for k in (1, 2):
            lines = (folder / f"{stem}-run{k}.csv").read_bytes().split(b"\n")
            assert lines[-1] == b"" and len(lines) == steps[model] + 3   # header, t = 0 … end
    return models


def whole_set(out: Path) -> tuple[str, ...]:
    """What a reader does: read ``DIR/latest`` once, then the set it names, checked whole."""
    name = (out / "latest").read_bytes()
    assert name.endswith(b"\n") and b"/" not in name
    return _whole(out / name[:-1].decode("ascii"))


def _sets(out: Path) -> list[Path]:
    """The finished sets in DIR (every entry but latest and the writes under way)."""
    return [out / n for n in os.listdir(out) if n != "latest" and not n.startswith(TMP)]


def _write(models: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen([str(THESIS1), "run", str(models), "--out", str(out), "--format",
                             "json"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _new_sets(out: Path, before: set[str]) -> list[Path]:
    return [out / d for d in os.listdir(out) if d.startswith(TMP) and d not in before]


def _started(out: Path, before: set[str]) -> bool:
    """The new set's folder is there: the process is past its imports, writing."""
    return bool(_new_sets(out, before))


def _at_commit(out: Path, before: set[str]) -> bool:
    """The new set's manifest is written: the process is at its commit."""
    return any(os.path.exists(p / MANIFEST) for p in _new_sets(out, before))


def _timed_write(models: Path, out: Path) -> float:
    """Seconds from the set's folder appearing to the end of the write."""
    before = set(os.listdir(out))
    proc = _write(models, out)
    while not _started(out, before) and proc.poll() is None:
        time.sleep(0.002)
    start = time.monotonic()
    assert proc.wait(timeout=120) == 0
    return time.monotonic() - start


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    """The two models files, DIR holding set a, and how long a write of set b takes."""
    d = tmp_path_factory.mktemp("sets")
    a, b = d / "a.toml", d / "b.toml"
    a.write_text(_models("a", 30), encoding="utf-8")
    b.write_text(_models("b", 40), encoding="utf-8")
    out = d / "out"
    assert _write(a, out).wait(timeout=120) == 0
    return a, b, out, _timed_write(b, out)


EXPECTED = {tuple(f"a{i}" for i in range(MODELS)): "a", tuple(f"b{i}" for i in range(MODELS)): "b"}


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT, signal.SIGKILL],
                         ids=lambda s: signal.Signals(s).name)
def test_a_signal_at_any_moment_leaves_one_whole_set(setup, sig):
    a, b, out, duration = setup
    assert whole_set(out) in EXPECTED
    seen = set()
    # moments: as the set's folder appears, while the runs are computed and the files
    # written, and at the commit (its manifest complete, the switch to come)
    for moment in (0.0, 0.35, 0.7, "commit"):
        source = a if EXPECTED[whole_set(out)] == "b" else b
        before = set(os.listdir(out))
        proc = _write(source, out)
        while not _started(out, before) and proc.poll() is None:
            time.sleep(0.002)
        start = last_read = time.monotonic()
        while proc.poll() is None:
            if moment == "commit" and _at_commit(out, before):
                break
            now = time.monotonic()
            if moment != "commit" and now - start >= moment * duration:
                break
            if now - last_read > 0.1:
                whole_set(out)                             # a reader during the write
                last_read = time.monotonic()
            time.sleep(0.002)
        proc.send_signal(sig)
        code = proc.wait(timeout=120)
        assert code in (0, -sig, 130), proc.stderr.read()
        models = whole_set(out)
        assert models in EXPECTED
        for folder in _sets(out):                  # no set in DIR is ever a part of one
            assert _whole(folder) in EXPECTED
        seen.add((moment, code, EXPECTED[models]))
    assert any(code != 0 for _, code, _ in seen), seen     # at least one signal landed
    # a later write removes what the interrupted ones left, and ends whole
    source = a if EXPECTED[whole_set(out)] == "b" else b
    assert _write(source, out).wait(timeout=120) == 0
    models = whole_set(out)
    assert models in EXPECTED and EXPECTED[models] == source.stem
    assert not [n for n in os.listdir(out) if n.startswith(TMP)]       # the killed ones' gone
    assert all(_whole(folder) in EXPECTED for folder in _sets(out))
