"""Every write checked, notes never on stdout, one line for each failure (issue 17, items 2 and
5, the CLI's side) — by real processes: a file-size limit, a closed stderr, a memory limit."""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from tests.thesis_data import MODELS_TOML

THESIS1 = Path(sys.executable).parent / "thesis1"


def _thesis1(*args, preexec_fn=None, **kw) -> subprocess.CompletedProcess:
    kw.setdefault("stdout", subprocess.PIPE)
    kw.setdefault("stderr", subprocess.PIPE)
    return subprocess.run([str(THESIS1), *map(str, args)], timeout=120,
                          preexec_fn=preexec_fn, **kw)


def _file_size_limit(limit: int):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)     # EFBIG instead of a signal death
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


@pytest.mark.parametrize("fmt, limit", [("text", 10_000), ("text", 200_000), ("json", 10_000),
                                        ("json", 1_000_000)])
def test_a_report_into_a_full_file_is_exit_3_with_one_line(tmp_path, fmt, limit):
    """``thesis1 run FILE > small`` (a file-size limit stands for a full disk): the report
    stops at the limit and the command says so — exit 3, one line (was exit 0 in text)."""
    report = tmp_path / "report"
    with open(report, "wb") as f:
        res = _thesis1("run", MODELS_TOML, "--format", fmt, stdout=f,
                       preexec_fn=_file_size_limit(limit))
    assert report.stat().st_size == limit                  # it did hit the limit
    assert res.returncode == 3
    assert res.stderr == b"thesis1: cannot write to standard output: File too large\n"


def test_the_text_report_within_the_limit_is_whole_and_exit_0(tmp_path):
    # the listing without its figures: the size limit does not care what the bytes are
    whole = _thesis1("run", MODELS_TOML, "--no-plots").stdout
    assert len(whole) > 200_000
    report = tmp_path / "report"
    with open(report, "wb") as f:
        res = _thesis1("run", MODELS_TOML, "--no-plots", stdout=f,
                       preexec_fn=_file_size_limit(len(whole) + 1))
    assert res.returncode == 0 and report.read_bytes() == whole


def test_with_stderr_closed_the_json_on_stdout_is_still_json(tmp_path):
    """``--format json --out o 2>&-``: the ``wrote …`` notes go nowhere, not into stdout."""
    out = tmp_path / "o"
    res = _thesis1("run", MODELS_TOML, "--format", "json", "--out", out,
                   stderr=subprocess.DEVNULL, preexec_fn=lambda: os.close(2))
    assert res.returncode == 0
    doc = json.loads(res.stdout)
    assert doc["runs"] and (out / (out / "latest").read_text().strip()
                          / "thesis1-results.json").read_bytes() == \
        res.stdout
    assert b"wrote" not in res.stdout


def test_with_stderr_closed_a_failure_still_has_its_exit_code():
    res = _thesis1("run", "/nonexistent.toml", stderr=subprocess.DEVNULL,
                   preexec_fn=lambda: os.close(2))
    assert res.returncode == 2 and res.stdout == b""


