"""thesis1.present.files: the --out set — unique names, all or nothing, the umask, streamed
CSV, leftovers, concurrent writers, and the size refused up front (issue 12)."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from thesis1 import load_models, run
from thesis1.cli import main
from thesis1.model import ModelError, parse_models
from thesis1.present import files, trace_csv
from thesis1.present.files import (CURRENT, MANIFEST, SETS, current_set, MAX_SAMPLE_VALUES, OutputError, check_output_size,
                                   run_stems, slug, write_outputs, write_trace_csv)
from thesis1.stages import run_all
from thesis_data import MODELS_TOML

THESIS1 = Path(sys.executable).parent / "thesis1"


def system(name: str, steps: int = 5, poles: str = "[-1, -2]", key: str = "poles") -> str:
    name_toml = json.dumps(name)                         # a TOML basic string, escapes kept
    return (f"[[model]]\nname = {name_toml}\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n"
            f"{key} = {poles}\nrun1 = {{ steps = {steps} }}\nrun2 = {{ steps = {steps} }}\n"
            "graphical_output = false\n")


def runs_of(text: str):
    return run_all(parse_models(text, "m.toml"))


def listing(folder: Path) -> dict[str, bytes]:
    """Every entry of ``folder``: a file's bytes, a folder's as None."""
    return {p.name: (p.read_bytes() if p.is_file() else None) for p in sorted(folder.iterdir())}


def h6(name: str) -> str:
    return hashlib.sha1(name.encode()).hexdigest()[:6]


# -- 12.1: one file per run --------------------------------------------------------------------

def test_slug_keeps_letters_of_any_script():
    assert slug("Ротор") == "Ротор" and slug("Статор") == "Статор"
    assert slug("a/b") == slug("a b") == "a-b"
    assert slug("../../etc/passwd") == "etc-passwd"
    assert slug(".hidden") == "hidden" and slug("\n") == "model"
    assert len(slug("é" * 500).encode()) <= 120


@pytest.mark.parametrize("names, stems", [
    (["a/b", "a b"], [f"a-b-{h6('a/b')}", f"a-b-{h6('a b')}"]),
    (["III", "III "], ["III", f"III-{h6('III ')}"]),
    (["Ротор", "Статор"], ["Ротор", "Статор"]),
    (["a", "A"], ["a", "A-2"]),                            # one file on a case-blind disk
    (["a-b", "a b"], ["a-b", f"a-b-{h6('a b')}"]),
])
def test_stems_are_unique_per_run(names, stems):
    runs = runs_of("".join(system(n) for n in names))
    assert run_stems(runs) == stems


def test_a_second_pole_set_does_not_take_another_models_name():
    runs = runs_of(system("x", key="pole_sets", poles="[[-1, -2], [-3, -4]]") + system("x-set1"))
    assert run_stems(runs) == ["x-set1", "x-set2", "x-set1-2"]


def test_colliding_names_write_every_trace_once(tmp_path, capsys):
    names = ["a/b", "a b", "Ротор", "Статор", "III", "III "]
    f = tmp_path / "m.toml"
    f.write_text("".join(system(n, steps=3 + i) for i, n in enumerate(names)),
                 encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(f), "--out", str(out), "--format", "json"]) == 0
    wrote = capsys.readouterr().err.splitlines()
    assert len(wrote) == len(set(wrote)) == 2 + 2 * len(names)
    csvs = sorted(p for p in out.iterdir() if p.name.endswith("-run1.csv"))
    assert len(csvs) == len(names)
    # each model's RUN1 trace has its own number of steps: nothing was overwritten
    assert sorted(len(p.read_text().splitlines()) - 1 for p in csvs) == \
        [4 + i for i in range(len(names))]


# -- 12.3: the umask -----------------------------------------------------------------------------

@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_files_follow_the_umask(tmp_path, umask, mode):
    runs = runs_of(system("s"))
    old = os.umask(umask)
    try:
        written = write_outputs(runs, tmp_path / "out")
    finally:
        os.umask(old)
    assert written and all(stat.S_IMODE(p.stat().st_mode) == mode for p in written)
    assert stat.S_IMODE((tmp_path / "out" / MANIFEST).stat().st_mode) == mode


def test_a_replaced_file_keeps_its_mode(tmp_path):
    runs = runs_of(system("s"))
    out = tmp_path / "out"
    write_outputs(runs, out)
    os.chmod(out / "thesis1-report.txt", 0o640)
    write_outputs(runs, out)
    assert stat.S_IMODE((out / "thesis1-report.txt").stat().st_mode) == 0o640


def test_atomic_write_follows_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        files.atomic_write(tmp_path / "a.txt", "x\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o644


# -- 12.2: one set -------------------------------------------------------------------------------

def test_a_new_set_replaces_the_earlier_one_and_leaves_other_files(tmp_path):
    out = tmp_path / "out"
    write_outputs(runs_of(system("one") + system("two")), out)
    (out / "notes.txt").write_text("mine\n")
    (out / "mine-run1.csv").write_text("not thesis1's\n")       # a name of the pattern
    written = write_outputs(runs_of(system("two")), out)
    names = set(os.listdir(out))
    assert names == {MANIFEST, "notes.txt", "mine-run1.csv", "thesis1-report.txt",
                     "thesis1-results.json", "two-run1.csv", "two-run2.csv", SETS, CURRENT}
    assert sorted(os.listdir(current_set(out))) == sorted([MANIFEST, "thesis1-report.txt",
                                                           "thesis1-results.json",
                                                           "two-run1.csv", "two-run2.csv"])
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["files"] == [p.name for p in written]
    assert (out / "notes.txt").read_text() == "mine\n"


def test_a_folder_in_the_way_changes_nothing_and_says_what_is_there(tmp_path):
    out = tmp_path / "out"
    write_outputs(runs_of(system("s")), out)
    (out / "s-run2.csv").unlink()
    (out / "s-run2.csv").mkdir()                                 # a directory in the way
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    with pytest.raises(OutputError) as e:
        write_outputs(runs_of(system("s", steps=9)), out)
    manifest = json.loads((out / MANIFEST).read_text())
    assert e.value.strerror == (f"{out / 's-run2.csv'} is a folder; nothing was changed: "
                                f"{out} still holds the earlier set (4 files, written "
                                f"{manifest['written']})")
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert after == before
    assert sorted(os.listdir(out)) == sorted([*before, "s-run2.csv", SETS, CURRENT])


def test_a_failure_at_the_switch_changes_nothing(tmp_path, monkeypatch):
    out = tmp_path / "out"
    write_outputs(runs_of(system("s")), out)
    before, cur = listing(out), current_set(out)
    real = os.replace

    def failing(src, dst, *a, **kw):
        if Path(dst) == out / CURRENT:             # the one rename that switches the set
            raise OSError(28, "No space left on device")
        return real(src, dst, *a, **kw)

    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(OutputError, match="No space left on device; nothing was changed"):
        write_outputs(runs_of(system("s", steps=9)), out)
    monkeypatch.undo()
    assert listing(out) == before and current_set(out) == cur
    assert os.listdir(out / SETS) == [cur.name]        # the unfinished set is gone


def test_a_full_disk_on_a_new_folder_writes_nothing(tmp_path, monkeypatch):
    from thesis1.present import json as pjson

    def full(self, run, stem=None):
        self._write(b'{"model": ')
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pjson.JsonStream, "add", full)
    out = tmp_path / "new"
    with pytest.raises(OutputError) as e:
        write_outputs(runs_of(system("s")), out)
    assert e.value.strerror == f"No space left on device; nothing was written to {out}"
    assert os.listdir(out) == []                        # not even the set's folder


def test_leftovers_of_killed_writes_are_removed_and_nothing_else(tmp_path):
    out = tmp_path / "out"
    (out / SETS).mkdir(parents=True)
    stale = out / SETS / "20260101-000000-dead1234"             # a killed run's set
    stale.mkdir()
    (stale / "thesis1-results.json").write_bytes(b"x" * 100_000)
    os.symlink(f"{SETS}/elsewhere", out / SETS / ".link-0123456789ab")   # a killed switch
    mine = out / ".thesis1-mine.tmp"                             # the user's own folder
    mine.mkdir()
    (mine / "keep.txt").write_text("mine\n")
    (out / ".thesis1-results.json.a1b2c3.tmp").write_text("not ours to guess")
    (out / ".models.toml.abc.tmp").write_text("a save, not ours")
    write_outputs(runs_of(system("s")), out)
    assert os.listdir(out / SETS) == [current_set(out).name]
    assert (mine / "keep.txt").read_text() == "mine\n"
    assert {".thesis1-results.json.a1b2c3.tmp", ".models.toml.abc.tmp"} <= set(os.listdir(out))


def test_the_set_a_write_replaces_stays_until_the_next_write(tmp_path):
    """A reader still in the earlier set keeps it for one more write."""
    out = tmp_path / "out"
    write_outputs(runs_of(system("a")), out)
    first = current_set(out)
    write_outputs(runs_of(system("b")), out)
    second = current_set(out)
    assert sorted(os.listdir(out / SETS)) == sorted([first.name, second.name])
    assert (first / "a-run1.csv").is_file() and not (out / "a-run1.csv").exists()
    write_outputs(runs_of(system("c")), out)
    assert sorted(os.listdir(out / SETS)) == sorted([second.name, current_set(out).name])


def test_an_earlier_versions_set_in_dir_is_replaced_by_links(tmp_path):
    """DIR as thesis1 0.1 left it (the files in DIR itself, named by its manifest)."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("thesis1-report.txt", "thesis1-results.json", "old-run1.csv", "old-run2.csv"):
        (out / name).write_text("old\n")
    os.chmod(out / "thesis1-report.txt", 0o600)
    (out / MANIFEST).write_text(json.dumps({"files": ["thesis1-report.txt",
                                                      "thesis1-results.json", "old-run1.csv",
                                                      "old-run2.csv"]}))
    (out / "mine-run1.csv").write_text("not named by the manifest\n")
    write_outputs(runs_of(system("new")), out)
    assert sorted(os.listdir(out)) == sorted([SETS, CURRENT, MANIFEST, "thesis1-report.txt",
                                              "thesis1-results.json", "new-run1.csv",
                                              "new-run2.csv", "mine-run1.csv"])
    assert os.readlink(out / "thesis1-report.txt") == f"{CURRENT}/thesis1-report.txt"
    assert stat.S_IMODE((out / "thesis1-report.txt").stat().st_mode) == 0o600
    assert "MODEL new" in (out / "thesis1-report.txt").read_text()


