"""FREQ (§3.2.4): G(jω) against C (jωI − A)⁻¹ B solved point by point and against
python-control, Δ(s) against numpy.poly and the thesis's eq. 3.18, T₁₂ and T₃₂ against eq. 3.20
and 3.21, the uncoupled forms of eq. 3.22–3.23, the resonances, and the unbalance orbit against
a long exact time simulation of the forced system (RUN's propagation, steady state).

Tolerances come from the conditioning FREQ reports: a solve of condition κ is good to about
κ·ε relative to the largest entry of G at that frequency."""

from __future__ import annotations

import importlib
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from thesis1.model import parse_models
from thesis1.simulate import propagate
from thesis1.stages import run
from thesis1.stages.freq import frequency_response, orbit_peak

freq_module = importlib.import_module("thesis1.stages.freq")

from tests.thesis_data import MODEL_III_ROTOR_TOML, system_toml

EPS = np.finfo(float).eps


def rotor(extra: str = "", poles: str = 'poles = ["-1+0.5j", "-1-0.5j", -1.25, -1.5]'):
    return parse_models(f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}{poles}\n{extra}\n',
                        "test.toml")[0]


def direct(A, B, C, omega):
    """C (jωI − A)⁻¹ B, one numpy solve per frequency (p, m, N)."""
    n = A.shape[0]
    out = np.empty((C.shape[0], B.shape[1], len(omega)), complex)
    for k, w in enumerate(omega):
        out[:, :, k] = C @ np.linalg.solve(1j * w * np.eye(n) - A, B)
    return out


@pytest.fixture(scope="module")
def model_iii_run():
    return run(rotor("unbalance = { mass_eccentricity = 1e-5 }"))


def test_every_magnitude_and_phase_is_the_direct_solve(model_iii_run):
    r = model_iii_run
    f = r["FREQ"]
    A, B = r["ABMAT"].A, r["ABMAT"].B
    Acl = r["COE"].A_closed
    tol = 10 * max(f.condition_open, f.condition_closed) * EPS     # Model III: cond ≈ 1.3e7
    for G, M in ((f.open_loop, A), (f.closed_loop, Acl)):
        ref = direct(M, B, np.eye(4), f.omega)
        scale = np.abs(ref).max(axis=(0, 1))
        assert np.all(np.abs(G - ref) <= tol * scale)
    assert len(f.omega) >= 200 and np.all(np.diff(f.omega) > 0)
    # a decade below the slowest mode (|−1 ± 0.5j| = 1.118) to a decade above 141.42 rad/s
    assert f.omega[0] == pytest.approx(0.1118033988749895, rel=1e-12)
    assert f.omega[-1] == pytest.approx(141.4213562 * 10, rel=1e-6)


def test_against_python_control(model_iii_run):
    ct = pytest.importorskip("control")
    r = model_iii_run
    f = r["FREQ"]
    A, B = r["ABMAT"].A, r["ABMAT"].B
    tol = 10 * f.condition_open * EPS
    resp = ct.frequency_response(ct.ss(A, B, np.eye(4), np.zeros((4, 2))), f.omega)
    mag = np.asarray(resp.magnitude)
    ph = np.degrees(np.unwrap(np.asarray(resp.phase), axis=-1))
    scale = mag.max(axis=(0, 1))
    assert np.all(np.abs(np.abs(f.open_loop) - mag) <= tol * scale)
    ours = freq_module.phase_deg(f.open_loop)
    big = mag >= 1e-3 * scale                   # phase is defined where |G| is not round-off
    assert np.allclose(np.where(big, ours - ph, 0.0), 0.0, atol=1e-6)


def test_characteristic_polynomial_is_eq_3_18(model_iii_run):
    r = model_iii_run
    f = r["FREQ"]
    A = r["ABMAT"].A
    assert np.allclose(f.characteristic_polynomial, np.poly(A), rtol=1e-12, atol=0)
    # eq. 3.18 in the dimensional form of eq. 4.1 (det(M s² + C s + k_s I) / M²):
    d = r["ABMAT"].damping
    M, k = 25.0, 5.0e5
    by_hand = [1.0, (d.cxx + d.cyy) / M, (d.cxx * d.cyy - d.cxy * d.cyx) / M ** 2 + 2 * k / M,
               (d.cxx + d.cyy) * k / M ** 2, (k / M) ** 2]
    assert np.allclose(f.characteristic_polynomial, by_hand, rtol=1e-12, atol=0)
    assert np.allclose(f.closed_polynomial, np.poly(r["COE"].A_closed), rtol=1e-12, atol=0)
    # the closed loop's Δ is the desired poles' polynomial (COE placed them to 13 digits)
    assert np.allclose(f.closed_polynomial, np.poly([-1 + 0.5j, -1 - 0.5j, -1.25, -1.5]).real,
                       rtol=1e-9, atol=0)


def test_t12_and_t32_are_eq_3_20_and_3_21(model_iii_run):
    r = model_iii_run
    f = r["FREQ"]
    d = r["ABMAT"].damping
    M, k = 25.0, 5.0e5
    ch = {c.name: c for c in f.channels}
    assert ch["T32"].equation == "3.21" and ch["T12"].equation == "3.20"
    # eq. 3.21, dimensional: T₃₂ = (M s² + c_xx s + k_s) / (M² Δ(s))
    assert np.allclose(ch["T32"].numerator, [0.0, 1 / M, d.cxx / M ** 2, k / M ** 2],
                       rtol=1e-12, atol=1e-15 * k / M ** 2)
    # eq. 3.20: T₁₂ = −c_xy s / (M² Δ(s))
    assert np.allclose(ch["T12"].numerator, [0.0, 0.0, -d.cxy / M ** 2, 0.0],
                       rtol=1e-12, atol=1e-12 * abs(d.cxy) / M ** 2)
    s = 1j * f.omega
    delta = np.polyval(np.poly(r["ABMAT"].A), s)
    t32 = (M * s * s + d.cxx * s + k) / (M ** 2 * delta)
    t12 = -d.cxy * s / (M ** 2 * delta)
    tol = 10 * f.condition_open * EPS
    scale = np.abs(f.open_loop).max(axis=(0, 1))
    assert np.all(np.abs(f.open_loop[2, 1] - t32) <= tol * scale)
    assert np.all(np.abs(f.open_loop[0, 1] - t12) <= tol * scale)
    assert f.polynomial_error < 1e-8