@pytest.mark.parametrize("kilobytes", [60_000, 100_000, 150_000])
def test_a_memory_limit_too_small_to_start_is_exit_3_with_one_line(kilobytes):
    """``ulimit -v`` below what numpy and OpenBLAS need: one line, exit 3 (OpenBLAS would
    print its own error and exit 1; an import would give a traceback)."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (kilobytes * 1024, kilobytes * 1024))

    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS",
                                                           "OMP_NUM_THREADS")}
    env["OPENBLAS_NUM_THREADS"] = "2"
    res = _thesis1("run", MODELS_TOML, preexec_fn=limit, env=env)
    assert res.returncode == 3 and res.stdout == b""
    assert res.stderr == (f"thesis1: out of memory: the address-space limit (ulimit -v) is "
                          f"{kilobytes} kB; numpy and OpenBLAS (2 threads) need about "
                          f"198656 kB to start; OPENBLAS_NUM_THREADS=1 needs less\n").encode()


def test_a_failed_import_is_exit_3_with_one_line(tmp_path):
    """numpy that cannot be imported (here: shadowed by a broken one) — one line, exit 3."""
    (tmp_path / "numpy").mkdir()
    (tmp_path / "numpy" / "__init__.py").write_text("raise ImportError('libopenblas.so: failed "
                                                    "to map segment from shared object')\n")
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    res = _thesis1("run", MODELS_TOML, env=env)
    assert res.returncode == 3 and res.stdout == b""
    lines = res.stderr.decode().splitlines()
    assert len(lines) == 1 and lines[0].startswith("thesis1: out of memory or a broken "
                                                   "install: cannot import numpy: ")


def test_out_naming_a_file_says_it_is_not_a_folder(tmp_path):
    f = tmp_path / "afile"
    f.write_text("mine\n")
    res = _thesis1("run", MODELS_TOML, "--out", f)
    assert (res.returncode, res.stdout) == (2, b"")
    assert res.stderr == f"thesis1: --out {f}: is a file, not a folder\n".encode()
    res = _thesis1("run", MODELS_TOML, "--out", f / "sub")
    assert res.stderr == (f"thesis1: --out {f / 'sub'}: is inside {f}, which is a file, not a "
                          f"folder\n").encode()
    assert f.read_text() == "mine\n"


def test_method_in_capitals_gets_did_you_mean():
    res = _thesis1("run", MODELS_TOML, "--method", "ROBUST")
    assert (res.returncode, res.stdout) == (2, b"")
    assert res.stderr == (b"thesis1: --method: expected one of luenberger, ackermann, direct, "
                          b"modal, robust, output, lqr, got 'ROBUST' (did you mean 'robust'?)\n")


def test_a_message_with_control_characters_stays_one_line(tmp_path):
    """A models file named with a newline and an escape: the message is one line."""
    f = tmp_path / "a\nthesis1: forged\x1b[2J.toml"
    res = _thesis1("run", f)
    assert res.returncode == 2
    assert res.stderr.count(b"\n") == 1 and b"\x1b" not in res.stderr
    assert b"a\\nthesis1: forged\\x1b[2J.toml" in res.stderr


def test_hashed_stems_lead_back_to_their_models(tmp_path):
    """``a/b`` and ``a b`` share a slug: the files get hashed stems, and the manifest and the
    JSON name each stem's model and pole set."""
    import hashlib

    f = tmp_path / "m.toml"
    f.write_text("".join(f'[[model]]\nname = "{n}"\nA = [[0, 1], [-2, -3]]\nB = [[0], [1]]\n'
                         f'pole_sets = [[-1, -2], [-3, -4]]\n' for n in ("a/b", "a b")))
    out = tmp_path / "o"
    res = _thesis1("run", f, "--format", "json", "--out", out)
    assert res.returncode == 0
    h = {n: hashlib.sha1(n.encode()).hexdigest()[:6] for n in ("a/b", "a b")}
    want = [(n, k, f"a-b-{h[n]}-set{k}") for n in ("a/b", "a b") for k in (1, 2)]
    folder = out / (out / "latest").read_text().strip()
    manifest = json.loads((folder / ".thesis1-manifest.json").read_text())
    assert [(r["model"], r["pole_set"], r["stem"]) for r in manifest["runs"]] == want
    doc = json.loads(res.stdout)
    assert [(r["model"], r["pole_set"], r["stem"]) for r in doc["runs"]] == want
    for _, _, stem in want:
        assert (folder / f"{stem}-run1.csv").is_file()


def test_without_out_the_json_is_the_documented_document():
    """No set, no stems: the JSON's runs are model, pole_set, poles, ok, error, warnings,
    notes, stages (README, JSON)."""
    doc = json.loads(_thesis1("run", MODELS_TOML, "--format", "json", "--model", "III").stdout)
    assert list(doc) == ["thesis1", "file", "runs"]
    assert [list(r)[:8] for r in doc["runs"]] == [["model", "pole_set", "poles", "ok", "error",
                                                   "warnings", "notes", "stages"]] * 2


def test_compare_applies_the_trace_cap(tmp_path):
    """One run of 4 states and 10⁷ RUN2 steps holds 50,000,040 values: refused up front."""
    f = tmp_path / "long.toml"
    f.write_text('[[model]]\nname = "long"\n'
                 'A = [[0, 1, 0, 0], [-2, -3, 0, 0], [0, 0, 0, 1], [0, 0, -1, -1]]\n'
                 'B = [[0], [1], [0], [1]]\npoles = [-1, -2, -3, -4]\n'
                 'run1 = { steps = 10 }\nrun2 = { steps = 10000000 }\n')
    res = _thesis1("compare", f)
    assert (res.returncode, res.stdout) == (2, b"")
    assert res.stderr == (f"thesis1: {f}: model 'long': run2.steps: 10 RUN1 steps × n = 4 + "
                          f"10000000 RUN2 steps × (n + m) = 5: 50,000,040 trace values, more "
                          f"than the 50,000,000 one run may hold; lower steps (raise dt)\n"
                          ).encode()
