"""thesis1.io: the one writer of a file (whole or not at all, on a really full disk too), the
folder lock, a killed write's leftovers, and line endings kept in linear time."""

from __future__ import annotations

import ast
import difflib
import errno
import os
import random
import re
import stat
from pathlib import Path

import pytest

from thesis1 import io as tio

from tests.full_disk import full_tmpfs
from thesis1.io import (Changed, Locked, Unsafe, atomic_write, folder_lock, keep_line_endings,
                        remove_leftovers, split_lines)

IO_PY = Path(tio.__file__)


def test_io_is_the_bottom_of_the_graph():
    """io.py imports nothing of thesis1 and nothing numeric (the CLI's --help and the model
    layer load it)."""
    tree = ast.parse(IO_PY.read_text(encoding="utf-8"))
    names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import)
             for a in n.names}
    names |= {n.module.split(".")[0] for n in ast.walk(tree)
              if isinstance(n, ast.ImportFrom) and n.module and not n.level}
    assert not any(isinstance(n, ast.ImportFrom) and n.level for n in ast.walk(tree))
    assert names <= {"__future__", "bisect", "contextlib", "difflib", "errno", "os", "re",
                     "stat", "time", "pathlib", "typing", "fcntl"}


# -- the writer -----------------------------------------------------------------------------

def test_a_new_file_gets_the_umask_and_an_old_one_keeps_its_mode(tmp_path):
    old = os.umask(0o027)
    try:
        fresh = atomic_write(tmp_path / "new.txt", "a\r\nb")
    finally:
        os.umask(old)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o640
    assert fresh.read_bytes() == b"a\r\nb"                 # text as it stands: no translation
    kept = tmp_path / "kept.txt"
    kept.write_text("x")
    kept.chmod(0o604)
    atomic_write(kept, b"y", durable=True, keep_owner=True)
    assert (stat.S_IMODE(kept.stat().st_mode), kept.read_bytes()) == (0o604, b"y")


def test_a_link_stays_a_link_and_its_target_is_written(tmp_path):
    target = tmp_path / "real.toml"
    target.write_text("old")
    link = tmp_path / "link.toml"
    link.symlink_to(target)
    assert atomic_write(link, "new", keep_owner=True) == target
    assert link.is_symlink() and target.read_text() == "new"


def test_a_check_before_the_rename_cancels_and_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "m.toml"
    path.write_bytes(b"theirs")

    def changed():
        raise Changed(str(path))

    with pytest.raises(Changed):
        atomic_write(path, b"mine", keep_owner=True, before_replace=changed)
    assert path.read_bytes() == b"theirs" and sorted(tmp_path.iterdir()) == [path]


def test_a_file_with_two_names_is_refused(tmp_path):
    path = tmp_path / "m.toml"
    path.write_bytes(b"one")
    os.link(path, tmp_path / "other-name.toml")
    with pytest.raises(Unsafe) as e:
        atomic_write(path, b"two", keep_owner=True)
    assert str(e.value) == (f"has 2 names (hard links) in the folder {tmp_path} or beside it, "
                            f"and a save replaces this name only: not written")
    assert path.read_bytes() == b"one"


def test_leftovers_of_this_file_only_are_removed(tmp_path):
    src = tmp_path / "m.toml"
    src.write_text("x")
    mine = tmp_path / ".m.toml.a1b2c3d4e5f6.tmp"
    others = [tmp_path / ".m.toml.notahexname.tmp", tmp_path / ".n.toml.a1b2c3d4e5f6.tmp"]
    for p in [mine, *others]:
        p.write_text("x")
    assert remove_leftovers(src) == [mine]
    assert all(p.exists() for p in others)


def test_a_callers_temporary_name_is_the_one_written_and_swept_by_its_sweep(tmp_path):
    """``temp_name`` names the temporary file beside the target (the output folder's
    ``.thesis1-tmp-<pid>-<hex>-<host>``): it is there, complete, just before the rename, gone
    after; a write that fails leaves nothing; and a killed write's file of that name is the
    output folder's sweep's to remove, not io's (``.NAME.<hex>.tmp`` only)."""
    from thesis1 import output_set

    target = tmp_path / "fig.txt"
    target.write_text("old")
    target.chmod(0o640)
    seen = []

    def check():
        (tmp,) = [p for p in tmp_path.iterdir() if p != target]
        seen.append((tmp.name, tmp.read_bytes()))

    atomic_write(target, b"new", temp_name=output_set.temp_name, before_replace=check)
    ((name, data),) = seen
    assert re.fullmatch(rf"\.thesis1-tmp-{os.getpid()}-[0-9a-f]{{12}}-.+", name)
    assert data == b"new"
    assert sorted(tmp_path.iterdir()) == [target] and target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640            # the mode kept

    def give_up():
        raise Changed()

    with pytest.raises(Changed):
        atomic_write(target, b"newer", temp_name=output_set.temp_name, before_replace=give_up)
    assert sorted(tmp_path.iterdir()) == [target] and target.read_bytes() == b"new"
    left = tmp_path / output_set.temp_name()
    left.write_bytes(b"half")
    assert remove_leftovers(target) == [] and left.exists()     # not io's name