@pytest.mark.parametrize("phi, film, vanish, direct", [
    (0.0, "2pi", True, "ss"), (90.0, "2pi", True, "rr"), (0.0, "pi", False, "ss"),
    (90.0, "pi", False, "rr")])
def test_uncoupled_forms_eq_3_22_and_3_23(phi, film, vanish, direct):
    text = MODEL_III_ROTOR_TOML.replace("attitude_angle = 45.0", f"attitude_angle = {phi}") \
        .replace('angle_unit = "rad"', f'angle_unit = "deg"\nfilm = "{film}"')
    m = parse_models(f'[[model]]\nname = "r"\n{text}poles = [-2, -3, -4, -5]\n', "t.toml")[0]
    r = run(m)
    f = r["FREQ"]
    ct = f.cross_terms
    assert ct is not None and ct.vanish is vanish and ct.direct == direct
    assert ct.equation == ("3.22" if phi == 0 else "3.23")
    d = r["ABMAT"].damping
    c = d.css if direct == "ss" else d.crr
    s = 1j * f.omega
    reduced = 1.0 / (25.0 * s * s + c * s + 5.0e5)       # eq. 3.22/3.23, dimensional
    err = np.max(np.abs(f.open_loop[2, 1] - reduced)) / np.max(np.abs(f.open_loop[2, 1]))
    assert ct.reduced_error == pytest.approx(err, rel=1e-6, abs=1e-15)
    code = "cross-terms-vanish" if vanish else "cross-terms-do-not-vanish"
    found = [x for x in (f.notes if vanish else f.warnings) if x.code == code]
    assert len(found) == 1 and found[0]["reduced_error"] == ct.reduced_error
    assert (found[0]["cxy"], found[0]["equation"], found[0]["film"]) == (ct.cxy, ct.equation, film)
    if vanish:
        assert err < 1e-10
    else:          # the 180° film: c_xy = ±c_rs ≠ 0 at φ₀ = 0°, 90°; the reduction is off
        assert abs(ct.cxy) == pytest.approx(d.crs, rel=1e-12) and err > 1e-3


def test_peaks_are_local_maxima_of_the_direct_solve(model_iii_run):
    r = model_iii_run
    f = r["FREQ"]
    A, B, Acl = r["ABMAT"].A, r["ABMAT"].B, r["COE"].A_closed
    assert f.peaks
    for p in f.peaks:
        w = np.array([p.omega * (1 - 1e-6), p.omega, p.omega * (1 + 1e-6)])
        g = np.abs(direct(A, B, np.eye(4), w)[p.output, p.input])
        assert g[1] == pytest.approx(p.magnitude_open, rel=1e-9)
        assert g[1] >= g[0] * (1 - 1e-12) and g[1] >= g[2] * (1 - 1e-12)
        gc = abs(direct(Acl, B, np.eye(4), np.array([p.omega]))[p.output, p.input, 0])
        assert p.magnitude_closed == pytest.approx(gc, rel=1e-9)
        assert p.reduction_db == pytest.approx(20 * math.log10(g[1] / gc), rel=1e-9)
        assert 141.3 < p.omega < 141.5            # Model III's modes, Table 4.1.3


def _steady_amplitude(A, B, me, speed, periods_settle):
    """x, y amplitudes of the steady orbit by an exact propagation of the forced system
    [x; cos Ωt; sin Ωt] from rest, fitted over the last two periods."""
    n = A.shape[0]
    Z = np.zeros((n + 2, n + 2))
    Z[:n, :n] = A
    Z[:n, n:] = B * me * speed ** 2                    # f = m e Ω² (cos Ωt, sin Ωt)
    Z[n, n + 1], Z[n + 1, n] = -speed, speed          # d/dt cos = −Ω sin, d/dt sin = Ω cos
    period = 2 * math.pi / speed
    dt = period / 64
    steps = int(periods_settle * 64)
    x0 = np.zeros(n + 2)
    x0[n] = 1.0
    tr = propagate(Z, x0, dt, steps)
    X = np.asarray(tr.x)
    t = np.arange(len(X)) * dt
    last = slice(len(X) - 129, len(X))
    basis = np.column_stack([np.cos(speed * t[last]), np.sin(speed * t[last])])
    amps = []
    for i in (0, 2):
        coef, *_ = np.linalg.lstsq(basis, X[last, i], rcond=None)
        amps.append(float(np.hypot(*coef)))
    return amps


@pytest.mark.parametrize("speed", [50.0, 141.4213, 400.0])
def test_unbalance_amplitude_is_the_time_simulation(model_iii_run, speed):
    r = model_iii_run
    A, B, Acl, K = r["ABMAT"].A, r["ABMAT"].B, r["COE"].A_closed, r["GAIN"].K
    me = 1e-5
    amp_o, amp_c, force, Xc = freq_module.unbalance_response(A, B, K, me, np.array([speed]))
    # open loop: the slowest mode decays as e^{−0.109 t}; 300 s leave e^{−33} of the start
    periods = math.ceil(300.0 * speed / (2 * math.pi))
    sim_o = _steady_amplitude(A, B, me, speed, periods)
    assert amp_o[:, 0] == pytest.approx(sim_o, rel=1e-6)
    sim_c = _steady_amplitude(Acl, B, me, speed, math.ceil(40.0 * speed / (2 * math.pi)))
    assert amp_c[:, 0] == pytest.approx(sim_c, rel=1e-6)


