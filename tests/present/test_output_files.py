"""thesis1.present.files and thesis1.output_set: the --out set — unique names, a new folder of
plain files per write (the umask, cp and tar, no links, the user's files kept), all or nothing,
leftovers, concurrent writers without flock, and the size refused up front (issues 12, 28)."""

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
from thesis1.cli.limits import MAX_SAMPLE_VALUES, check_output_size
from thesis1.model import ModelError, parse_models
from thesis1.present import files, trace_csv
from thesis1 import output_set
from thesis1.present.files import (LATEST, MANIFEST, OutputError, run_stems, slug, write_outputs,
                                   write_trace_csv)
from thesis1.stages import run_all
from tests.thesis_data import MODELS_TOML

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


def the_set(out: Path) -> Path:
    """The folder ``DIR/latest`` names, checked whole: its manifest lists exactly its files."""
    name = (out / LATEST).read_text(encoding="ascii")
    assert name.endswith("\n") and "/" not in name
    folder = out / name[:-1]
    manifest = json.loads((folder / MANIFEST).read_bytes())
    assert sorted(os.listdir(folder)) == sorted(manifest["files"] + [MANIFEST])
    return folder


def test_colliding_names_write_every_trace_once(tmp_path, capsys):
    names = ["a/b", "a b", "Ротор", "Статор", "III", "III "]
    f = tmp_path / "m.toml"
    f.write_text("".join(system(n, steps=3 + i) for i, n in enumerate(names)),
                 encoding="utf-8")
    out = tmp_path / "out"
    assert main(["run", str(f), "--out", str(out), "--format", "json"]) == 0
    folder = the_set(out)
    assert capsys.readouterr().err == (f"wrote {3 + 2 * len(names)} files into {folder} "
                                       f"({out / LATEST} names it)\n")
    csvs = sorted(p for p in folder.iterdir() if p.name.endswith("-run1.csv"))
    assert len(csvs) == len(names)
    # each model's RUN1 trace has its own number of steps: nothing was overwritten
    assert sorted(len(p.read_text().splitlines()) - 1 for p in csvs) == \
        [4 + i for i in range(len(names))]


# -- the umask: files and folders as mkdir and open make them ---------------------------------

@pytest.mark.parametrize("umask, file_mode, dir_mode", [(0o022, 0o644, 0o755),
                                                        (0o077, 0o600, 0o700),
                                                        (0o002, 0o664, 0o775)])
def test_files_and_folders_follow_the_umask(tmp_path, umask, file_mode, dir_mode):
    runs = runs_of(system("s"))
    old = os.umask(umask)
    try:
        written = write_outputs(runs, tmp_path / "out" / "sub")
    finally:
        os.umask(old)
    out = tmp_path / "out"
    folder = the_set(out / "sub")
    assert written and all(p.parent == folder for p in written)
    for p in [*written, folder / MANIFEST, out / "sub" / LATEST]:
        assert stat.S_IMODE(p.lstat().st_mode) == file_mode, p
        assert stat.S_ISREG(p.lstat().st_mode)
    for d in (out, out / "sub", folder):
        assert stat.S_IMODE(d.stat().st_mode) == dir_mode, d


