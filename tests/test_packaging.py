"""The installed package is the source tree: every subpackage listed, data/models.toml bundled."""

from __future__ import annotations

import tomllib

from tests.thesis_data import ROOT


def test_every_subpackage_is_listed_in_pyproject():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for p in (ROOT / "thesis1").rglob("__init__.py")}
    assert found | {"thesis1.data"} == listed
    assert config["package-dir"] == {"thesis1.data": "data"}
    assert "*.toml" in config["package-data"]["thesis1.data"]


def test_plotext_is_pinned_to_the_5_3_line_its_figure_adapter_was_written_for():
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    assert any(d.replace(" ", "") == "plotext>=5.3.2,<5.4" for d in deps)
    assert any(d.startswith("textual==") for d in deps)