def test_unbalance_keys_match_a_direct_computation(model_iii_run):
    r = model_iii_run
    u = r["FREQ"].unbalance
    A, B, Acl, K = r["ABMAT"].A, r["ABMAT"].B, r["COE"].A_closed, r["GAIN"].K
    F = np.array([1.0, -1.0j])
    for k in range(0, len(u.speed), 37):
        w = u.speed[k]
        Xo = np.linalg.solve(1j * w * np.eye(4) - A, B @ F) * 1e-5 * w * w
        Xc = np.linalg.solve(1j * w * np.eye(4) - Acl, B @ F) * 1e-5 * w * w
        assert u.amplitude_open[:, k] == pytest.approx(np.abs(Xo[[0, 2]]), rel=1e-8)
        assert u.amplitude_closed[:, k] == pytest.approx(np.abs(Xc[[0, 2]]), rel=1e-8)
        # the control force along the orbit, sampled densely in θ
        theta = np.linspace(0, 2 * np.pi, 20001)
        Ut = np.real(np.outer(np.exp(1j * theta), K @ Xc))
        assert u.force[k] == pytest.approx(np.max(np.hypot(Ut[:, 0], Ut[:, 1])), rel=1e-7)
    assert u.peak_open[0] >= u.amplitude_open[0].max() * (1 - 1e-12)
    assert u.force_peak >= u.force.max() * (1 - 1e-12)
    assert 141.3 < u.peak_open_speed[0] < 141.5


def test_orbit_peak_is_the_ellipse_semi_major_axis():
    rng = np.random.default_rng(1)
    U = rng.normal(size=(50, 3)) + 1j * rng.normal(size=(50, 3))
    theta = np.linspace(0, 2 * np.pi, 200001)
    for u, got in zip(U, orbit_peak(U)):
        assert got == pytest.approx(np.max(np.linalg.norm(np.real(np.outer(np.exp(
            1j * theta), u)), axis=1)), rel=1e-9)


def test_the_grid_is_one_reduction_and_no_solve(monkeypatch):
    """frequency_response reduces A once (one eig and one QR: the Schur form of
    thesis1.frequency.reduce; here, its eigenvectors well conditioned, one solve with their
    (n, n) triangular factor for the modal form: R⁻¹ Uᴴ B and R⁻¹) and solves nothing per
    point."""
    calls = []
    real = {name: getattr(np.linalg, name) for name in ("eig", "qr", "inv", "solve")}

    def counted(name):
        def fn(a, *args, **kw):
            calls.append((name, np.shape(a)))
            return real[name](a, *args, **kw)
        return fn

    for name in real:
        monkeypatch.setattr(np.linalg, name, counted(name))
    A = np.array([[0.0, 1.0], [-4.0, -0.1]])
    B = np.array([[0.0], [1.0]])
    w = np.geomspace(0.1, 100, 500)
    G, cond = frequency_response(A, B, None, w)
    G2, none = frequency_response(A, B, None, w, condition=False)
    monkeypatch.undo()
    assert calls == [("eig", (2, 2)), ("qr", (2, 2)), ("solve", (2, 2))] * 2
    assert G.shape == (2, 1, 500) and cond.shape == (500,) and none is None
    assert np.array_equal(G2, G)
    # by hand: (jωI − A)⁻¹ B = (1, jω)ᵀ / (4 − ω² + 0.1 jω)
    d = 4.0 - w ** 2 + 0.1j * w
    ref = np.stack([1.0 / d, 1j * w / d])[:, None, :]
    assert np.all(np.abs(G - ref) <= 20 * cond * EPS * np.abs(ref).max(axis=(0, 1)))


@pytest.mark.parametrize("A", [
    np.diag([-1.0] * 6) + np.diag([1.0] * 5, 1),          # one Jordan block: V is singular
    np.array([[0.0, 1.0], [0.0, 0.0]]),                    # the double integrator
    np.kron(np.eye(3), np.array([[-0.01, 10.0], [-10.0, -0.01]])) + np.diag([1.0] * 5, 1),
])
@pytest.mark.parametrize("path", ["qr", "scipy"])
def test_the_reduction_is_a_schur_form_of_a_nearby_a(A, path, monkeypatch):
    """reduce: U unitary, T upper triangular and U T Uᴴ within 8 n ε ‖A‖ of A, by either
    path (the eigenvectors' QR; scipy's Schur form, forced here by a tolerance of −1), and the
    same G as a per-point solve."""
    from thesis1 import frequency as fq

    if path == "scipy":
        monkeypatch.setattr(fq, "SCHUR_TOLERANCE", -1.0)
    n = A.shape[0]
    B = np.ones((n, 1))
    red = fq.reduce(A, B)
    U = red.left                                           # C = I: left is U itself
    assert np.allclose(U.conj().T @ U, np.eye(n), atol=10 * n * EPS)
    assert np.array_equal(red.T, np.triu(red.T))
    assert np.linalg.norm(U @ red.T @ U.conj().T - A) <= 8 * n * EPS * max(np.linalg.norm(A), 1)
    w = np.geomspace(0.5, 50, 40)
    G, cond = red(w, condition=True)
    X = direct(A, B, np.eye(n), w)
    assert np.all(np.abs(G - X).max(axis=(0, 1)) <= 10 * n * cond * EPS * _scale(None, X))


def _random_stable(n: int, m: int, seed: int):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n)
    A -= (np.max(np.linalg.eigvals(A).real) + 0.1) * np.eye(n)
    return A, rng.normal(size=(n, m)), rng.normal(size=(3, n))


def _exact_cond(M: np.ndarray) -> np.ndarray:
    return np.linalg.cond(M, 1)


def _scale(C, X):
    """The stated accuracy's scale a point: ‖C‖₂ max_j ‖X_j‖₂ (X the states' response)."""
    norm_c = 1.0 if C is None else np.linalg.norm(C, 2)
    return norm_c * np.sqrt((np.abs(X) ** 2).sum(axis=0)).max(axis=0)


