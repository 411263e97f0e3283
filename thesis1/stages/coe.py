"""COE (+ EIGEN): the closed loop A + B K, its eigenvalues, and THESIS1's question
"WHICH ARE SAME AS DESIRED ONES ?" answered; the reference gain k_r."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..placement import other_eigenvalues
from ..poles import (POLE_WARNING, Stability, correct_digits, match_poles, placement_status,
                     placement_verdict, pole_text, sort_eigenvalues, stability, unstabilisable)
from .base import Context, PoleCheck
from .com import Com
from .deig import Deig
from .gain import Gain

__all__ = ["Coe", "coe", "reference_gain", "pole_residuals", "ROBUST_TRY_LIMIT",
           "HIGH_PRECISION_LIMIT", "RESIDUAL_LIMIT"]

#: COE tries robust (Tits–Yang) as an alternative only up to this many states (it is slow).
ROBUST_TRY_LIMIT = 30
#: When eig reports a pole error above POLE_WARNING, COE recomputes the eigenvalues of
#: A + B K (its double entries, exactly) in 34-digit arithmetic up to this many states.
HIGH_PRECISION_LIMIT = 12
HIGH_PRECISION_DIGITS = 34
#: The residuals (one SVD of an n × n matrix per pole) are computed up to this many states.
RESIDUAL_LIMIT = 64


@dataclass(frozen=True)
class Coe(PoleCheck):
    """COE: A + B K, its eigenvalues matched to every requested pole, the verdict, k_r."""

    name: ClassVar[str] = "COE"
    title: ClassVar[str] = "the closed loop A + B K, checked"
    A_closed: np.ndarray
    eigenvalues: np.ndarray
    desired: tuple[complex, ...]
    matched: np.ndarray
    pole_errors: np.ndarray
    max_pole_error: float
    status: str
    uncontrollable: np.ndarray
    k_r: np.ndarray | None = None
    warnings: tuple[str, ...] = ()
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
    #: The alternatives COE tried when digits were lost: (what to write, its largest error).
    alternatives: tuple[tuple[str, float], ...] = ()
    #: method "lqr": the poles are LQR's choice (``desired`` holds them), none was requested.
    chosen: bool = False

    @property
    def high_precision(self) -> bool:
        """The errors are those of A + B K's eigenvalues computed in 34-digit arithmetic (eig
        in double precision over-reported them: its own figure is ``eig_error``)."""
        return self.eig_error is not None

    @property
    def max_residual(self) -> float:
        return float(self.residuals.max()) if len(self.residuals) else 0.0

    @property
    def stability(self) -> str:
        s = self.closed_loop_stability
        return s.verdict if s is not None else ""

    @property
    def verdict(self) -> str:
        if self.chosen:
            return (f"LQR chose the closed-loop poles (none was requested): "
                    f"{pole_text(self.eigenvalues)}; the loop is {self.stability}")
        if self.unstabilisable:
            return (f"the system cannot be stabilised: the uncontrollable eigenvalue"
                    f"{'s' if len(self.unstabilisable) > 1 else ''} "
                    f"{pole_text(self.unstabilisable)} (Re ≥ 0) cannot be moved by any feedback")
        stay = (f"; the uncontrollable eigenvalues {pole_text(self.uncontrollable)} stay"
                if len(self.uncontrollable) else "")
        others = ""
        if len(self.other_eigenvalues):
            s = self.closed_loop_stability
            others = (f"; the other {len(self.other_eigenvalues)} eigenvalues (output "
                      f"feedback places only p = {len(self.desired)}) landed at "
                      f"{pole_text(self.other_eigenvalues)}"
                      + (f"; the loop is {s.verdict}" if s is not None else ""))
        how = "" if not self.high_precision else (
            f" (A + B K's eigenvalues computed in {HIGH_PRECISION_DIGITS}-digit arithmetic; "
            f"eig in double precision reported {self.eig_error:.1e})")
        return placement_verdict("closed-loop", self.max_pole_error, self.desired, self.matched,
                                 self.pole_errors, self.unreachable,
                                 "(A, B) is not controllable there") + how + stay + others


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
    doubles: what the gain really gives, where eig in double precision over-reports the error
    of ill-conditioned eigenvalues.  None when mpmath fails to converge."""
    import mpmath

    ctx = mpmath.mp.clone()          # a context of its own: the global precision is untouched
    ctx.dps = HIGH_PRECISION_DIGITS
    try:
        M = ctx.matrix(np.asarray(A, dtype=float).tolist()) + \
            ctx.matrix(np.asarray(B, dtype=float).tolist()) * \
            ctx.matrix(np.asarray(K, dtype=float).tolist())
        ev = ctx.eig(M, left=False, right=False)
        return sort_eigenvalues(np.array([complex(z) for z in ev], dtype=complex))
    except (ZeroDivisionError, ValueError, ArithmeticError):
        return None


