"""DEIG's desired form: THESIS1's single companion matrix (eq. 2.71) against one companion block per
controllability index, checked against a 60-digit construction and on random MIMO systems; the
companion rows of the desired poles; poles from specifications shown with their formulas."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from thesis1 import canonical
from thesis1.model import parse_models
from thesis1.placement import place
from thesis1.poles import match_poles
from thesis1.stages import run
from thesis1.present.findings import finding_text
from thesis1.present.results import sections, to_json

mp.mp.dps = 60


def mp_companion_gain(A, B, indices, blocks):
    """K = K̂ T of eq. 2.74/2.76 in 60-digit arithmetic, independently of thesis1.canonical:
    P = [b_1 … A^{p_1−1} b_1, …] (eq. 2.55), e_i = row k_i of P⁻¹ (eq. 2.62), T = [e_i A^j]
    (eq. 2.63), Â = T A T⁻¹, B̂ = T B, A* block diagonal of the companion blocks of ``blocks``
    (one block = THESIS1's form), K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ)."""
    A = mp.matrix(A.tolist())
    B = mp.matrix(B.tolist())
    n = A.rows
    cols = []
    for i, p in enumerate(indices):
        v = B[:, i]
        for _ in range(p):
            cols.append(v)
            v = A * v
    P = mp.matrix(n, n)
    for j, c in enumerate(cols):
        P[:, j] = c
    Pinv = P ** -1
    rows_k = np.cumsum([p for p in indices if p]).tolist()
    T = mp.matrix(n, n)
    r = 0
    for k, p in zip(rows_k, [p for p in indices if p]):
        e = Pinv[k - 1, :]
        for _ in range(p):
            T[r, :] = e
            e = e * A
            r += 1
    Ah = T * A * T ** -1
    Bh = T * B
    AD = mp.matrix(n, n)
    start = 0
    for block in blocks:
        poly = [mp.mpf(1)]
        for z in block:                              # Π (s − z), real for conjugate pairs
            z = mp.mpc(z.real, z.imag)
            poly = [a - z * b for a, b in zip(poly + [0], [0] + poly)]
        d = len(block)
        for i in range(d - 1):
            AD[start + i, start + i + 1] = 1
        for j in range(d):
            AD[start + d - 1, start + j] = -mp.re(poly[d - j])
        start += d
    idx = [k - 1 for k in rows_k]
    Am = mp.matrix([[Ah[i, j] for j in range(n)] for i in idx])
    Bm = mp.matrix([[Bh[i, j] for j in range(B.cols)] for i in idx])
    Dm = mp.matrix([[AD[i, j] for j in range(n)] for i in idx])
    K = (Bm ** -1) * (Dm - Am) * T
    return np.array([[float(K[i, j]) for j in range(n)] for i in range(K.rows)])


def random_system(n, m, seed):
    rng = np.random.default_rng(seed)
    return rng.standard_normal((n, n)), rng.standard_normal((n, m))


def test_both_forms_match_a_60_digit_construction():
    A, B = random_system(4, 2, 7)
    poles = [-2.0, -2.0, -3.0, -3.0]
    crate = canonical.crate_search(A, B)
    assert crate.indices == (2, 2)
    single = canonical.companion_design(A, B, poles)
    exact_single = mp_companion_gain(A, B, crate.indices, [poles])
    assert np.allclose(single.K, exact_single, rtol=1e-6, atol=0)
    blocks = canonical.companion_design(A, B, poles, form="blocks")
    form = canonical.desired_form(poles, crate.indices, "blocks")
    assert sorted(map(sorted, [[z.real for z in b] for b in form.partition])) == \
        [[-3.0, -2.0], [-3.0, -2.0]]                   # the repeated roots dealt apart
    exact_blocks = mp_companion_gain(A, B, crate.indices, form.partition)
    assert np.allclose(blocks.K, exact_blocks, rtol=1e-11, atol=0)


def test_repeated_poles_land_far_better_in_blocks():
    """(−2, −2, −3, −3) on a random 4×2 system: the single companion loses ~6 digits (a double
    root of a degree-4 polynomial), the blocks keep ≥ 11, as Tits–Yang (scipy) does."""
    A, B = random_system(4, 2, 7)
    poles = [-2.0, -2.0, -3.0, -3.0]
    errors = {}
    for form in ("companion", "blocks"):
        K = canonical.companion_design(A, B, poles, form=form).K
        errors[form] = match_poles(np.linalg.eigvals(A + B @ K), poles)[1].max()
    from scipy.signal import place_poles

    K_scipy = -place_poles(A, B, poles).gain_matrix
    scipy_error = match_poles(np.linalg.eigvals(A + B @ K_scipy), poles)[1].max()
    assert errors["blocks"] < 1e-11 and scipy_error < 1e-11
    assert errors["companion"] > 1e3 * errors["blocks"]


@pytest.mark.parametrize("n,m", [(8, 2), (10, 3), (12, 4), (14, 2), (14, 3), (14, 4)])
def test_blocks_keep_the_digits_on_random_mimo_systems(n, m):
    worst_blocks, worst_single = 0.0, 0.0
    poles = -np.arange(1.0, n + 1)
    for seed in range(5):
        A, B = random_system(n, m, 100 * n + 10 * m + seed)
        for form in ("companion", "blocks"):
            K = place("luenberger", A, B, poles, form=form).K
            e = match_poles(np.linalg.eigvals(A + B @ K), poles)[1].max()
            if form == "blocks":
                worst_blocks = max(worst_blocks, e)
            else:
                worst_single = max(worst_single, e)
    # a block of degree n/m: 14 states on 2 inputs are two degree-7 blocks, still sensitive
    assert worst_blocks < (1e-4 if n / m >= 7 else 1e-6)
    assert worst_single > 100 * worst_blocks


def test_partition_keeps_pairs_and_spreads_the_moduli():
    poles = [complex(-1, 1), complex(-1, -1), -2.0, -3.0, complex(-4, 2), complex(-4, -2)]
    f = canonical.desired_form(poles, (3, 3), "blocks")
    for block in f.partition:
        assert sum(1 for z in block if z.imag > 0) == sum(1 for z in block if z.imag < 0)
        assert len(block) == 3
    assert np.allclose(sorted(np.linalg.eigvals(f.matrix), key=lambda z: (z.real, z.imag)),
                       sorted(poles, key=lambda z: (complex(z).real, complex(z).imag)))


def test_odd_blocks_without_real_poles_are_merged_so_pairs_stay_whole():
    poles = [complex(-1, 1), complex(-1, -1), complex(-2, 1), complex(-2, -1)]
    f = canonical.desired_form(poles, (1, 3), "blocks")
    assert f.sizes == (4,) and f.merged_from == (1, 3) and f.merged
    assert np.isrealobj(f.matrix)


def test_the_default_stays_thesis1s_K_bit_for_bit():
    from thesis1.model import bundled_models_path, load_models

    model = next(m for m in load_models(bundled_models_path()) if m.name == "III")
    r = run(model, 2)
    design = canonical.companion_design(r.system.A, r.system.B, r.poles)
    assert np.array_equal(r["GAIN"].K, design.K)
    assert r["DEIG"].form == "companion"


def test_deig_names_the_form_and_the_partition():
    model = parse_models('[[model]]\nname = "s"\nA = [[0, 1, 0, 0], [0, 0, 0, 0], '
                         '[0, 0, 0, 1], [0, 0, 0, 0]]\nB = [[0, 0], [1, 0], [0, 0], [0, 1]]\n'
                         'poles = [-2, -2, -3, -3]\ndesired_form = "blocks"\n')[0]
    r = run(model)
    assert r.ok and r["COE"].max_pole_error < 1e-12
    text = next(s.value for s in sections(r["DEIG"]) if s.heading == "DESIRED FORM")
    assert text.startswith("desired form: blocks (2, 2) — one companion block per "
                           "controllability index")
    assert to_json(r["DEIG"])["sizes"] == [2, 2]


def test_deig_companion_has_the_poles_and_their_coefficients(case):
    _, _, poles, r = case
    d = r["DEIG"]
    assert np.allclose(d.coefficients, np.poly(poles))
    assert np.allclose(sorted(np.linalg.eigvals(d.desired).real), sorted(poles), rtol=1e-8)
    assert np.allclose(d.desired[-1], -np.poly(poles)[1:][::-1])


def test_deig_shows_the_formulas_and_the_poles(models):
    r = run(models["double-integrator-specs"])
    section = next(s for s in sections(r["DEIG"]) if s.heading == "POLES FROM SPECIFICATIONS")
    assert section.kind == "text"
    assert section.value.splitlines() == [
        "ζ = −ln OS / √(π² + ln² OS) = −ln 0.1 / √(π² + ln² 0.1) = 0.591155   (overshoot OS)",
        "ωn = 4 / (ζ t_s) = 4 / (0.591155 × 4 s) = 1.6916 rad/s   (2 % settling time t_s)",
        "dominant pair −ζωn ± jωn√(1 − ζ²) = -1 ± 1.36438j   (roots of λ² + 2ζωn λ + ωn²)"]
    assert to_json(r["DEIG"])["specs_formulas"] == section.value
    # a model given poles has no such section
    assert not any(s.heading == "POLES FROM SPECIFICATIONS"
                   for s in sections(run(models["double-integrator"])["DEIG"]))


def test_deig_says_it_merged_the_blocks_as_data_and_the_listing_in_words():
    """Indices (1, 3) and two complex pairs: the odd blocks 1 and 3 cannot each keep a pair,
    so DEIG merges them into one companion block of 4 — ``merged`` is the fact, the words are
    the presenter's."""
    from tests.thesis_data import system_model

    A = np.zeros((4, 4))
    A[2, 1] = A[3, 2] = 1.0
    A[1, 3], A[0, 3] = -1.0, 0.5
    B = np.zeros((4, 2))
    B[0, 0] = B[1, 1] = 1.0
    poles = [complex(-1, 1), complex(-1, -1), complex(-2, 1), complex(-2, -1)]
    r = run(system_model(A, B, poles, desired_form="blocks"), until="DEIG")
    d = r["DEIG"]
    assert r["COM"].indices == (1, 3) and d.sizes == (4,) and d.merged_from == (1, 3)
    (note,) = [n for n in d.notes if n.code == "blocks-merged"]
    assert note.stage == "DEIG" and note.values == {"indices": (1, 3), "sizes": (4,)}
    assert note in r.notes                       # the run's notes, and so the JSON's
    texts = [str(s.value) for s in sections(d)]
    assert texts.count(finding_text(note)) == 1
