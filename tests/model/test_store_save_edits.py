"""thesis1.model.store.save_edits: only the keys edited in the app are written into the file
as it is now; line endings (mixed stay mixed), mode and owner kept; an appended model starts
its own line; a killed save's leftovers removed."""

from __future__ import annotations

import os
import shutil

import pytest

from thesis1.model.store import Edit, remove_leftovers, save_edits
from thesis1.model import load_models, parse_models

from tests.thesis_data import MODELS_TOML

TEXT = MODELS_TOML.read_text(encoding="utf-8")


def _mixed() -> str:
    """The bundled file with every third line ending in CRLF and no final newline."""
    lines = TEXT.splitlines(keepends=True)
    return "".join(x.replace("\n", "\r\n") if i % 3 == 0 else x
                   for i, x in enumerate(lines)).rstrip("\r\n")


def test_mixed_line_endings_stay_mixed_and_an_appended_model_starts_its_own_line(tmp_path):
    src = tmp_path / "m.toml"
    original = _mixed()
    src.write_bytes(original.encode())
    base = {m.name: m for m in load_models(src)}
    mass = base["III"].with_values(mass=30.0)
    copy = base["III"].with_values(name="III-copy")
    saved = save_edits(src, [Edit(base["III"], mass, {"mass": "30"}), Edit(None, copy)])
    assert saved.summary() == "III (mass); III-copy (new)"
    out = src.read_bytes().decode()
    old_lines, new_lines = original.splitlines(keepends=True), out.splitlines(keepends=True)
    # every line that was there is there with its own ending, but the two that changed
    changed = [(a, b) for a, b in zip(old_lines, new_lines) if a != b]
    assert changed == [("mass = 25.0\r\n", "mass = 30\r\n"),
                       (old_lines[-1], old_lines[-1] + "\n")]
    assert new_lines[len(old_lines)] == "[[model]]\n"      # not glued to the last line
    back = {m.name: m for m in parse_models(out)}
    assert back["III"] == mass and back["III-copy"] == copy


def test_untouched_models_are_byte_for_byte_and_mode_kept(tmp_path):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    src.chmod(0o640)
    base = {m.name: m for m in load_models(src)}
    save_edits(src, [Edit(m, m) for m in base.values()]
               + [Edit(base["IV"], base["IV"].with_values(viscosity=0.2))])
    out = src.read_text()
    assert [(a, b) for a, b in zip(TEXT.splitlines(), out.splitlines()) if a != b] == [
        ("viscosity = 0.103", "viscosity = 0.2")]
    assert oct(src.stat().st_mode & 0o777) == "0o640"


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="giving a file to another owner needs root")
def test_the_owner_is_kept(tmp_path):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    os.chown(src, 12345, 23456)
    base = {m.name: m for m in load_models(src)}
    save_edits(src, [Edit(base["IV"], base["IV"].with_values(mass=30.0))])
    st = src.stat()
    assert (st.st_uid, st.st_gid) == (12345, 23456)


def test_leftovers_of_this_file_only_are_removed(tmp_path):
    src = tmp_path / "m.toml"
    shutil.copy(MODELS_TOML, src)
    mine = tmp_path / ".m.toml.a1b2c3d4e5f6.tmp"
    not_hex = tmp_path / ".m.toml.notahexname.tmp"
    other = tmp_path / ".n.toml.a1b2c3d4e5f6.tmp"
    for p in (mine, not_hex, other):
        p.write_text("x")
    assert remove_leftovers(src) == [mine]
    assert not mine.exists() and not_hex.exists() and other.exists()


def test_a_file_with_cr_only_line_endings_keeps_them(tmp_path):
    """Old Mac files end lines with CR alone: saved, every line still ends in CR (issue 28
    §4: they were rewritten with LF)."""
    src = tmp_path / "m.toml"
    original = TEXT.replace("\n", "\r")
    src.write_bytes(original.encode())
    base = {m.name: m for m in load_models(src)}
    save_edits(src, [Edit(base["IV"], base["IV"].with_values(mass=30.0), {"mass": "30"})])
    out = src.read_bytes().decode()
    assert "\n" not in out
    old_lines, new_lines = original.split("\r"), out.split("\r")
    assert [(a, b) for a, b in zip(old_lines, new_lines) if a != b] == [
        ("mass = 25.0", "mass = 30")]
    assert len(old_lines) == len(new_lines)
    assert {m.name: m for m in load_models(src)}["IV"].rotor.mass == 30.0