# -- a really full disk ---------------------------------------------------------------------

def test_a_full_disk_leaves_the_file_byte_for_byte(tmp_path):
    with full_tmpfs() as (where, fill):
        path = where / "m.toml"
        original = os.urandom(5000)
        path.write_bytes(original)
        fill()
        with pytest.raises(OSError) as e:
            atomic_write(path, original + b"more" * 5000, durable=True, keep_owner=True)
        assert e.value.errno == errno.ENOSPC
        assert path.read_bytes() == original
        assert sorted(p.name for p in where.iterdir()) == ["filler", "m.toml"]


# -- the lock -------------------------------------------------------------------------------

def test_a_second_save_in_the_folder_waits_for_the_first(tmp_path):
    path = tmp_path / "m.toml"
    with folder_lock(path) as held:
        assert held
        with pytest.raises(Locked) as e:
            with folder_lock(path, wait=0.05):
                pass
        assert e.value.strerror == (f"another program has been saving in {tmp_path} for "
                                    f"0.05 s")
    with folder_lock(path) as again:                 # released: taken at once
        assert again
    assert sorted(tmp_path.iterdir()) == []          # no lock file left


# -- line endings ---------------------------------------------------------------------------

def _reference(original: str, out: str) -> str:
    """The endings kept by a full difflib diff of the lines (the quadratic way, the rule
    the same): the reference for small texts."""
    old = split_lines(original)
    ends = [e for _, e in old if e]
    common = max(("\r\n", "\r", "\n"), key=ends.count)
    new = out.split("\n")
    open_end = new[-1] != ""
    if not open_end:
        new.pop()
    bare = [line for line, _ in old]
    result = []
    sm = difflib.SequenceMatcher(None, bare, new, autojunk=False)
    for op, i1, i2, j1, j2 in sm.get_opcodes():
        for j in range(j1, j2):
            i = i1 + (j - j1)
            if op == "equal":
                result.append(new[j] + (old[i][1] or common))
            else:
                result.append(new[j] + (old[i][1] if i < i2 and old[i][1] else common))
    if open_end:
        result[-1] = new[-1]
    return "".join(result)


def test_each_line_keeps_its_own_ending():
    assert keep_line_endings("a = 1\r\nb = 2\r\n", "a = 1\nb = 3\nc = 4\n") == \
        "a = 1\r\nb = 3\r\nc = 4\r\n"
    # CR-only (old Mac files): kept, not rewritten with LF (issue 28 §4)
    assert keep_line_endings("a = 1\rb = 2\r", "a = 1\nb = 3\n") == "a = 1\rb = 3\r"
    # mixed stay mixed; a new line gets the most common ending
    assert keep_line_endings("a\r\nb\nc\r\n", "a\nb\nx\nc\n") == "a\r\nb\nx\r\nc\r\n"
    # LF only: as it is; only CR, LF and CRLF end lines (not a form feed, not U+2028)
    assert keep_line_endings("a\nb\n", "a\nc\n") == "a\nc\n"
    assert split_lines("a\x0cb\r\nc\u2028d") == [("a\x0cb", "\r\n"), ("c\u2028d", "")]


def test_the_endings_agree_with_a_full_diff_on_small_edits():
    rng = random.Random(1988)
    compared = 0
    for _ in range(400):
        pool = ["[[model]]", "", "mass = 25.0"] if rng.random() < 0.5 else []
        lines = [rng.choice(pool + [f"k{rng.randrange(400)} = 1"])
                 for _ in range(rng.randrange(1, 40))]
        ends = [rng.choice(["\r\n", "\n", "\r"]) for _ in lines]
        original = "".join(a + b for a, b in zip(lines, ends))
        lines = [line for line, _ in split_lines(original)]     # "x\r" + "\n" is one line
        edited = list(lines)
        for _ in range(rng.randrange(0, 4)):
            k = rng.randrange(len(edited) + 1)
            if rng.random() < 0.5:
                edited.insert(k, f"poles = [-{rng.randrange(9)}]")
            elif edited:
                edited[min(k, len(edited) - 1)] = "mass = 30"
        out = "\n".join(edited) + "\n"
        mine, ref = keep_line_endings(original, out), _reference(original, out)
        assert mine.replace("\r\n", "\n").replace("\r", "\n") == out
        # the same endings wherever the full diff's alignment is the only one possible
        if len(set(lines)) == len(lines):
            assert mine == ref
            compared += 1
    assert compared > 100