@pytest.mark.parametrize("n, m, seed", [(10, 2, 1), (25, 1, 2), (50, 3, 3), (100, 2, 4)])
def test_random_systems_are_the_per_point_solve(n, m, seed):
    """10–100 states: G within 10·n·κ·ε ‖C‖ ‖X‖ at each ω (κ FREQ's estimate, X the states'
    response) of numpy.linalg.solve point by point, with an output matrix C and without."""
    A, B, C = _random_stable(n, m, seed)
    w = np.geomspace(1e-2, 1e2, 150)
    X = direct(A, B, np.eye(n), w)
    for Cm in (None, C):
        G, cond = frequency_response(A, B, Cm, w)
        ref = direct(A, B, np.eye(n) if Cm is None else Cm, w)
        assert np.all(np.abs(G - ref).max(axis=(0, 1)) <= 10 * n * cond * EPS * _scale(Cm, X))


@pytest.mark.parametrize("n, seed", [(4, 5), (20, 6), (60, 7)])
def test_the_condition_estimate_is_a_lower_bound_within_a_small_factor(n, seed):
    """Hager's estimate of κ₁(jωI − T) (T A's Schur form): never above the exact κ₁ (numpy's,
    of the same triangular stack) and within 10× of it; jωI − T has jωI − A's κ₂."""
    from thesis1.frequency import reduce

    A, B, _ = _random_stable(n, 2, seed)
    w = np.geomspace(1e-2, 1e2, 60)
    red = reduce(A, B)
    _, est = red(w, condition=True)
    MT = np.stack([1j * x * np.eye(n) - red.T for x in w])
    MA = np.stack([1j * x * np.eye(n) - A for x in w])
    exact = _exact_cond(MT)
    assert np.all(est <= exact * (1 + 1e-8)) and np.all(est >= exact / 10)
    assert np.allclose(np.linalg.cond(MT, 2), np.linalg.cond(MA, 2), rtol=1e-6)


BUNDLED = ["I", "II", "III", "IV", "double-integrator", "two-disk", "III-sensors"]


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_models_are_the_per_point_solve(models, name):
    """Every bundled model, open and closed loop: G(jω) within 10·n·κ·ε ‖C‖ ‖X‖ of the
    per-point numpy solve (κ numpy's exact κ₁; FREQ's worst estimate within 10× of its
    worst), and every resonance listed a local maximum of the solved |G_ij|."""
    r = run(models[name])
    f = r["FREQ"]
    A, B = r.system.A, r.system.B
    C = r.system.C if r.system.C is not None else np.eye(A.shape[0])
    n = A.shape[0]
    for G, M, worst in ((f.open_loop, A, f.condition_open),
                        (f.closed_loop, A + B @ r["GAIN"].K, f.condition_closed)):
        ref = direct(M, B, C, f.omega)
        scale = _scale(r.system.C, direct(M, B, np.eye(n), f.omega))
        Ms = np.stack([1j * x * np.eye(n) - M for x in f.omega])
        kappa = _exact_cond(Ms)
        assert worst >= kappa.max() / 10 and worst <= kappa.max() * 10
        assert np.all(np.abs(G - ref).max(axis=(0, 1)) <= 10 * n * kappa * EPS * scale)
    for p in f.peaks:
        w = p.omega * np.array([1 - 1e-6, 1.0, 1 + 1e-6])
        g = np.abs(direct(A, B, C, w)[p.output, p.input])
        assert g[1] == pytest.approx(p.magnitude_open, rel=1e-9)
        assert g[1] >= max(g[0], g[2]) * (1 - 1e-9)


def test_a_pole_on_the_axis_is_reported_not_silent():
    # an undamped oscillator with ω = 1 on the grid: jωI − A is singular there
    text = system_toml([[0, 1], [-1, 0]], [[0], [1]], [-1, -2]) + \
        "freq = { from = 0.1, to = 10.0, points = 3 }\n"
    r = run(parse_models(text, "t.toml")[0])
    f = r["FREQ"]
    assert np.all(np.isnan(f.open_loop[:, :, 1]))
    assert np.all(np.isfinite(f.open_loop[:, :, [0, 2]]))
    bad = [w for w in f.warnings if w.code == "ill-conditioned"]
    assert [(w["loop"], w["omega"], w["singular"]) for w in bad] == [("A", 1.0, True)]
    assert bad[0]["cond"] == math.inf
    assert "open-loop-not-stable" in {n.code for n in f.notes}


def test_a_coarse_model_grid_says_it_steps_over_the_peak():
    r = run(rotor("freq = { from = 10.0, to = 1000.0, points = 200 }"))
    f = r["FREQ"]
    assert f.grid == "model" and len(f.omega) == 200
    assert np.allclose(f.omega, np.geomspace(10, 1000, 200), rtol=1e-15)
    missed = [w for w in f.warnings if w.code == "grid-misses-peak"]
    assert len(missed) == 1 and 141.3 < missed[0]["omega"] < 141.5
    # the curve's best point beside the refined peak is that many dB below it
    p = next(q for q in f.peaks if q.channel == missed[0]["channel"])
    k = np.searchsorted(f.omega, p.omega)
    best = np.abs(f.open_loop[p.output, p.input, k - 1:k + 1]).max()
    assert missed[0]["db"] == pytest.approx(20 * math.log10(p.magnitude_open / best), rel=1e-9)
    assert missed[0]["db"] > 1.0
    assert f.peaks and all(141.3 < p.omega < 141.5 for p in f.peaks)   # refined all the same


