"""Every relative link of the README, docs/ and benchmarks/RESULTS.md names a file that is there
and, with a ``#fragment``, a heading of that file (GitHub's anchors: lower case, punctuation
dropped, spaces as hyphens)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
        ROOT / "benchmarks" / "RESULTS.md"]


def _slug(heading: str) -> str:
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    out, fenced = set(), False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            out.add(_slug(line.lstrip("#")))
    return out


def test_the_slug_is_githubs():
    assert _slug(" Stability margins: a finding about the thesis's design") == \
        "stability-margins-a-finding-about-the-thesiss-design"
    assert _slug("Models (TOML)") == "models-toml"


def test_every_relative_link_resolves():
    broken = []
    for doc in DOCS:
        for target in re.findall(r"\]\(([^)\s]+)\)", doc.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+:", target):
                continue
            path, _, fragment = target.partition("#")
            file = (doc.parent / path).resolve() if path else doc
            if not file.exists():
                broken.append(f"{doc.name}: {target} (no file)")
            elif fragment and file.suffix == ".md" and fragment not in _anchors(file):
                broken.append(f"{doc.name}: {target} (no heading)")
    assert broken == []


def test_the_quickstart_block_is_the_two_commands_ci_runs():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("\n## Quickstart\n", 1)[1].split("\n## ", 1)[0]
    block = section.split("```sh\n", 1)[1].split("\n```", 1)[0]
    assert block.splitlines() == [
        "python3 -m venv .venv && .venv/bin/pip install . && .venv/bin/thesis1 run "
        "data/models.toml",
        ".venv/bin/pip install '.[test]' && .venv/bin/python -m pytest -q"]