def test_atomic_write_follows_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        files.atomic_write(tmp_path / "a.txt", "x\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o644


# -- plain files: copied by cp and tar, no links needed ------------------------------------------

def test_cp_and_tar_of_the_output_give_the_files_byte_for_byte(tmp_path):
    out = tmp_path / "out"
    write_outputs(runs_of(system("a") + system("b")), out, plots=True)
    write_outputs(runs_of(system("c")), out)
    mine = {}
    for root, dirs, names in os.walk(out):
        for n in dirs + names:
            p = Path(root) / n
            st = p.lstat()
            assert stat.S_ISREG(st.st_mode) or stat.S_ISDIR(st.st_mode), p    # no links
            if stat.S_ISREG(st.st_mode):
                mine[p.relative_to(out)] = p.read_bytes()
    sets = [json.loads(b)["files"] for p, b in mine.items() if p.name == MANIFEST]
    assert len(mine) == 1 + sum(len(f) + 1 for f in sets)      # latest; each file, manifest
    assert sorted(len(f) for f in sets)[0] == 4 and any("a-run2.html" in f for f in sets)
    for copy in (["cp", "-r", str(out), str(tmp_path / "cp-r")],
                 ["cp", "-a", str(out), str(tmp_path / "cp-a")]):
        subprocess.run(copy, check=True)
    subprocess.run(["tar", "-cf", str(tmp_path / "o.tar"), "-C", str(tmp_path), "out"],
                   check=True)
    (tmp_path / "untar").mkdir()
    subprocess.run(["tar", "-xf", str(tmp_path / "o.tar"), "-C", str(tmp_path / "untar")],
                   check=True)
    # and the newest set alone, through its pointer: cp -r "DIR/$(cat DIR/latest)"
    subprocess.run(f'cp -r "{out}/$(cat "{out}/latest")" "{tmp_path}/newest"', shell=True,
                   check=True)
    for copy in ("cp-r", "cp-a", "untar/out"):
        got = {p.relative_to(tmp_path / copy): p.read_bytes()
               for p in (tmp_path / copy).rglob("*") if p.is_file()}
        assert got == mine, copy
    newest = {p.name: p.read_bytes() for p in (tmp_path / "newest").iterdir()}
    assert newest == {p.name: b for p, b in mine.items() if p.parent == the_set(out).relative_to(out)}
    assert json.loads(newest[MANIFEST])["files"] == ["thesis1-report.txt", "thesis1-results.json",
                                                     "c-run1.csv", "c-run2.csv"]


def test_it_works_where_links_cannot_be_made(tmp_path, monkeypatch):
    """As on vfat or SMB (no symbolic or hard links): refused links change nothing."""
    def refused(*a, **kw):
        raise OSError(1, "Operation not permitted")

    monkeypatch.setattr(os, "symlink", refused)
    monkeypatch.setattr(os, "link", refused)
    out = tmp_path / "out"
    write_outputs(runs_of(system("a")), out)
    write_outputs(runs_of(system("b")), out)
    folder = the_set(out)
    assert "MODEL b" in (folder / "thesis1-report.txt").read_text()
    assert len([n for n in os.listdir(out) if output_set.STAMP.match(n)]) == 2


# -- a new set per write; nothing of the user's replaced ---------------------------------------

def test_each_write_is_a_new_set_and_the_earlier_ones_stay(tmp_path):
    out = tmp_path / "out"
    write_outputs(runs_of(system("one") + system("two")), out)
    first = the_set(out)
    before = listing(first)
    written = write_outputs(runs_of(system("two")), out)
    second = the_set(out)
    assert second != first and listing(first) == before
    assert sorted(os.listdir(out)) == sorted([first.name, second.name, LATEST])
    assert sorted(os.listdir(second)) == sorted([MANIFEST, "thesis1-report.txt",
                                                 "thesis1-results.json", "two-run1.csv",
                                                 "two-run2.csv"])
    manifest = json.loads((second / MANIFEST).read_text())
    assert manifest["files"] == [p.name for p in written]
    assert manifest["runs"] == [{"stem": "two", "model": "two", "pole_set": 1}]


def test_a_users_files_named_like_outputs_survive(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis1-report.txt").write_text("my report\n")
    (out / "s-run1.csv").write_text("my trace\n")
    (out / MANIFEST).write_text("mine\n")
    (out / "current").mkdir()                                 # the earlier design's names
    before = listing(out)
    write_outputs(runs_of(system("s")), out)
    write_outputs(runs_of(system("s")), out)
    after = listing(out)
    assert {k: v for k, v in after.items() if k in before} == before
    assert (out / "thesis1-report.txt").read_text() == "my report\n"
    assert "MODEL s" in (the_set(out) / "thesis1-report.txt").read_text()


@pytest.mark.parametrize("renameat2", [True, False], ids=["renameat2", "rename"])
def test_a_folder_with_the_stamps_name_is_never_replaced(tmp_path, monkeypatch, renameat2):
    """Two writes in one second, and the user's own (empty) folder named like the stamp: each
    set takes a name no one has (rename(2) alone would replace an empty folder)."""
    out = tmp_path / "out"
    (out / "20260102-030405").mkdir(parents=True)
    monkeypatch.setattr(output_set.time, "strftime", lambda fmt, *a: "20260102-030405")
    if not renameat2:
        monkeypatch.setattr(output_set, "_renameat2", False)
    write_outputs(runs_of(system("a")), out)
    write_outputs(runs_of(system("b")), out)
    assert os.listdir(out / "20260102-030405") == []
    if renameat2 and sys.platform.startswith("linux"):
        assert output_set._renameat2                 # the flag was there and was used
    assert sorted(os.listdir(out)) == ["20260102-030405", "20260102-030405-2",
                                       "20260102-030405-3", LATEST]
    assert the_set(out).name == "20260102-030405-3"
    assert "MODEL a" in (out / "20260102-030405-2" / "thesis1-report.txt").read_text()


# -- failures: nothing changed, and said ---------------------------------------------------------

def test_a_failure_at_the_rename_changes_nothing(tmp_path, monkeypatch):
    out = tmp_path / "out"
    write_outputs(runs_of(system("s")), out)
    first = the_set(out)
    before = listing(out)

    def full(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output_set, "_rename_noreplace", full)
    with pytest.raises(OutputError) as e:
        write_outputs(runs_of(system("s", steps=9)), out)
    written = json.loads((first / MANIFEST).read_text())["written"]
    assert e.value.strerror == (f"No space left on device; nothing was changed: {out / LATEST}"
                                f" still names {first.name} (4 files, written {written})")
    assert listing(out) == before and os.listdir(first) == os.listdir(the_set(out))


def test_a_failure_at_the_pointer_says_the_set_is_whole_where_it_is(tmp_path, monkeypatch):
    out = tmp_path / "out"
    write_outputs(runs_of(system("a")), out)
    first = the_set(out)
    real = os.replace

    def full(src, dst, *a, **kw):
        if Path(dst) == out / LATEST:
            raise OSError(28, "No space left on device")
        return real(src, dst, *a, **kw)

    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(OutputError) as e:
        write_outputs(runs_of(system("b")), out)
    (new,) = [n for n in os.listdir(out) if n not in (first.name, LATEST)]
    assert e.value.strerror == (f"No space left on device; the new set is whole in {out / new},"
                                f" but {out / LATEST} still names the earlier one")
    assert the_set(out) == first and "MODEL b" in (out / new / "thesis1-report.txt").read_text()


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


@pytest.mark.parametrize("what", ["folder", "text", "link", "long"])
def test_a_latest_that_is_not_thesis1s_is_refused_and_kept(tmp_path, capsys, what):
    out = tmp_path / "out"
    out.mkdir()
    latest = out / LATEST
    if what == "folder":
        latest.mkdir()
        (latest / "mine.txt").write_text("mine\n")
        why = "is a folder, not thesis1's pointer to its newest set; rename or remove it"
    elif what == "link":
        os.symlink("elsewhere", latest)
        why = "is a symbolic link, not thesis1's pointer to its newest set; rename or remove it"
    else:
        latest.write_text("my notes\n" if what == "text" else "20260102-030405" * 10 + "\n")
        why = ("is not thesis1's pointer to its newest set (one line, a folder name like "
               "20261223-160501); rename or remove it")
    before = listing(out) if what != "link" else None
    with pytest.raises(OutputError) as e:
        write_outputs(runs_of(system("s")), out)
    assert e.value.strerror == f"{latest} {why}"
    f = tmp_path / "m.toml"
    f.write_text(system("s"))
    assert main(["run", str(f), "--out", str(out)]) == 2       # bad input, before any run
    assert capsys.readouterr() == ("", f"thesis1: --out {out}: {latest} {why}\n")
    assert os.listdir(out) == [LATEST]
    if before is not None:
        assert listing(out) == before


# -- leftovers of killed writes ---------------------------------------------------------------

def _leftover(out: Path, pid: int, host: str | None = None) -> Path:
    p = out / f".thesis1-tmp-{pid}-{os.urandom(6).hex()}-{host or output_set._host()}"
    p.mkdir(parents=True)
    (p / "thesis1-results.json").write_bytes(b"x" * 1000)
    return p


def test_leftovers_of_dead_writes_are_removed_and_nothing_else(tmp_path):
    out = tmp_path / "out"
    dead = subprocess.Popen(["true"])
    dead.wait()
    live = subprocess.Popen(["sleep", "60"])
    try:
        gone = _leftover(out, dead.pid)
        alive = _leftover(out, live.pid)                       # another write is filling it
        other = _leftover(out, dead.pid, host="another-host")   # not ours to judge
        killed_pointer = out / f".thesis1-tmp-{dead.pid}-{'0' * 12}-{output_set._host()}"
        killed_pointer.write_text("20260101-000000\n")
        mine = out / ".thesis1-mine.tmp"                         # the user's own folder
        mine.mkdir()
        (mine / "keep.txt").write_text("mine\n")
        (out / ".models.toml.abc.tmp").write_text("a save, not ours")
        write_outputs(runs_of(system("s")), out)
        names = set(os.listdir(out))
        assert not gone.exists() and not killed_pointer.exists()
        assert {alive.name, other.name, mine.name, ".models.toml.abc.tmp"} <= names
        assert (mine / "keep.txt").read_text() == "mine\n"
        assert len(names) == 4 + 2                              # the set and latest
    finally:
        live.kill()
        live.wait()


def test_a_killed_run_leaves_the_earlier_set_and_the_next_one_cleans_up(tmp_path):
    """SIGKILL while the set is being written (a 10⁶-step RUN2: seconds of CSV): DIR still
    holds the earlier set, whole; the next run removes what the killed one left."""
    out = tmp_path / "out"
    small = tmp_path / "small.toml"
    small.write_text(system("s"))
    assert subprocess.run([str(THESIS1), "run", str(small), "--out", str(out)],
                          capture_output=True, timeout=120).returncode == 0
    before = listing(out)
    first = the_set(out)
    big = tmp_path / "big.toml"
    big.write_text(system("s", steps=1_000_000))
    proc = subprocess.Popen([str(THESIS1), "run", str(big), "--out", str(out), "--format",
                             "json"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    staged = []
    while time.monotonic() < deadline and not staged:
        staged = [p for p in out.iterdir() if p.name.startswith(".thesis1-tmp-")
                  and any(p.iterdir())]
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    assert staged, "the big run never started writing"
    after = listing(out)
    assert {k: v for k, v in after.items() if not k.startswith(".thesis1-tmp-")} == before
    assert listing(first) == listing(the_set(out))
    assert subprocess.run([str(THESIS1), "run", str(small), "--out", str(out)],
                          capture_output=True, timeout=120).returncode == 0
    assert not staged[0].exists()
    assert not [n for n in os.listdir(out) if n.startswith(".thesis1-tmp-")]


_NO_FLOCK = '''\
import errno, fcntl
def _fail(*a, **kw):
    raise OSError(errno.ENOLCK, "No locks available")
fcntl.flock = fcntl.lockf = _fail
'''


def test_concurrent_runs_all_end_whole_without_flock(tmp_path):
    """Four processes write different model sets into one folder at once, with flock and
    lockf failing (NFS without lockd): each ends with its set whole, and latest names one."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(_NO_FLOCK)
    env = dict(os.environ, PYTHONPATH=str(site))
    check = subprocess.run([sys.executable, "-c", "import fcntl; fcntl.flock(0, 2)"], env=env,
                           capture_output=True, text=True)
    assert "No locks available" in check.stderr                 # flock does fail in them
    out = tmp_path / "out"
    sets = {k: [f"m{k}{i}" for i in range(k + 1)] for k in range(4)}
    procs = []
    for k, names in sets.items():
        f = tmp_path / f"set{k}.toml"
        f.write_text("".join(system(n, steps=2000) for n in names))
        procs.append(subprocess.Popen([str(THESIS1), "run", str(f), "--out", str(out)],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                      env=env))
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
    folders = [out / n for n in os.listdir(out) if n != LATEST]
    assert len(folders) == 4 and all(output_set.STAMP.match(p.name) for p in folders)
    found = []
    for folder in folders:
        manifest = json.loads((folder / MANIFEST).read_text())
        models = [r["model"] for r in manifest["runs"]]
        on_disk = sorted(n for n in os.listdir(folder) if n != MANIFEST)
        assert on_disk == sorted(manifest["files"]) == sorted(
            ["thesis1-report.txt", "thesis1-results.json"]
            + [f"{m}-run{i}.csv" for m in models for i in (1, 2)])
        doc = json.loads((folder / "thesis1-results.json").read_text())
        assert [r["model"] for r in doc["runs"]] == models
        report = (folder / "thesis1-report.txt").read_text()
        assert [line.split()[1] for line in report.splitlines()
                if line.startswith(" MODEL ")] == models
        for m in models:
            assert len((folder / f"{m}-run2.csv").read_text().splitlines()) == 2002
        found.append(models)
    assert sorted(found) == sorted(sets.values())
    assert the_set(out) in folders


def test_the_cli_says_what_dir_holds_when_it_cannot_write(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    f = tmp_path / "m.toml"
    f.write_text(system("s"))
    assert main(["run", str(f), "--out", str(out)]) == 0
    capsys.readouterr()
    first = the_set(out)

    def full(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output_set, "_rename_noreplace", full)
    assert main(["run", str(f), "--out", str(out)]) == 3
    captured = capsys.readouterr()
    written = json.loads((first / MANIFEST).read_text())["written"]
    assert " RESULT: ok\n" in captured.out and " SUMMARY: 1 run, 1 ok\n" in captured.out
    assert captured.err == (f"thesis1: --out {out}: cannot write: No space left on device; "
                            f"nothing was changed: {out / LATEST} still names {first.name} "
                            f"(4 files, written {written})\n")
    assert sorted(os.listdir(out)) == [first.name, LATEST]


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
    check_output_size(load_models(MODELS_TOML), freq=True)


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


def _wide(points: int | None, n: int = 20, m: int = 10) -> str:
    """An n-state, m-input chain (stable, C = I) with FREQ on ``points`` points."""
    A = [[(1.0 if j == i + 1 else 0.0) - (0.5 + 0.1 * i if j == i else 0.0) for j in range(n)]
         for i in range(n)]
    B = [[1.0 if i % m == j else 0.0 for j in range(m)] for i in range(n)]
    grid = "" if points is None else f"freq = {{ from = 0.01, to = 100.0, points = {points} }}\n"
    return (f'[[model]]\nname = "wide"\nA = {json.dumps(A)}\nB = {json.dumps(B)}\n'
            f'poles = {json.dumps([-1.0 - 0.3 * k for k in range(n)])}\n'
            f'run1 = {{ steps = 10 }}\nrun2 = {{ steps = 10 }}\n{grid}')


def test_freqs_output_is_counted_before_anything_runs(tmp_path, capsys):
    """20 states × 10 inputs at FREQ's 100,000 points (2.1 GB before): refused, with the size
    and the most points this model may have."""
    f = tmp_path / "wide.toml"
    f.write_text(_wide(100_000))
    # G(jω): 2 loops × 20 × 10 × 100,000 complex values, 7 trace values each; traces: RUN1 10
    # steps × 20, RUN2 10 × 30 = 500; the most points: (5e7 − 500) // (7 · 2 · 200) = 17,856
    assert (50_000_000 - 500) // (7 * 2 * 20 * 10) == 17_856
    out = tmp_path / "out"
    assert main(["run", str(f), "--out", str(out)]) == 2
    assert capsys.readouterr() == ("", (
        f"thesis1: {f}: model 'wide': freq.points: FREQ on 100,000 points × p = 20 outputs × "
        f"m = 10 inputs, open and closed loop: 40,000,000 complex values of G(jω), held as "
        f"280,000,000 (with the traces' 500: 280,000,500), more than the 50,000,000 one run "
        f"may hold; lower freq.points (at most 17,856 for this model)\n"))
    assert not out.exists()
    check_output_size(parse_models(_wide(17_856), "w.toml"), "w.toml", freq=True)
    with pytest.raises(ModelError, match="at most 17,856 for this model"):
        check_output_size(parse_models(_wide(17_857), "w.toml"), "w.toml", freq=True)
    check_output_size(parse_models(_wide(100_000), "w.toml"), "w.toml")   # compare: no FREQ


def test_the_default_grid_is_counted_at_its_most_points():
    """No freq table: the default grid's 4,000 points at most (stages.freq.MAX_DEFAULT_POINTS)
    — 40 states × 40 inputs: 2 · 1,600 · 4,000 · 7 = 89,600,000."""
    with pytest.raises(ModelError) as e:
        check_output_size(parse_models(_wide(None, 40, 40), "w.toml"), "w.toml", freq=True)
    assert str(e.value).startswith("w.toml: model 'wide': freq: FREQ on 4,000 points × p = 40 "
                                   "outputs × m = 40 inputs, open and closed loop: 12,800,000 "
                                   "complex values of G(jω), held as 89,600,000")
    # traces: RUN1 10 × 40 + RUN2 10 × 80 = 1,200; (5e7 − 1,200) // (7 · 2 · 1,600) = 2,232
    assert (50_000_000 - 1_200) // (7 * 2 * 1_600) == 2_232
    assert str(e.value).endswith("give freq = { from, to, points } with at most 2,232 points")