def test_proof_model_iii_json_within_1e_8_of_numpy(tmp_path):
    """`thesis1 run` on Model III with unbalance = { mass_eccentricity = 1e-5 }: every FREQ key
    of the JSON within 1e-8 of numpy from ABMAT's A, B and COE's A + B K."""
    path = tmp_path / "iii.toml"
    path.write_text(f'[[model]]\nname = "III"\n{MODEL_III_ROTOR_TOML}'
                    'pole_sets = [["-1+0.5j", "-1-0.5j", -1.25, -1.5], [-2, -3, -4, -5]]\n'
                    'unbalance = { mass_eccentricity = 1e-5 }\n', encoding="utf-8")
    out = subprocess.run([sys.executable, "-m", "thesis1.cli", "run", str(path), "--format", "json"],
                         capture_output=True, text=True, check=True)
    doc = json.loads(out.stdout)
    for run_doc in doc["runs"]:
        st = run_doc["stages"]
        A, B = np.array(st["ABMAT"]["A"]), np.array(st["ABMAT"]["B"])
        Acl = np.array(st["COE"]["A_closed"])
        K = np.array(st["GAIN"]["K"])
        fr = st["FREQ"]
        w = np.array(fr["omega"])
        for key, M in (("open_loop", A), ("closed_loop", Acl)):
            G = direct(M, B, np.eye(4), w)
            mag = np.array(fr[key]["magnitude"])
            assert mag.shape == (4, 2, len(w))
            assert np.all(np.abs(mag - np.abs(G)) <= 1e-8 * np.abs(G).max(axis=(0, 1)))
            phase = np.array(fr[key]["phase"])
            ref = np.degrees(np.unwrap(np.angle(G), axis=-1))
            assert np.all(np.abs(phase - ref)[np.abs(G) > 1e-6 * np.abs(G).max()] <= 1e-8 * 180)
        assert np.allclose(fr["characteristic_polynomial"], np.poly(A), rtol=1e-8, atol=0)
        assert fr["peaks"]
        for p in fr["peaks"]:
            g = direct(A, B, np.eye(4), np.array([p["omega"]]))[p["output"], p["input"], 0]
            gc = direct(Acl, B, np.eye(4), np.array([p["omega"]]))[p["output"], p["input"], 0]
            assert p["magnitude_open"] == pytest.approx(abs(g), rel=1e-8)
            assert p["magnitude_closed"] == pytest.approx(abs(gc), rel=1e-8)
        u = fr["unbalance"]
        s = np.array(u["speed"])
        assert np.allclose(s, w, rtol=1e-15)            # the default speeds: the FREQ grid
        F = np.array([1.0, -1.0j])
        Xo = np.stack([np.linalg.solve(1j * v * np.eye(4) - A, B @ F) * 1e-5 * v * v
                       for v in s], axis=1)
        Xc = np.stack([np.linalg.solve(1j * v * np.eye(4) - Acl, B @ F) * 1e-5 * v * v
                       for v in s], axis=1)
        for key, X in (("amplitude_open", Xo), ("amplitude_closed", Xc)):
            amp = np.array(u[key])
            assert amp.shape == (2, len(s))
            assert np.allclose(amp, np.abs(X[[0, 2]]), rtol=1e-8, atol=0)
        # force_peak: the largest |K x| along the orbit over the speeds (refined between them)
        Ux = K @ Xc
        theta = np.linspace(0, 2 * np.pi, 4001)
        per_speed = [np.max(np.linalg.norm(np.real(np.outer(np.exp(1j * theta), Ux[:, k])),
                                           axis=1)) for k in range(len(s))]
        assert u["force_peak"] >= max(per_speed) * (1 - 1e-6)
        v = u["force_peak_speed"]
        Xv = np.linalg.solve(1j * v * np.eye(4) - Acl, B @ F) * 1e-5 * v * v
        th = np.linspace(0, 2 * np.pi, 200001)
        direct_peak = np.max(np.linalg.norm(np.real(np.outer(np.exp(1j * th), K @ Xv)), axis=1))
        assert u["force_peak"] == pytest.approx(direct_peak, rel=1e-8)


def test_default_grid_survives_extreme_modes():
    lo, hi, points = freq_module.default_grid(np.array([1e-300, 0.0, 1.0, 1e200, np.inf]))
    assert (lo, hi) == (pytest.approx(0.1), pytest.approx(1e201))
    assert points == freq_module.MAX_DEFAULT_POINTS
    assert freq_module.default_grid(np.zeros(3)) == (0.01, 100.0, 401)


def test_reduction_db_of_zero_and_non_finite_magnitudes():
    Peak = freq_module.Peak
    assert Peak("T11", 0, 0, 1.0, 0.0, 1.0).reduction_db == -math.inf
    assert Peak("T11", 0, 0, 1.0, 1.0, 0.0).reduction_db == math.inf
    assert math.isnan(Peak("T11", 0, 0, 1.0, math.inf, 1.0).reduction_db)
    assert Peak("T11", 0, 0, 1.0, 10.0, 1.0).reduction_db == pytest.approx(20.0)


def test_with_an_observer_v_to_y_is_the_state_feedback_loop(models):
    """x̂' = A x̂ + B u + L (y − C x̂), u = K x̂ + v: the 2n loop from v to y equals FREQ's
    C (sI − A − BK)⁻¹ B (the note's claim), solved directly."""
    r = run(models["III-sensors"])
    f = r["FREQ"]
    A, B, C = r.system.A, r.system.B, r.system.C
    K, L = r["GAIN"].K, r["OBS"].L
    big = np.block([[A, B @ K], [L @ C, A + B @ K - L @ C]])
    G = direct(big, np.vstack([B, B]), np.hstack([C, np.zeros_like(C)]), f.omega)
    scale = np.abs(G).max(axis=(0, 1))
    assert np.all(np.abs(f.closed_loop - G) <= 1e-9 * scale)
    assert "observer-separation" in {n.code for n in f.notes}


def _is_solved_maximum(A, B, C, p, magnitude):
    w = p.omega * np.array([1 - 1e-6, 1.0, 1 + 1e-6])
    g = np.abs(direct(A, B, C, w)[p.output, p.input])
    return g[1] == pytest.approx(magnitude, rel=1e-8) and g[1] >= max(g[0], g[2]) * (1 - 1e-9)