def test_a_2000_model_file_is_aligned_in_linear_pieces(monkeypatch):
    """Saving 2,000 CRLF models once took 24 s in a difflib diff of all 12,000 lines (each
    of its steps scans every line: quadratic).  Now no piece given to difflib is larger than
    LIMIT (lines × lines), so the work is at most √LIMIT per line; every line keeps its
    CRLF, the edited one too."""
    models = "".join(f'[[model]]\r\nname = "m{i:04d}"\r\nA = [[0, 1], [0, 0]]\r\n'
                     f'B = [[0], [1]]\r\npoles = [-1, -2]\r\n\r\n' for i in range(2000))
    text = models.replace("\r\n", "\n")
    out = text.replace('name = "m1000"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -2]',
                       'name = "m1000"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-3, -4]')
    out += '[[model]]\nname = "new"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -2]\n'
    sizes = []
    real = difflib.SequenceMatcher

    def recording(junk, a, b, autojunk):
        sizes.append(len(a) * len(b))
        return real(junk, a, b, autojunk=autojunk)

    monkeypatch.setattr(tio.difflib, "SequenceMatcher", recording)
    kept = keep_line_endings(models, out)
    assert kept == out.replace("\n", "\r\n")
    assert max(sizes, default=0) <= tio.LIMIT


# -- one writer, one pipeline (issue 24 §2, §3) ----------------------------------------------

def _calls(path: Path) -> set[str]:
    """``module.function`` of every call of an attribute of a name (``os.replace``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {f"{n.func.value.id}.{n.func.attr}" for n in ast.walk(tree)
            if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
            and isinstance(n.func.value, ast.Name)}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}


def test_one_atomic_writer_and_one_save_pipeline():
    """Only io.py replaces files: the output set's ``latest`` pointer and the figures go
    through io.atomic_write too, named by output_set.temp_name (the names its leftover sweep
    knows); output_set.py only renames a whole set's folder into place (no file replaced, no
    link); the model layer writes nothing itself; the save modules stack toml_edit → merge →
    store, and the app saves through store.save_edits alone."""
    package = IO_PY.parent
    writers = {str(p.relative_to(package)) for p in package.rglob("*.py")
               if _calls(p) & {"os.replace", "os.rename", "os.fsync"}}
    assert writers == {"io.py", "output_set.py"}
    output_set = (package / "output_set.py").read_text(encoding="utf-8")
    assert "os.replace(" not in output_set and output_set.count("os.rename(") == 1
    assert "os.symlink(" not in output_set and "def replace_file" not in output_set
    for user in (package / "output_set.py", package / "present" / "figures.py"):
        assert "atomic_write(" in user.read_text(encoding="utf-8")
    model = package / "model"
    assert not any(_calls(p) & {"os.open", "os.write", "os.fdopen"} or "open(" in
                   p.read_text(encoding="utf-8").replace("os.open(", "")
                   for p in (model / "store.py", model / "merge.py", model / "toml_edit.py"))
    assert not _imports(model / "toml_edit.py") & {"merge", "store"}
    assert "store" not in _imports(model / "merge.py")
    app = package / "app"
    users = {p.name for p in app.glob("*.py")
             for n in ast.walk(ast.parse(p.read_text(encoding="utf-8")))
             if isinstance(n, ast.ImportFrom) and "save_edits" in {a.name for a in n.names}}
    assert users == {"session.py"}


def test_a_save_under_way_keeps_its_temporary_file(tmp_path):
    """Another app opening the file while a save holds the folder's lock does not take the
    save's temporary file for a leftover."""
    src = tmp_path / "m.toml"
    src.write_text("x")
    tmp = tmp_path / ".m.toml.a1b2c3d4e5f6.tmp"
    tmp.write_text("the save's new text")
    with folder_lock(src):
        assert remove_leftovers(src) == [] and tmp.exists()
    assert remove_leftovers(src) == [tmp] and not tmp.exists()
