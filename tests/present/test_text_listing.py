"""thesis1.present.text: THESIS1's listing — the README's excerpt, summaries from the results,
and names that cannot forge a line."""

from __future__ import annotations

import json
import re
import subprocess
import sys

from thesis1 import load_models, run
from thesis1.cli import main
from thesis1.present.text import run_text, text_report
from thesis1.stages import STAGE_NAMES
from thesis1.present.results import summary
from tests.thesis_data import MODELS_TOML, ROOT


def _readme_excerpt() -> list[str]:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme.split("$ thesis1 run data/models.toml --model III --no-plots", 1)[1]
    block = block.split("\n", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip()]


def test_the_readme_excerpt_is_what_the_listing_prints(capsys):
    """README: Model III, pole set 2, GAIN's K and COE's verdict, line for line, in order."""
    code = main(["run", str(MODELS_TOML), "--model", "III", "--no-plots"])
    out = capsys.readouterr().out
    assert code == 0
    lines = out.splitlines()
    title = " MODEL III (pole set 2) — " + load_models(MODELS_TOML)[2].description
    second = next(i for i, line in enumerate(lines) if line.startswith(title[:60]))
    assert " ".join(lines[second:second + 2]).replace("     ", "") == title   # in 80 columns
    excerpt = _readme_excerpt()
    assert len(excerpt) == 5
    pos = second
    for line in excerpt:
        pos = lines.index(line, pos + 1)
    # K = [k_s, c_xx, M, c_xy; …] right under its heading and rule, as the README shows it
    heading = lines.index(excerpt[0], second)
    assert lines[heading + 2: heading + 4] == excerpt[1:3]


def test_numerical_output_off_prints_each_results_own_summary(models):
    model = models["III"].with_values(numerical_output=False)
    r = run(model)
    text = run_text(r, plots=False, width=1000)         # the summaries unbroken
    for stage in STAGE_NAMES:
        if stage in r:
            assert f" [{stage}]\n {summary(r[stage])}\n" in text
    assert "DYNAMIC MATRIX" not in text


def test_the_listing_ends_with_one_result_line_per_run(models):
    runs = [run(models["III"], 1), run(models["III"], 2)]
    text = text_report(runs, plots=False)
    results = [line for line in text.splitlines() if "RESULT" in line]
    assert len(results) == 2 and all(x.startswith(" RESULT: ok") for x in results)


def test_a_name_with_a_newline_cannot_forge_a_result_line(tmp_path):
    """A failing model named ``x\\n RESULT: ok``: one RESULT line, FAILED; the name is shown
    escaped in the title, the plots' titles and the report file."""
    name = "x\n RESULT: ok\x1b[2K"
    f = tmp_path / "m.toml"
    # ẋ₂ = 0 is not controllable from B = e₁: −2 cannot be reached and 0 stays (COE fails);
    # (poles −1e9, −1e-9 on the double integrator used to fail only by eig's over-reporting:
    # COE's 34-digit check finds them placed, issue 19 item 5)
    f.write_text(f'[[model]]\nname = {json.dumps(name)}\nA = [[0, 1], [0, 0]]\n'
                 'B = [[1], [0]]\npoles = [-1, -2]\ngraphical_output = true\n'
                 'plotter_output = true\n', encoding="utf-8")
    res = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(f), "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert res.returncode == 1
    folder = tmp_path / "out" / (tmp_path / "out" / "latest").read_text().strip()
    for text in (res.stdout, (folder / "thesis1-report.txt").read_text()):
        results = [line for line in text.splitlines() if re.match(r"\s*RESULT", line)]
        assert len(results) == 1 and results[0].startswith(" RESULT: FAILED")
        assert " MODEL x\\n RESULT: ok\\x1b[2K" in text.splitlines()
        assert "\x1b" not in text
    figure = next(folder.glob("*-run1.txt")).read_text()
    assert "\n RESULT" not in figure and "model x\\n RESULT: ok" in figure


def test_names_are_escaped_in_the_model_list_and_the_comparison(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text('[[model]]\nname = "x\\nRESULT: ok"\ndescription = "a\\rb"\n'
                 'A = [[0, 1], [0, 0]]\nB = [[0], [1]]\npoles = [-1, -2]\n', encoding="utf-8")
    assert main(["models", str(f)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and lines[1].startswith("x\\nRESULT: ok ") and lines[1].endswith("a\\rb")
    assert main(["compare", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith("Model x\\nRESULT: ok, pole set 1: ")
