"""One import path: ``thesis1.model`` holds the model layer's names, each choice tuple is
declared once (thesis1.choices) and the schema, the engine and the command line use that same
object."""

from __future__ import annotations

import subprocess
import sys

import pytest

import thesis1
import thesis1.model as model
from thesis1 import choices


def test_every_exported_name_resolves():
    for name in model.__all__:
        assert getattr(model, name) is not None, name


def test_the_package_exports_are_the_model_layers():
    for name in ("load_models", "parse_models", "Model", "Rotor", "ModelError",
                 "bundled_models_path"):
        assert getattr(thesis1, name) is getattr(model, name)


def test_saving_is_loaded_only_when_asked_for():
    code = ("import sys, thesis1.model as m; assert 'tomlkit' not in sys.modules; "
            "m.save_models; assert 'tomlkit' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.parametrize("key,tuple_name", [
    ("method", "METHODS"), ("desired_form", "DESIRED_FORMS"), ("selection", "SELECTIONS"),
    ("film", "FILMS"), ("angle_unit", "ANGLE_UNITS"), ("convention", "CONVENTIONS")])
def test_each_choice_of_the_schema_is_the_one_tuple(key, tuple_name):
    declared = getattr(choices, tuple_name)
    assert model.FIELD[key].choices is declared is getattr(model, tuple_name)
    assert model.FIELD[key].default == declared[0]


def test_the_engine_and_the_command_line_check_against_the_same_tuples():
    from thesis1 import canonical, placement
    from thesis1.analysis import compare
    from thesis1.cli import compare as cli_compare
    from thesis1.cli import run as cli_run

    assert model.FIELD["direct"].sub("objective").choices is choices.DIRECT_OBJECTIVES
    assert placement.METHODS is choices.METHODS
    assert canonical.DESIRED_FORMS is compare.DESIRED_FORMS is choices.DESIRED_FORMS
    assert cli_run.DESIRED_FORMS is cli_compare.DESIRED_FORMS is choices.DESIRED_FORMS
    with pytest.raises(ValueError, match="selection must be 'rows' or 'columns'"):
        canonical.crate_search([[0.0]], [[1.0]], selection="diagonal")
