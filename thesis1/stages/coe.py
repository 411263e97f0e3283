"""COE (+ EIGEN): the closed loop A + B K, its eigenvalues, and THESIS1's question
"WHICH ARE SAME AS DESIRED ONES ?" answered; the reference gain k_r."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..placement import other_eigenvalues
from ..placement.sensitivity import HIGH_PRECISION_LIMIT, ClosedLoop, TwoFigures, closed_loop
from ..poles import (POLE_WARNING, Stability, correct_digits, match_poles, placement_status,
                     sort_eigenvalues, stability, unstabilisable)
from ..findings import Finding, Severity
from .base import Context, PoleCheck, unmovable_unstable
from .com import Com
from .deig import Deig
from .gain import Gain

__all__ = ["Coe", "coe", "reference_gain", "pole_residuals", "ROBUST_TRY_LIMIT",
           "HIGH_PRECISION_LIMIT", "RESIDUAL_LIMIT", "closed_loop_products", "judge"]

#: COE tries robust (Tits–Yang) as an alternative only up to this many states (it is slow).
ROBUST_TRY_LIMIT = 30
#: The residuals (one SVD of an n × n matrix per pole) are computed up to this many states.
RESIDUAL_LIMIT = 64


@dataclass(frozen=True)
class Coe(PoleCheck, TwoFigures):
    """COE: A + B K, its eigenvalues matched to every requested pole, the verdict, k_r."""

    name: ClassVar[str] = "COE"
    A_closed: np.ndarray
    eigenvalues: np.ndarray
    desired: tuple[complex, ...]
    matched: np.ndarray
    pole_errors: np.ndarray
    max_pole_error: float
    status: str
    uncontrollable: np.ndarray
    k_r: np.ndarray | None = None
    warnings: tuple[Finding, ...] = ()
    unreachable: tuple[complex, ...] = ()
    unstabilisable: tuple[complex, ...] = ()
    closed_loop_stability: Stability | None = None
    #: EIGEN's open-loop eigenvalues, for the s-plane section (None when EIGEN did not run).
    open_loop: np.ndarray | None = None
    #: Output feedback (§2.2): the n − p eigenvalues of A + B K₀ C not asked for (else empty).
    other_eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    #: Each placed pole's relative residual σ_min(Ã − λI)/‖Ã‖₂, Ã the closed loop balanced
    #: by :func:`thesis1.canonical.decision_scaling` (:func:`pole_residuals`); empty beyond
    #: :data:`RESIDUAL_LIMIT` states.
    residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: eig's own (double-precision) figure, when COE judged by A + B K's eigenvalues computed
    #: in 34-digit arithmetic instead (:attr:`high_precision`); None otherwise.
    eig_error: float | None = None
    #: The alternatives COE tried when digits were lost: (what to write, its figure — the
    #: worse of its exact miss and its rounding-level movement, as COE judges its own K).
    alternatives: tuple[tuple[str, float], ...] = ()
    #: method "lqr": the poles are LQR's choice (``desired`` holds them), none was requested.
    chosen: bool = False
    #: Each requested pole's miss by the exact closed loop of the stored A, B, K (relative) ...
    exact_errors: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: ... and how far rounding-level changes of A, B and K move its eigenvalue (relative;
    #: :mod:`thesis1.placement.sensitivity`).  ``pole_errors`` is the worse of the two.
    rounding_errors: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: How the rounding figure was found: "first-order" (the bound) or "perturbed" (measured).
    rounding_method: str = "first-order"
    #: The closed-loop eigenvalues were computed in 34-digit arithmetic.
    exact_digits: bool = False

    @property
    def high_precision(self) -> bool:
        """The closed loop's eigenvalues are A + B K's computed in 34-digit arithmetic (what
        every reader shows as achieved: :attr:`achieved`)."""
        return self.exact_digits

    @property
    def achieved(self) -> np.ndarray:
        """The closed-loop eigenvalues COE judged — the one set S-PLANE, compare and the app
        show (34-digit ones where COE computed them, else eig's)."""
        return self.eigenvalues

    @property
    def max_residual(self) -> float:
        return float(self.residuals.max()) if len(self.residuals) else 0.0

    @property
    def stability(self) -> str:
        s = self.closed_loop_stability
        return s.verdict if s is not None else ""


def reference_gain(A_closed: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray | None:
    """k_r = −(C (A + B K)⁻¹ B)⁻¹ (a pseudo-inverse when C (A + B K)⁻¹ B is not square), which
    makes y settle at the reference (the lecture's k_r, in the sign u = K x + k_r r); None when
    A + B K is singular."""
    try:
        G = C @ np.linalg.solve(A_closed, B)
        return -np.linalg.pinv(G) if G.shape[0] != G.shape[1] else -np.linalg.inv(G)
    except np.linalg.LinAlgError:
        return None


def pole_residuals(A_closed: np.ndarray, poles) -> np.ndarray:
    """σ_min(Ã − λI) / ‖Ã‖₂ for each λ of ``poles``, Ã = D⁻¹ (A + B K) D with D of
    :func:`thesis1.canonical.decision_scaling` (exact powers of 2: the same eigenvalues, and no
    state's unit outweighing another's).

    λ is an exact eigenvalue of Ã + E with ‖E‖₂ = σ_min(Ã − λI): the residual is that relative
    backward error.  Unlike eig's forward error it does not grow with the eigenvalue's
    condition number, so it tells a K that places a pole from an eig that cannot resolve it
    (poles spread over decades: eig reports 1e-8 where the exact closed loop is 1e-12 off).
    """
    from ..canonical import decision_scaling

    M = np.asarray(A_closed, dtype=float)
    n = M.shape[0]
    if not len(poles) or not np.all(np.isfinite(M)):
        return np.full(len(poles), np.inf if len(poles) else 0.0)
    d = decision_scaling(M)
    Mb = M * (d[None, :] / d[:, None])
    norm = float(np.linalg.norm(Mb, 2))
    if norm == 0:
        return np.zeros(len(poles))
    out = []
    for lam in poles:
        s = np.linalg.svd(Mb - complex(lam) * np.eye(n), compute_uv=False)
        out.append(float(s[-1]) / norm)
    return np.array(out)


def high_precision_eigenvalues(A: np.ndarray, B: np.ndarray, K: np.ndarray
                               ) -> np.ndarray | None:
    """The eigenvalues of A + B K — the matrix of the double entries of A, B and K, formed
    and solved in :data:`HIGH_PRECISION_DIGITS`-digit arithmetic (mpmath) — rounded to
    doubles and sorted; None when mpmath fails to converge."""
    from ..placement.sensitivity import mp_closed_loop

    ev = mp_closed_loop(np.asarray(A, dtype=float), [(np.asarray(B, dtype=float),
                                                      np.asarray(K, dtype=float))],
                        vectors=False)
    return None if ev is None else sort_eigenvalues(ev)


def closed_loop_products(B: np.ndarray, K: np.ndarray, K0: np.ndarray | None = None,
                         C: np.ndarray | None = None) -> list[tuple[np.ndarray, ...]]:
    """The stored factors of the feedback term: (B, K), or (B, K₀, C) for output feedback
    (u = K₀ y, y = C x: the gain stored and used is K₀, not K = K₀ C)."""
    if K0 is not None and C is not None:
        return [(B, np.asarray(K0, dtype=float), C)]
    return [(B, K)]


def judge(cl: ClosedLoop, desired, unc=(), requested=None
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each requested pole paired with a closed-loop eigenvalue of ``cl``
    (:func:`_pair_outside`): (matched, the exact closed loop's relative miss, the relative
    rounding-level movement, the worse of the two).  In double precision the exact miss is
    eig's plus eig's own error bound (what the exact eigenvalue may be off eig's)."""
    matched, miss = _pair_outside(cl.eigenvalues, desired, np.asarray(unc, dtype=complex),
                                  requested)
    idx = [int(np.argmin(np.abs(cl.eigenvalues - z))) for z in matched]
    d = np.asarray(list(desired), dtype=complex)
    scale = np.where(np.abs(d) > 0, np.abs(d), 1.0)
    if not idx:
        return matched, miss, np.zeros(0), miss
    rounding = cl.movement[idx] / scale
    exact = miss + cl.eig_bound[idx] / scale
    return matched, exact, rounding, np.maximum(exact, rounding)


def closed_loop_figures(A, products, desired, unc=(), requested=None, n_high: int | None = None,
                        below: float = POLE_WARNING
                        ) -> tuple[ClosedLoop, tuple[np.ndarray, ...]]:
    """:func:`closed_loop` judged by :func:`judge`, recomputed in 34 digits (up to
    :data:`HIGH_PRECISION_LIMIT` states) where the double figures reach ``below``
    (:data:`POLE_WARNING`: where they decide the status)."""
    cl = closed_loop(A, products)
    got = judge(cl, desired, unc, requested)
    n = np.asarray(A).shape[0] if n_high is None else n_high
    if n <= HIGH_PRECISION_LIMIT and len(got[3]) and not float(got[3].max()) <= below:
        cl = closed_loop(A, products, high=True)
        got = judge(cl, desired, unc, requested)
    return cl, got


def _alternatives(ctx: Context, worst: float = 0.0) -> tuple[tuple[str, float], ...]:
    """The other designs COE tries when digits are lost — THESIS1's method with one companion
    block per index, and robust (Tits–Yang, up to :data:`ROBUST_TRY_LIMIT` states) — each with
    its figure on the same A, B and poles, judged as COE judges its own K (the worse of the
    exact miss and the rounding-level movement; in 34 digits only where its double figure
    does not already beat COE's ``worst``: an upper estimate that wins needs no refinement);
    a method that fails is left out."""
    from ..model.schema import method_not_applicable
    from ..placement import PlacementError, place

    model, system = ctx.model, ctx.system
    if model.method == "output":
        return ()
    tries = []
    if model.desired_form != "blocks" and model.method in ("luenberger",):
        tries.append(('desired_form = "blocks"', "luenberger", "blocks"))
    if (model.method != "robust" and system.n <= ROBUST_TRY_LIMIT
            and method_not_applicable("robust", system.m, ctx.poles) is None):
        tries.append(('method = "robust"', "robust", "companion"))
    out = []
    for label, method, form in tries:
        try:
            with np.errstate(all="ignore"):
                pl = place(method, system.A, system.B, ctx.poles, selection=model.selection,
                           form=form)
                _, (*_, errors) = closed_loop_figures(system.A, [(system.B, pl.K)],
                                                      list(ctx.poles),
                                                      below=max(POLE_WARNING, worst))
        except (PlacementError, np.linalg.LinAlgError, ValueError):
            continue
        out.append((label, float(errors.max()) if len(errors) else 0.0))
    return tuple(out)


def _pair_outside(eig: np.ndarray, desired, unc, requested) -> tuple[np.ndarray, np.ndarray]:
    """Each requested pole paired with a closed-loop eigenvalue (bottleneck pairing), the
    placed poles only among the eigenvalues that are not the uncontrollable ones COE lists as
    staying (each uncontrollable eigenvalue takes out its nearest closed-loop eigenvalue)."""
    desired = list(desired)
    if not len(unc) or requested is None:
        return match_poles(eig, desired)
    staying, _ = match_poles(eig, unc)
    rest = other_eigenvalues(eig, staying)
    matched = np.zeros(len(desired), dtype=complex)
    errors = np.zeros(len(desired))
    placed = [i for i, p in enumerate(desired)
              if any(abs(p - q) <= 1e-12 * max(1.0, abs(p)) for q in requested.placed)][
        :len(requested.placed)]
    others = [i for i in range(len(desired)) if i not in placed]
    if placed:
        m, e = match_poles(rest, [desired[i] for i in placed])
        matched[placed], errors[placed] = m, e
    if others:
        m, e = match_poles(staying, [desired[i] for i in others])
        matched[others], errors[others] = m, e
    return matched, errors


def coe(ctx: Context) -> Coe:
    """COE: A + B K and its eigenvalues, compared with every requested pole.

    THESIS1 printed the eigenvalues and asked "WHICH ARE SAME AS DESIRED ONES?"; thesis1
    answers: each requested pole is paired with a closed-loop eigenvalue (the pairing that
    minimises the largest relative miss) and the correct digits are always given; a warning
    above a relative error of 1e-9, a failed run above 10 % — a pole that cannot be reached on a
    partially controllable system among them — or when an uncontrollable eigenvalue has
    Re ≥ 0 (the system cannot be stabilised).  With an output matrix C, also the reference
    gain k_r (:func:`reference_gain`).

    **The figure is the worse of two**, pole by pole: the miss of the exact
    closed loop of the stored A, B, K, and how far rounding-level changes of A, B and K (one
    unit roundoff in each entry; output feedback: of A, B, K₀ and C) move its eigenvalue —
    :func:`thesis1.placement.sensitivity.closed_loop`: a first-order bound from the eigenvalue
    condition numbers, structured by the factors, computed in 34 digits where it matters (up
    to :data:`HIGH_PRECISION_LIMIT` states: where the bound or eig's own error bound passes
    1e-11, or eig's figure passes 1e-9) and measured by perturbed 34-digit evaluations where
    it passes 1e-3.  Where 34 digits were used, their eigenvalues are the achieved poles every
    reader shows (:attr:`Coe.achieved`) and eig's own figure is kept as ``eig_error``.  Digits
    and status come from the worse figure; when rounding dominates, the warning says that the
    gain is numerically fragile.  Each placed pole's balanced residual
    (:func:`pole_residuals`) is reported beside.  The placed poles are paired only with the
    eigenvalues that are not the uncontrollable ones staying (:func:`_pair_outside`).  When
    digits are lost, the alternatives are tried (:func:`_alternatives`, judged the same way)
    and only a better one is suggested.  Output feedback: the other n − p eigenvalues and the
    loop's stability.
    """
    system, g, c, d = ctx.system, ctx.get(Gain), ctx.get(Com), ctx.get(Deig)
    Acl = system.A + system.B @ g.K
    desired = tuple(ctx.poles)
    if g.method == "lqr":            # LQR chooses the poles: listed where they landed, not missed
        eig = sort_eigenvalues(np.linalg.eigvals(Acl))
        return Coe(A_closed=Acl, eigenvalues=eig, desired=tuple(eig), matched=eig,
                   pole_errors=np.zeros(len(eig)), max_pole_error=0.0,
                   status="ok" if np.all(eig.real < 0) else "failed",
                   uncontrollable=c.uncontrollable_eigenvalues,
                   k_r=reference_gain(Acl, system.B, system.C) if system.C is not None else None,
                   closed_loop_stability=stability(Acl, eig),
                   open_loop=ctx["EIGEN"].eigenvalues if "EIGEN" in ctx else None, chosen=True)
    unc = c.uncontrollable_eigenvalues
    products = closed_loop_products(system.B, g.K, g.K0 if g.method == "output" else None,
                                    system.C)
    cl, (matched, exact, rounding, errors) = closed_loop_figures(
        system.A, products, desired, unc, d.requested,
        n_high=HIGH_PRECISION_LIMIT + 1 if d.unreachable else None)
    eig = cl.eigenvalues
    eig_error = None
    if cl.high_precision:                 # eig's own figure, for the record
        _, eig_errors = _pair_outside(cl.eig_eigenvalues, desired, unc, d.requested)
        eig_error = float(eig_errors.max()) if len(eig_errors) else 0.0
    worst = float(errors.max()) if len(errors) else 0.0
    unstab = unstabilisable(unc, float(np.linalg.norm(system.A)))
    status = "failed" if unstab else placement_status(worst)
    k_r = reference_gain(Acl, system.B, system.C) if system.C is not None else None
    warnings: list[Finding] = []
    others = np.zeros(0, dtype=complex)
    cl_stability = stability(Acl, eig)
    if g.method == "output":
        others = other_eigenvalues(eig, matched)
        if cl_stability is not None and not cl_stability.asymptotic:
            warnings.append(Finding("COE", "output-loop-not-stable", Severity.WARNING, {
                "placed": len(desired), "stability": cl_stability.verdict,
                "others": tuple(complex(z) for z in others)}))
    if unstab:
        warnings.append(unmovable_unstable("COE", "uncontrollable", unstab))
    if d.unreachable:
        warnings.append(Finding("COE", "partially-controllable", Severity.WARNING, {
            "poles": tuple(complex(z) for z in d.unreachable), "rank": int(c.rank),
            "n": int(system.n), "uncontrollable": tuple(complex(z) for z in unc)}))
    placed_poles = d.poles if d.requested is not None else desired
    residuals = pole_residuals(Acl, placed_poles) if system.n <= RESIDUAL_LIMIT else \
        np.zeros(0)
    alternatives: tuple[tuple[str, float], ...] = ()
    if not d.unreachable and not worst <= POLE_WARNING:
        alternatives = _alternatives(ctx, worst)
        better = sorted((a for a in alternatives if a[1] < worst), key=lambda a: a[1])
        ex = float(exact.max()) if len(exact) else 0.0
        rd = float(rounding.max()) if len(rounding) else 0.0
        warnings.append(Finding("COE", "pole-error", Severity.WARNING, {
            "error": worst, "limit": POLE_WARNING, "digits": correct_digits(worst),
            "residual": float(residuals.max()) if len(residuals) else None,
            "exact": ex, "rounding": rd, "output": len(products[0]) == 3,
            "fragile": rd > ex,
            "better": tuple(better), "tried": tuple(alternatives)}))
    return Coe(A_closed=Acl, eigenvalues=eig, desired=desired, matched=matched,
               pole_errors=errors, max_pole_error=worst, status=status, uncontrollable=unc,
               k_r=k_r, warnings=tuple(warnings), unreachable=d.unreachable,
               unstabilisable=unstab, closed_loop_stability=cl_stability,
               open_loop=ctx["EIGEN"].eigenvalues if "EIGEN" in ctx else None,
               other_eigenvalues=others, residuals=residuals,
               alternatives=alternatives, eig_error=eig_error, exact_errors=exact,
               rounding_errors=rounding, rounding_method=cl.method,
               exact_digits=cl.high_precision)