def test_model_iv_on_a_wide_grid_lists_only_confirmed_resonances(models):
    """Issue 25 §3: Model IV with freq = { from = 1e-3, to = 1e6, points = 2000 } listed 93
    closed-loop resonances, 87 of them on T₁₂ between 4.8e4 and 1e6 rad/s where |G₁₂| falls as
    1/ω⁴.  Now the wide grid lists the resonances of the default grid, each a maximum of the
    per-point solve."""
    import dataclasses

    from thesis1.model.freq import FreqGrid

    base = run(models["IV"])["FREQ"]
    r = run(dataclasses.replace(models["IV"], freq=FreqGrid(1e-3, 1e6, 2000)))
    f = r["FREQ"]
    A, B = r.system.A, r.system.B
    Acl, C = A + B @ r["GAIN"].K, np.eye(4)
    for wide, default in ((f.peaks, base.peaks), (f.closed_peaks, base.closed_peaks)):
        assert [p.channel for p in wide] == [p.channel for p in default]
        assert [p.omega for p in wide] == pytest.approx([p.omega for p in default], rel=1e-6)
    assert all(p.omega < 4.8e4 for p in f.peaks + f.closed_peaks)
    assert all(_is_solved_maximum(A, B, C, p, p.magnitude_open) for p in f.peaks)
    assert all(_is_solved_maximum(Acl, B, C, p, p.magnitude_closed) for p in f.closed_peaks)
    # |G₁₂| of the closed loop does fall steadily there (the listing has no bump to show)
    hi = f.omega > 4.8e4
    assert np.all(np.diff(np.abs(direct(Acl, B, C, f.omega[hi])[0, 1])) < 0)


def test_a_noisy_evaluator_is_overruled_by_the_direct_solve(models):
    """The confirmation: an evaluator with a 5 % ripple above 1e3 rad/s (0.4 dB, above the
    0.1 dB prominence; the old modal sum's noise on Model IV was about 1 %) makes local maxima
    there; the direct solves drop every one of them and count them."""
    from thesis1 import frequency as fq

    class Noisy(fq.Reduction):
        def evaluate(self, omega, condition=True):
            G, cond, scale = super().evaluate(omega, condition)
            w = np.asarray(omega)
            ripple = 1.0 + 0.05 * np.where(w > 1e3, np.sin(40 * np.log(np.maximum(w, 1))), 0.0)
            return G * ripple, cond, scale

    r = run(models["IV"])
    A, B = r.system.A, r.system.B
    Acl = A + B @ r["GAIN"].K
    grid = np.geomspace(1e-3, 1e6, 2000)
    eig = np.linalg.eigvals(Acl)
    clean = fq.reduce(Acl, B)
    noisy = Noisy(clean.T, clean.left, clean.right)
    dense = fq.dense_grid(grid, eig)
    want, dropped_clean = fq.resonances(clean, Acl, B, None, dense)
    got, dropped = fq.resonances(noisy, Acl, B, None, dense)
    assert dropped_clean == 0 and dropped > 10
    assert [(i, j) for i, j, _, _ in got] == [(i, j) for i, j, _, _ in want]
    assert [w for _, _, w, _ in got] == pytest.approx([w for _, _, w, _ in want], rel=1e-5)


def test_the_two_disk_example_with_its_mode_at_zero(models):
    """Issue 25 §3, the lecture's two-disk example (a rigid-body mode at 0): the default grid
    from the modes not at zero (a decade below |λ| = 1: 0.1 rad/s, not 3.6e-10), said in a
    note with its figures; Δ(s) = s⁴ + 0.1 s³ + s² with the round-off s and 1 terms shown as
    0 (their rounding level computed independently below); no warning (the 5.1e+08 relative
    error of the polynomial form is gone with the grid)."""
    from thesis1.frequency import rounding_levels

    r = run(models["two-disk"])
    f = r["FREQ"]
    A = r.system.A
    lam = np.linalg.eigvals(A)
    nonzero = np.abs(lam) > 1e-6
    assert f.omega[0] == pytest.approx(np.abs(lam[nonzero]).min() / 10, rel=1e-9)
    assert f.omega[0] == pytest.approx(0.1, rel=1e-6) and f.grid == "default"
    note = next(n for n in f.notes if n.code == "grid-without-zero-modes")
    assert note["count"] == 2 and note["largest"] < 1e-7 and note["start"] == f.omega[0]
    assert f.zero_modes == 2
    # det(sI − A) by hand: s²(s² + 0.1 s + 1) — J₁ = 10/9, J₂ = 10, c = 0.1, k = 1
    assert f.characteristic_polynomial.tolist() == pytest.approx([1.0, 0.1, 1.0, 0.0, 0.0],
                                                                  rel=1e-12, abs=0)
    assert f.characteristic_polynomial[3:].tolist() == [0.0, 0.0]
    raw = np.poly(lam).real
    level = rounding_levels(A, lam)
    assert np.all(np.abs(raw[3:]) <= level[3:]) and np.all(np.abs(raw[:3]) > 1e3 * level[:3])
    assert f.characteristic_zeroed == (1, 0)
    zeroed = next(n for n in f.notes if n.code == "coefficients-at-rounding-level")
    assert zeroed["loop"] == "open" and zeroed["powers"] == (1, 0)
    assert f.warnings == ()
    assert f.polynomial_error < 1e-9
    # the closed loop (poles −2, −1, −1 ± 1j) keeps every coefficient: (s+2)(s+1)(s²+2s+2)
    assert f.closed_polynomial.tolist() == pytest.approx(
        np.poly([-2, -1, -1 + 1j, -1 - 1j]).real.tolist(), rel=1e-9)
    assert f.closed_zeroed == ()


def test_rounding_levels_follow_a_perturbation_of_a(models):
    """The rounding level of Δ's coefficients (10× what 4 seeded perturbations do) against
    what 20 other random relative perturbations of A's entries by 2⁻⁵² do to np.poly(eig):
    never more than the level, and the level far below every coefficient of Model III (none
    is taken for round-off)."""
    from thesis1.frequency import rounding_levels

    A = run(models["III"]).system.A
    lam = np.linalg.eigvals(A)
    level = rounding_levels(A, lam)
    rng = np.random.default_rng(9)
    base = np.poly(lam).real
    moved = np.zeros_like(base)
    for _ in range(20):
        E = A * (1 + EPS / 2 * rng.choice([-1.0, 1.0], size=A.shape))
        moved = np.maximum(moved, np.abs(np.poly(np.linalg.eigvals(E)).real - base))
    assert np.all(moved[1:] <= level[1:]) and np.all(level[1:] <= 1e-9 * np.abs(base[1:]))


