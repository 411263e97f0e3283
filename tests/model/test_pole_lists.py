"""Long pole lists (issue 28 §2): refused for their count before the polynomial is formed, and
the conjugate check of a long list in O(N log N) — checked against the quadratic reference."""

from __future__ import annotations

import random

import pytest

from thesis1.cli import main
from thesis1.model import ModelError, parse_models
from thesis1.poles import CONJUGATE_TOL, missing_conjugate


def reference(poles, tol=CONJUGATE_TOL):
    """The earlier, quadratic check: pop the first pole, take its nearest conjugate."""
    remaining = [complex(p) for p in poles]
    while remaining:
        p = remaining.pop(0)
        if abs(p.imag) <= tol * max(1.0, abs(p)):
            continue
        target = p.conjugate()
        j = min(range(len(remaining)), key=lambda k: abs(remaining[k] - target), default=None)
        if j is None or abs(remaining[j] - target) > tol * max(1.0, abs(p)):
            return p
        remaining.pop(j)
    return None


def _random_list(rng: random.Random) -> list[complex]:
    poles: list[complex] = []
    for _ in range(rng.randint(0, 8)):
        kind = rng.choice(["real", "pair", "near", "alone", "twice"])
        p = complex(rng.choice([-1, -2.5, -1e3, 0.0, 3e-7]), rng.choice([1, 2.5, 1e4, 1e-6]))
        if kind == "real":
            poles.append(complex(p.real, rng.choice([0.0, 1e-12])))
        elif kind == "pair":
            poles += [p, p.conjugate()]
        elif kind == "near":                  # within the tolerance, not exact
            poles += [p, p.conjugate() * (1 + 1e-12)]
        elif kind == "alone":
            poles.append(rng.choice([p, p.conjugate()]))
        else:
            poles += [p, p, p.conjugate(), p.conjugate()]
    rng.shuffle(poles)
    return poles


def test_the_conjugate_check_agrees_with_the_quadratic_reference():
    rng = random.Random(28)
    found = 0
    for _ in range(3000):
        poles = _random_list(rng)
        want = reference(poles)
        got = missing_conjugate(poles)
        assert (got is None) == (want is None), poles
        if want is not None:
            found += 1
            assert got in poles and complex(got).conjugate() not in poles or \
                poles.count(got) > poles.count(complex(got).conjugate()), poles
    assert found > 500                                   # both outcomes exercised


@pytest.mark.parametrize("poles, first", [
    ([1 + 1j, 1 - 1j], None),
    ([1 + 1j], 1 + 1j),
    ([2, 1 - 1j], 1 - 1j),                               # in list order: the first missing
    ([-1 + 2j, -1 - 2j, -1 + 2j], -1 + 2j),              # counted with multiplicity
    ([3, -1 - 1j, -1 + 1j, 2 + 1j], 2 + 1j),
    ([1 + 1j, (1 - 1j) * (1 + 1e-12)], None),            # within CONJUGATE_TOL
    ([1 + 1j, (1 - 1j) * (1 + 1e-6)], 1 + 1j),
])
def test_the_first_pole_without_its_partner(poles, first):
    assert missing_conjugate(poles) == first


def test_a_long_list_is_checked_in_n_log_n():
    """200,000 poles: the quadratic check took most of a minute for 32,000 (≈ 40 minutes for
    these); exact pairs by a count, near ones by bisection."""
    k = 50_000
    exact = [complex(-i, i + 1) for i in range(k)] + [complex(-i, -(i + 1)) for i in range(k)]
    near = [complex(-i, i + 1) for i in range(k)] + \
        [complex(-i, -(i + 1)) * (1 + 1e-12) for i in range(k)]
    assert missing_conjugate(exact + near) is None
    assert missing_conjugate(exact + near + [complex(-7, 9)]) == complex(-7, 9)
    assert missing_conjugate(near[:-1]) == complex(-(k - 1), k)


def _model(count: int, extra: str = "") -> str:
    poles = ", ".join(f'"-{i + 1}+{i + 2}j", "-{i + 1}-{i + 2}j"' for i in range(count // 2))
    return (f'[[model]]\nname = "s"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n{extra}'
            f'poles = [{poles}]\n')


def test_32000_poles_on_a_2_state_model_are_refused_for_their_count(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text(_model(32_000))
    assert main(["run", str(f)]) == 2
    assert capsys.readouterr() == ("", f"thesis1: {f}: model 's': poles: expected 2 poles "
                                       f"(one per state), got 32000\n")


def test_the_count_comes_before_the_polynomial():
    """Three poles on two states whose polynomial would overflow: the count is what is said
    (it was "the characteristic polynomial of these poles overflows")."""
    text = ('[[model]]\nname = "s"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
            'pole_sets = [[-1, -2], [-1e120, -1e120, -1e120]]\n')
    with pytest.raises(ModelError) as e:
        parse_models(text, "m.toml")
    assert str(e.value) == ("m.toml: model 's': pole_sets[1]: expected 2 poles (one per "
                            "state), got 3")


def test_output_feedback_counts_its_p_poles_itself():
    text = ('[[model]]\nname = "s"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\nC = [[1, 0]]\n'
            'method = "output"\npoles = [-1, -2, -3]\n')
    with pytest.raises(ModelError) as e:
        parse_models(text, "m.toml")
    assert "output: expected p = rank C = 1 poles" in str(e.value) and "got 3" in str(e.value)