def _alternatives(ctx: Context, high: bool = False) -> tuple[tuple[str, float], ...]:
    """The other designs COE tries when digits are lost — THESIS1's method with one companion
    block per index, and robust (Tits–Yang, up to :data:`ROBUST_TRY_LIMIT` states) — each with
    its largest pole error on the same A, B and poles (by the 34-digit eigenvalues when
    ``high``, as COE judged its own K); a method that fails is left out."""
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
        except (PlacementError, np.linalg.LinAlgError, ValueError):
            continue
        err = float(pl.max_pole_error)
        if high and not err <= POLE_WARNING:          # judged as COE judged its own K
            exact = high_precision_eigenvalues(system.A, system.B, pl.K)
            if exact is not None:
                err = float(match_poles(exact, list(ctx.poles))[1].max())
        out.append((label, err))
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

    Where eig's figure passes 1e-9 (up to :data:`HIGH_PRECISION_LIMIT` states) the eigenvalues
    of A + B K are recomputed in 34 digits (:func:`high_precision_eigenvalues`) and judge,
    eig's figure kept as ``eig_error``; each placed pole's balanced residual
    (:func:`pole_residuals`) is reported beside.  The placed poles are paired only with the
    eigenvalues that are not the uncontrollable ones staying (:func:`_pair_outside`).  When
    digits are lost, the alternatives are tried (:func:`_alternatives`) and only a better one
    is suggested.  Output feedback: the other n − p eigenvalues and the loop's stability.
    """
    system, g, c, d = ctx.system, ctx.get(Gain), ctx.get(Com), ctx.get(Deig)
    Acl = system.A + system.B @ g.K
    eig = sort_eigenvalues(np.linalg.eigvals(Acl))
    desired = tuple(ctx.poles)
    if g.method == "lqr":            # LQR chooses the poles: listed where they landed, not missed
        return Coe(A_closed=Acl, eigenvalues=eig, desired=tuple(eig), matched=eig,
                   pole_errors=np.zeros(len(eig)), max_pole_error=0.0,
                   status="ok" if np.all(eig.real < 0) else "failed",
                   uncontrollable=c.uncontrollable_eigenvalues,
                   k_r=reference_gain(Acl, system.B, system.C) if system.C is not None else None,
                   closed_loop_stability=stability(Acl, eig),
                   open_loop=ctx["EIGEN"].eigenvalues if "EIGEN" in ctx else None, chosen=True)
    unc = c.uncontrollable_eigenvalues
    matched, errors = _pair_outside(eig, desired, unc, d.requested)
    worst = float(errors.max()) if len(errors) else 0.0
    unstab = unstabilisable(unc, float(np.linalg.norm(system.A)))
    status = placement_status(worst)
    if unstab:
        status = "failed"
    k_r = reference_gain(Acl, system.B, system.C) if system.C is not None else None
    warnings: list[str] = []
    others = np.zeros(0, dtype=complex)
    cl_stability = stability(Acl, eig)
    if g.method == "output":
        others = other_eigenvalues(eig, matched)
        if cl_stability is not None and not cl_stability.asymptotic:
            warnings.append(f"COE: output feedback placed the {len(desired)} poles asked, but "
                            f"the loop is {cl_stability.verdict}: the other eigenvalues "
                            f"{pole_text(others)} are not all in the left half-plane")
    if unstab:
        warnings.append(f"COE: not stabilisable: the uncontrollable eigenvalue"
                        f"{'s' if len(unstab) > 1 else ''} {pole_text(unstab)} (Re ≥ 0) "
                        f"cannot be moved by any feedback")
    if d.unreachable:
        warnings.append(f"COE: {pole_text(d.unreachable)} cannot be reached: (A, B) is only "
                        f"partially controllable ({c.rank} of {system.n} states); give the "
                        f"{c.rank} poles of the controllable part, or the uncontrollable "
                        f"eigenvalues {pole_text(unc)} among the {system.n}")
    placed_poles = d.poles if d.requested is not None else desired
    residuals = pole_residuals(Acl, placed_poles) if system.n <= RESIDUAL_LIMIT else \
        np.zeros(0)
    high = False                     # judged by the 34-digit eigenvalues
    eig_error = None
    alternatives: tuple[tuple[str, float], ...] = ()
    if not worst <= POLE_WARNING and system.n <= HIGH_PRECISION_LIMIT and not d.unreachable:
        exact = high_precision_eigenvalues(system.A, system.B, g.K)
        if exact is not None:
            m2, e2 = _pair_outside(exact, desired, unc, d.requested)
            eig_error, high = worst, True
            matched, errors = m2, e2
            worst = float(errors.max()) if len(errors) else 0.0
            status = "failed" if unstab else placement_status(worst)
    if not d.unreachable and not worst <= POLE_WARNING:
        alternatives = _alternatives(ctx, high)
        better = sorted((a for a in alternatives if a[1] < worst), key=lambda a: a[1])
        if better:
            hint = "; ".join(f"{t} places them to {e:.1e} here" for t, e in better)
        elif alternatives:
            hint = ("no alternative tried does better here (" +
                    ", ".join(f"{t}: {e:.1e}" for t, e in alternatives) + ")")
        else:
            hint = "no alternative applies here"
        resid = (f"; largest residual {float(residuals.max()):.1e}" if len(residuals) else "")
        warnings.append(f"COE: largest relative pole error {worst:.1e} > {POLE_WARNING:g} "
                        f"({correct_digits(worst)} correct digits{resid}); {hint}")
    return Coe(A_closed=Acl, eigenvalues=eig, desired=desired, matched=matched,
               pole_errors=errors, max_pole_error=worst, status=status, uncontrollable=unc,
               k_r=k_r, warnings=tuple(warnings), unreachable=d.unreachable,
               unstabilisable=unstab, closed_loop_stability=cl_stability,
               open_loop=ctx["EIGEN"].eigenvalues if "EIGEN" in ctx else None,
               other_eigenvalues=others, residuals=residuals,
               alternatives=alternatives, eig_error=eig_error)