def test_the_unbalance_in_nondimensional_states_is_refused_with_a_warning():
    r = run(rotor('states = "nondimensional"\nunbalance = { mass_eccentricity = 1e-5 }'))
    f = r["FREQ"]
    assert f.unbalance is None
    assert [w.code for w in f.warnings if w.code.startswith("unbalance")] == \
        ["unbalance-nondimensional"]


def test_the_peak_zoom_solves_only_to_confirm(monkeypatch):
    """A nearly defective A (cond(V) ≈ 1e7: the old search fell back to a full solve a point
    there) is zoomed on its Schur form: the only dense solves are the one batched call that
    confirms the peaks (three points a peak), and each peak is a maximum of the direct solve."""
    from thesis1 import frequency as fq

    # two lightly damped modes at 10 rad/s, coupled so that their eigenvectors nearly align
    J = np.array([[-0.01, 10.0], [-10.0, -0.01]])
    A = np.block([[J, np.eye(2)], [np.zeros((2, 2)), J + 1e-7 * np.eye(2)]])
    B = np.array([[0.0], [1.0], [0.0], [1.0]])
    assert np.linalg.cond(np.linalg.eig(A)[1]) > 1e6
    calls = []
    real_solve = np.linalg.solve

    def solve(a, b):
        calls.append(np.shape(a))
        return real_solve(a, b)

    monkeypatch.setattr(np.linalg, "solve", solve)
    grid = np.geomspace(1.0, 100.0, 400)
    eig = np.linalg.eigvals(A)
    red = fq.reduce(A, B)
    peaks, lost = fq.resonances(red, A, B, None, fq.dense_grid(grid, eig))
    monkeypatch.undo()
    assert peaks and lost == 0
    assert calls == [(3 * len(peaks), 4, 4)]
    C = np.eye(4)
    for i, j, w, mag in peaks:
        g = np.abs(direct(A, B, C, w * np.array([1 - 1e-7, 1.0, 1 + 1e-7]))[i, j])
        assert g[1] == pytest.approx(mag, rel=1e-9) and g[1] >= max(g[0], g[2]) * (1 - 1e-9)
        assert abs(w - 10.0) < 0.01


def test_a_critically_damped_pair_keeps_its_coefficients():
    """A defective eigenvalue (a Jordan block at −1: (s + 1)², eigenvalues computed as
    −1 ± 1.5e-8) moves by √ε under rounding, but Δ's coefficients do not: 2 and 1 stay."""
    from thesis1.frequency import characteristic_polynomial

    A = np.array([[-1.0, 1.0], [0.0, -1.0]])
    poly, level, zeroed = characteristic_polynomial(A, np.linalg.eigvals(A))
    assert not zeroed.any()
    assert poly.tolist() == pytest.approx([1.0, 2.0, 1.0], rel=1e-12)
    assert np.all(level[1:] < 1e-12)


def _with_modes(n: int, conditioning: float, seed: int):
    """A real stable A = S D S⁻¹ (D lightly damped 2 × 2 blocks and a real mode when n is odd)
    whose eigenvector matrix S has about the given condition number, and B, C."""
    rng = np.random.default_rng(seed)
    D = np.zeros((n, n))
    for k in range(0, n - 1, 2):
        sigma, omega = -rng.uniform(0.01, 0.3), rng.uniform(0.1, 50.0)
        D[k:k + 2, k:k + 2] = [[sigma, omega], [-omega, sigma]]
    if n % 2:
        D[-1, -1] = -rng.uniform(0.1, 10.0)
    Q1, _ = np.linalg.qr(rng.normal(size=(n, n)))
    Q2, _ = np.linalg.qr(rng.normal(size=(n, n)))
    S = Q1 @ np.diag(np.geomspace(1.0, 1.0 / conditioning, n)) @ Q2
    return S @ D @ np.linalg.inv(S), rng.normal(size=(n, 2)), rng.normal(size=(3, n))


def _modal_factor(A: np.ndarray, B: np.ndarray, C: np.ndarray | None) -> float:
    """The modal route's first-order error bound over the substitution's, (a + 2φ + θ)/√n
    (thesis1.frequency's docstring), recomputed here with numpy's exact ‖A‖₂ and scipy's
    triangular solve: a = ‖T R − R diag T‖_F / (n ε σ_min(R) ‖A‖₂),
    φ = max_j ‖|R| |s_j|‖₂ / ‖B_j‖₂ and θ = max_ij (|C U R| |s|)_ij / (‖C_i‖₂ ‖B_j‖₂),
    s = R⁻¹ Uᴴ B, from the eigenvectors' QR factorization V = U R."""
    import scipy.linalg

    n = A.shape[0]
    _, V = np.linalg.eig(A)
    U, R = np.linalg.qr(V)
    T = np.triu(U.conj().T @ A @ U)
    F = T @ R - R @ np.diag(np.diag(T))
    a = np.linalg.norm(F) / (n * EPS * np.linalg.svd(R, compute_uv=False)[-1]
                             * np.linalg.norm(A, 2))
    s = np.abs(scipy.linalg.solve_triangular(R, U.conj().T @ B))
    left = U if C is None else C @ U
    norm_b = np.linalg.norm(B, axis=0)
    phi = np.max(np.linalg.norm(np.abs(R) @ s, axis=0) / norm_b)
    norm_c = np.ones(n) if C is None else np.linalg.norm(C, axis=1)
    theta = np.max(np.abs(left @ R) @ s / np.outer(norm_c, norm_b))
    return float((a + 2 * phi + theta) / np.sqrt(n))