def test_something_else_named_current_is_not_replaced(tmp_path):
    out = tmp_path / "out"
    (out / CURRENT).mkdir(parents=True)
    (out / CURRENT / "mine.txt").write_text("mine\n")
    with pytest.raises(OutputError, match=r"current is in the way \(not thesis1's link"):
        write_outputs(runs_of(system("s")), out)
    assert os.listdir(out / CURRENT) == ["mine.txt"]


def test_a_live_writers_folder_is_left_alone(tmp_path):
    import fcntl

    out = tmp_path / "out"
    live = out / SETS / "20260101-000000-live5678"
    live.mkdir(parents=True)
    fd = os.open(live, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX)                                # another write is using it
    try:
        write_outputs(runs_of(system("s")), out)
        assert live.is_dir()
    finally:
        os.close(fd)


def test_a_killed_run_leaves_the_earlier_set_and_the_next_one_cleans_up(tmp_path):
    """SIGKILL while the set is being written (a 10⁶-step RUN2: seconds of CSV): DIR still
    holds the earlier set, whole; the next run removes what the killed one left."""
    out = tmp_path / "out"
    small = tmp_path / "small.toml"
    small.write_text(system("s"))
    assert subprocess.run([str(THESIS1), "run", str(small), "--out", str(out)],
                          capture_output=True, timeout=120).returncode == 0
    before = listing(out)
    big = tmp_path / "big.toml"
    big.write_text(system("s", steps=1_000_000))
    proc = subprocess.Popen([str(THESIS1), "run", str(big), "--out", str(out), "--format",
                             "json"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    staged = []
    while time.monotonic() < deadline and not staged:
        staged = [p for p in (out / SETS).iterdir() if p != current_set(out)
                  and any(p.iterdir())]
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    assert staged, "the big run never started writing"
    assert listing(out) == before
    assert subprocess.run([str(THESIS1), "run", str(small), "--out", str(out)],
                          capture_output=True, timeout=120).returncode == 0
    assert staged[0].name not in os.listdir(out / SETS)


def test_concurrent_runs_leave_one_whole_set(tmp_path):
    """Four processes write different model sets into one folder at once: the folder ends
    with exactly one of the sets, whole — its manifest, report, JSON and CSVs agree."""
    out = tmp_path / "out"
    sets = {k: [f"m{k}{i}" for i in range(k + 1)] for k in range(4)}
    procs = []
    for k, names in sets.items():
        f = tmp_path / f"set{k}.toml"
        f.write_text("".join(system(n, steps=2000) for n in names))
        procs.append(subprocess.Popen([str(THESIS1), "run", str(f), "--out", str(out)],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE))
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
    manifest = json.loads((out / MANIFEST).read_text())
    on_disk = sorted(n for n in os.listdir(current_set(out)) if n != MANIFEST)
    assert sorted(manifest["files"]) == on_disk
    doc = json.loads((out / "thesis1-results.json").read_text())
    models = [r["model"] for r in doc["runs"]]
    assert models in sets.values()
    assert on_disk == sorted(["thesis1-report.txt", "thesis1-results.json"]
                             + [f"{m}-run{i}.csv" for m in models for i in (1, 2)])
    report = (out / "thesis1-report.txt").read_text()
    assert [line.split()[1] for line in report.splitlines()
            if line.startswith(" MODEL ")] == models


def test_the_cli_says_what_dir_holds_when_it_cannot_write(tmp_path, capsys):
    out = tmp_path / "out"
    f = tmp_path / "m.toml"
    f.write_text(system("s"))
    assert main(["run", str(f), "--out", str(out)]) == 0
    capsys.readouterr()
    (out / "thesis1-results.json").unlink()
    (out / "thesis1-results.json").mkdir()
    assert main(["run", str(f), "--out", str(out)]) == 3
    captured = capsys.readouterr()
    written = json.loads((out / MANIFEST).read_text())["written"]
    assert captured.out == ""
    assert captured.err == (f"thesis1: --out {out}: cannot write: {out / 'thesis1-results.json'}"
                            f" is a folder; nothing was changed: {out} still holds the earlier"
                            f" set (4 files, written {written})\n")


# -- 12.5: streamed CSV, the size refused up front ---------------------------------------------

def test_csv_holds_every_sample_exactly():
    r = run(load_models(MODELS_TOML)[2], 2)
    resp = r["RUN2"]
    import io

    buf = io.BytesIO()
    write_trace_csv(resp, buf)
    lines = buf.getvalue().decode().splitlines()
    assert lines[0] == "t,x (m),x' (m/s),y (m),y' (m/s),u1,u2"
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    assert np.array_equal(data, np.column_stack([resp.t, resp.x, resp.u]))


def test_csv_in_small_blocks_is_the_same_file(monkeypatch):
    import io

    resp = run(load_models(MODELS_TOML)[2], 2)["RUN2"]
    whole = io.BytesIO()
    write_trace_csv(resp, whole)
    monkeypatch.setattr(trace_csv, "CSV_CHUNK", 10)
    blocks = io.BytesIO()
    write_trace_csv(resp, blocks)
    assert blocks.getvalue() == whole.getvalue()


def test_csv_spells_out_infinities():
    import io
    from types import SimpleNamespace

    resp = SimpleNamespace(t=np.array([0.0, 0.5]), x=np.array([[1.0, np.inf], [np.nan, -0.0]]),
                           u=None, state_labels=("p", "q, r"), state_units=("m", ""))
    buf = io.BytesIO()
    write_trace_csv(resp, buf)
    assert buf.getvalue().decode() == 't,p (m),"q, r"\n0.0,1.0,inf\n0.5,nan,-0.0\n'


def test_the_bundled_models_are_well_within_the_limit():
    check_output_size(load_models(MODELS_TOML))


def test_a_run_too_large_to_hold_is_refused_with_the_figure():
    text = ('[[model]]\nname = "big"\nA = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], '
            '[0, 0, 0, 0]]\nB = [[0], [0], [0], [1]]\npoles = [-1, -2, -3, -4]\n'
            'run2 = { steps = 10000000 }\n')
    models = parse_models(text, "big.toml")
    with pytest.raises(ModelError) as e:
        check_output_size(models, "big.toml")
    # the 4-state default RUN1 is 200 steps: 200·4 + 1e7·5 = 5.00008e7
    assert str(e.value) == (
        "big.toml: model 'big': run2.steps: 200 RUN1 steps × n = 4 + 10000000 RUN2 steps"
        " × (n + m) = 5: 50,000,800 trace values, more than the 50,000,000 one run may hold;"
        " lower steps (raise dt)")


def test_many_models_together_are_not_refused_runs_are_written_as_they_finish():
    each = 4_000_000                                            # 4e6·2 + 4e6·3 = 2e7 values
    models = parse_models("".join(system(f"m{i}", steps=each) for i in range(3)), "m.toml")
    check_output_size(models, "m.toml")                         # 6e7 in all, 2e7 a run
    assert MAX_SAMPLE_VALUES == 50_000_000