@pytest.mark.parametrize("n, conditioning, modal", [
    (4, 1.5, True), (10, 2.0, True), (16, 2.0, True), (17, 1.5, True),   # the modal form
    (40, 2.0, True), (20, 10.0, True),                 # 40 states; κ₂(V) ≈ 10 at 20 states
    (6, 1e3, False), (12, 1e6, False),                 # eigenvectors nearly parallel
])
def test_the_modal_route_only_where_its_error_bound_allows_it(n, conditioning, modal):
    """The grid is evaluated on the modal form of T only where that form's first-order error
    bound is at most MODAL_CONDITION (10) times the substitution's — the factor the reduction
    reports is at least the one recomputed here independently with exact norms and at most
    three times it (the reduction bounds ‖R⁻¹‖₂ from above and ‖A‖₂ from below where that
    decides nothing; these cases are at least 2× from the limit); either way G is the per-point
    solve within 10·n·κ·ε ‖C‖ ‖X‖, and κ is Hager's estimate of κ₁(jωI − T) — the
    substitution's own figure (the same estimator on the same matrix), at most the exact κ₁
    and within 10× of it."""
    import dataclasses

    from thesis1 import frequency as fq

    A, B, C = _with_modes(n, conditioning, seed=n)
    w = np.geomspace(1e-2, 1e2, 300)
    X = direct(A, B, np.eye(n), w)
    for Cm in (None, C):
        red = fq.reduce(A, B, Cm)
        factor = _modal_factor(A, B, Cm)
        assert (factor <= fq.MODAL_CONDITION / 2) if modal else (factor >= 2 * fq.MODAL_CONDITION)
        assert (red.modal is not None) is modal
        if modal:
            assert factor * (1 - 1e-6) <= red.modal.factor <= 3 * factor
        G, cond = red(w, condition=True)
        G0, none = red(w, condition=False)
        bound = 10 * n * cond * EPS * _scale(Cm, X)
        assert none is None and np.all(np.abs(G0 - G).max(axis=(0, 1)) <= bound)
        ref = direct(A, B, np.eye(n) if Cm is None else Cm, w)
        assert np.all(np.abs(G - ref).max(axis=(0, 1)) <= bound)
        schur = dataclasses.replace(red, modal=None)
        Gs, cond_s = schur(w, condition=True)
        assert np.allclose(cond, cond_s, rtol=1e-8, atol=0)
        assert np.all(np.abs(G - Gs).max(axis=(0, 1)) <= bound)
    exact = _exact_cond(np.stack([1j * x * np.eye(n) - red.T for x in w]))
    assert np.all(cond <= exact * (1 + 1e-8)) and np.all(cond >= exact / 10)


@pytest.mark.parametrize("n, conditioning", [(4, 1.5), (4, 1e4), (40, 2.0)])
def test_a_grid_of_many_blocks_is_the_grid_in_one(n, conditioning, monkeypatch):
    """A grid of many blocks (5,001 frequencies, blocks of 300 or more) gives what one
    block of the whole grid gives (modal form, substitution, and the substitution's row steps
    past 32 states), and the per-point solve on a sample of it."""
    from thesis1 import frequency as fq

    A, B, _ = _with_modes(n, conditioning, seed=3)
    w = np.geomspace(1e-2, 1e2, 5001)
    red = fq.reduce(A, B)
    monkeypatch.setattr(fq, "_BLOCK_NUMBERS", 1 << 12)
    monkeypatch.setattr(fq, "_BLOCK_POINTS", 300)
    G, cond = red(w, condition=True)
    Ge, conde, scale = red.evaluate(w)
    monkeypatch.setattr(fq, "_BLOCK_NUMBERS", 1 << 30)
    G1, cond1 = red(w, condition=True)
    Ge1, conde1, scale1 = red.evaluate(w)
    assert np.allclose(cond, cond1, rtol=1e-12, atol=0)
    assert np.allclose(conde, conde1, rtol=1e-12, atol=0)
    assert np.allclose(scale, scale1, rtol=1e-12, atol=0)
    top = np.abs(G1).max(axis=(0, 1))
    assert np.all(np.abs(G - G1).max(axis=(0, 1)) <= 10 * n * cond * EPS * top)
    assert np.all(np.abs(Ge - Ge1).max(axis=(0, 1)) <= 10 * n * cond * EPS * top)
    sample = slice(0, None, 50)
    ref = direct(A, B, np.eye(n), w[sample])
    assert np.all(np.abs(G[:, :, sample] - ref).max(axis=(0, 1))
                  <= 10 * n * cond[sample] * EPS * _scale(None, ref))


@pytest.mark.parametrize("scale, route", [(1.0, True), (1e-160, False), (1e160, False)])
def test_the_diagonal_quotients_in_real_arithmetic_or_complex(scale, route):
    """1/(jω − T_kk) and |jω − T_kk|: in real arithmetic (two real quotients by |jω − T_kk|²)
    where no square can over- or underflow, else by numpy's complex division — both the
    quotient numpy computes to a few ε; and a grid at 10⁻¹⁶⁰ or 10¹⁶⁰ (the complex route) is
    still the per-point solve within 10·n·κ·ε ‖X‖."""
    from thesis1 import frequency as fq

    A, B, _ = _random_stable(6, 2, 11)
    A = A * scale
    w = np.geomspace(1e-2, 1e2, 400) * scale
    with np.errstate(over="ignore"):       # the reduction's norms of a 10¹⁶⁰ A overflow
        red = fq.reduce(A, B)
    d = fq._diagonal(red)
    n, N = A.shape[0], len(w)
    inv, aden, t = np.empty((n, N), complex), np.empty((n, N)), np.empty((n, N))
    with np.errstate(over="ignore", under="ignore"):   # as the evaluators call it
        assert fq._inverse(d, w, inv, aden, t) is route
    lam = np.diag(red.T)[:, None]
    exact = 1.0 / (1j * w[None, :] - lam)
    assert np.all(np.abs(inv - exact) <= 4 * EPS * np.abs(exact))
    assert np.all(np.abs(aden - np.abs(1j * w[None, :] - lam)) <= 4 * EPS * aden)
    G, cond = red(w, condition=True)
    X = direct(A, B, np.eye(n), w)
    top = np.abs(X).max(axis=(0, 1))             # ‖X_j‖₂ ≤ √n top (its squares overflow)
    assert np.all(np.isfinite(G)) and np.all(np.isfinite(cond)) and np.all(top > 0)
    assert np.all(np.abs(G - X).max(axis=(0, 1)) <= 10 * n * cond * EPS * math.sqrt(n) * top)
