"""OBS: the estimator of §2.1 (Fig. 2.1.4) — a full-order Luenberger observer

    x̂' = A x̂ + B u + L (y − C x̂),      y = C x,

designed by duality with the same companion-form functions as COM … GAIN
(:func:`thesis1.canonical.companion_design`) applied to the pair (Aᵀ, Cᵀ): a gain K_d with
Aᵀ + Cᵀ K_d having the observer's poles gives, transposed, A + K_dᵀ C, so L = −K_dᵀ and
A − L C has them (eigenvalues are unchanged by transposition).

Observability of (A, C) is controllability of (Aᵀ, Cᵀ), so the crate search on (Aᵀ, Cᵀ) also
gives the observability indices; a partially observable pair (rank n_o < n) keeps the
eigenvalues of its unobservable part W₁ᵀ Aᵀ W₁, which no L moves — reported exactly as COM
reports a partially controllable pair (§2.4.6).

With the control law u = K x̂ + v (eq. 2.69 with x̂ in place of x, Theorem 2.2), the loop has 2n
states; in the coordinates (x, x̂)

    [x ]'   [ A      B K         ] [x ]   [B]
    [x̂ ]  = [ L C    A + B K − L C] [x̂ ] + [B] v,

which is similar, by S = [[I, 0], [I, −I]] (e = x − x̂, S⁻¹ = S), to

    S M S = [[A + B K, −B K], [0, A − L C]]:

its eigenvalues are those of A + B K and of A − L C (the separation principle).  OBS checks
both — A − L C against the observer's poles, and the 2n eigenvalues against the union — as COE
checks A + B K.  The 2n eigenvalues are computed in the (x, e) coordinates: S M S is formed
from M numerically and its lower-left block, L C − L C up to rounding, is measured (relative to
‖M‖: the check fails if it is not at rounding level) and then set to zero, so that ė = (A − L C) e
holds exactly for RUN2.  There the eigenvalues keep their accuracy, while those of M itself can
be ill-conditioned (the rotor with displacement sensors and THESIS1's companion form:
condition numbers ~10⁷, agreement to only ~10⁻⁶) — OBS warns with that figure.

Sign convention (the thesis's): u = K x + v, closed loop A + B K; the observer's gain enters
as A − L C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from .. import canonical
from ..findings import Finding, Severity
from ..placement.sensitivity import TwoFigures
from ..poles import (CONDITION_WARNING, POLE_WARNING, PoleSplitError, correct_digits,
                     digits_at_risk, match_poles, placement_status, sort_eigenvalues,
                     split_requested, unstabilisable)
from ..stage_order import observer_requested     # the stage names' test: no numpy
from .base import Context, PoleCheck, StageError, unmovable_unstable
from .coe import closed_loop_figures
from .com import Com
from .deig import Deig
from .gain import Gain

__all__ = ["Obs", "obs", "observer_requested", "observer_poles_of", "combined_matrix",
           "error_coordinates", "observer_gain"]




def combined_matrix(A: np.ndarray, B: np.ndarray, C: np.ndarray, K: np.ndarray,
                    L: np.ndarray) -> np.ndarray:
    """The 2n closed loop in (x, x̂): [[A, B K], [L C, A + B K − L C]] (u = K x̂ + v)."""
    BK, LC = B @ K, L @ C
    return np.block([[A, BK], [LC, A + BK - LC]])


def error_coordinates(M: np.ndarray) -> tuple[np.ndarray, float]:
    """S M S with S = [[I, 0], [I, −I]] (= S⁻¹): the 2n loop in (x, e), e = x − x̂, with its
    lower-left block (zero in exact arithmetic) set to zero; and that block's norm relative to
    ‖M‖ as formed (rounding level when M is the loop of an observer)."""
    n = M.shape[0] // 2
    S = np.block([[np.eye(n), np.zeros((n, n))], [np.eye(n), -np.eye(n)]])
    Mxe = S @ M @ S
    norm = float(np.linalg.norm(M))
    residual = float(np.linalg.norm(Mxe[n:, :n])) / norm if norm > 0 else 0.0
    Mxe[n:, :n] = 0.0
    return Mxe, residual


def observer_gain(A: np.ndarray, C: np.ndarray, poles, selection: str = "rows",
                  form: str = "companion", crate: canonical.Crate | None = None
                  ) -> tuple[np.ndarray, canonical.CompanionDesign]:
    """L of x̂' = A x̂ + B u + L (y − C x̂) with eig(A − L C) = ``poles`` (n_o of them), by
    duality: the companion-form design K_d of (Aᵀ, Cᵀ), L = −K_dᵀ.  Returns L and the design
    (every intermediate: crate, P, T, Â, B̂, rows, desired, difference, K̂, K_d); ``crate`` is
    the crate search of (Aᵀ, Cᵀ) when the caller has made it."""
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float)
    design = canonical.companion_design(A.T, C.T, poles, selection, form=form, crate=crate)
    return -design.K.T, design



def _complexes(zs) -> tuple[complex, ...]:
    return tuple(complex(z) for z in zs)


@dataclass(frozen=True)
class Obs(PoleCheck, TwoFigures):
    """OBS: the observer gain L by duality, A − L C checked, and the 2n closed loop checked."""

    name: ClassVar[str] = "OBS"
    Q: np.ndarray                       # [c_1ᵀ, Aᵀ c_1ᵀ, …]: the observability matrix, transposed
    design: canonical.CompanionDesign   # on (Aᵀ, Cᵀ)
    L: np.ndarray
    A_observer: np.ndarray
    eigenvalues: np.ndarray
    requested: tuple[complex, ...]
    #: ``observer = { speed = s }``: s (the poles are the controller's × s); None: the
    #: model's ``observer_poles`` as written.
    speed: float | None
    desired: tuple[complex, ...]        # the n poles asked for (or placed + unobservable)
    matched: np.ndarray
    pole_errors: np.ndarray
    max_pole_error: float
    unobservable: np.ndarray
    unreachable: tuple[complex, ...]
    undetectable: tuple[complex, ...]   # unobservable eigenvalues with Re ≥ 0
    combined: np.ndarray                # (x, x̂)
    combined_xe: np.ndarray             # (x, e): S M S
    block_residual: float               # ‖lower-left block of S M S‖ / ‖M‖ (0 in exact arithmetic)
    direct_error: float                 # eig(M) itself against the union (conditioning)
    combined_eigenvalues: np.ndarray
    combined_expected: np.ndarray       # eig(A + B K) ∪ eig(A − L C), computed apart
    combined_errors: np.ndarray
    combined_max_error: float
    condition_T: float
    notes: tuple[Finding, ...] = ()
    warnings: tuple[Finding, ...] = ()
    #: Each observer pole's miss by the exact A − L C of the stored A, L, C (relative) and how
    #: far rounding-level changes of them move it (:mod:`thesis1.placement.sensitivity`);
    #: ``pole_errors`` is the worse of the two.
    exact_errors: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rounding_errors: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rounding_method: str = "first-order"
    #: A − L C's eigenvalues were computed in 34-digit arithmetic.
    high_precision: bool = False

    @property
    def crate(self) -> canonical.Crate:
        return self.design.crate

    @property
    def indices(self) -> tuple[int, ...]:
        """The observability indices (the controllability indices of (Aᵀ, Cᵀ))."""
        return self.design.crate.indices

    @property
    def rank(self) -> int:
        return self.design.crate.rank

    @property
    def observable(self) -> bool:
        return self.rank == self.L.shape[0]

    @property
    def status(self) -> str:
        """ok / warning / failed: the worse of the observer's placement and the separation."""
        if self.undetectable:
            return "failed"
        order = ("ok", "warning", "failed")
        return max(placement_status(self.max_pole_error),
                   placement_status(self.combined_max_error), key=order.index)

    @property
    def observer_ok(self) -> bool:
        """A − L C has the observer's poles to the warning threshold, and the error decays."""
        return placement_status(self.max_pole_error) == "ok" and not self.undetectable

    @property
    def separation_ok(self) -> bool:
        """The 2n loop has the poles of A + B K and A − L C to the warning threshold."""
        return placement_status(self.combined_max_error) == "ok"


def observer_poles_of(ctx: Context) -> tuple[tuple[complex, ...], float | None]:
    """The observer's poles for this run and where they come from: None (``observer_poles``
    as written) or the speed s.

    ``observer_poles`` as written; or, with ``observer = { speed = s }``, each controller pole
    times s — the pole set's n poles, or (a partially controllable system given n̄ poles) the
    closed loop's: DEIG's placed poles and COM's uncontrollable eigenvalues.
    """
    model = ctx.model
    given = getattr(model, "observer_poles", None)
    if given is not None:
        return tuple(complex(p) for p in given), None
    speed = float(model.observer_speed)
    n = ctx.system.n
    controller = list(ctx.poles)
    if len(controller) != n:
        controller = list(ctx.get(Deig).poles) + list(ctx.get(Com).uncontrollable_eigenvalues)
    return tuple(speed * complex(p) for p in controller), speed


def obs(ctx: Context) -> Obs | None:
    """OBS: the observer gain L by the companion form of (Aᵀ, Cᵀ) (§2.1, Fig. 2.1.4, Theorem 2.2).

    Returns None when the model asks for no observer (the pipeline then skips OBS).  For a
    partially observable (A, C) given n poles, the poles equal to an unobservable eigenvalue are
    met by it and the rest placed (:func:`thesis1.poles.split_requested`, as DEIG does for a
    partially controllable pair); a pole that no L can reach is named.
    """
    if not observer_requested(ctx.model):
        return None
    system = ctx.system
    A, B, C = system.A, system.B, system.C
    if C is None:
        raise StageError("OBS", "observer-needs-C")
    n = system.n
    requested, speed = observer_poles_of(ctx)
    selection = ctx.model.selection
    form = ctx.model.desired_form
    crate = canonical.crate_search(A.T, C.T, selection)
    _, unobservable = canonical.uncontrollable_subspace(A.T, C.T, crate.indices)   # by duality
    try:
        split = split_requested(requested, crate.rank, unobservable)
    except PoleSplitError as e:
        raise StageError("OBS", "observer-poles", split=e.code, **e.values) from None
    try:
        L, design = observer_gain(A, C, split.placed, selection, form, crate)
    except np.linalg.LinAlgError:
        raise StageError("OBS", "singular-C-rows") from None
    except ValueError as e:
        raise StageError("OBS", "observer-design", reason=str(e)) from None
    A_obs = A - L @ C
    desired = tuple(requested) if len(requested) == n else \
        tuple(split.placed) + tuple(complex(z) for z in unobservable)
    # the worse of the exact miss of A − L C for the stored L, C and how far rounding-level
    # changes of A, L and C move its eigenvalues, as COE judges A + B K
    cl, (matched, exact, rounding, errors) = closed_loop_figures(A, [(-L, C)], desired)
    eig = cl.eigenvalues
    worst = float(errors.max()) if len(errors) else 0.0

    K = ctx.get(Gain).K
    M = combined_matrix(A, B, C, K, L)
    Mxe, residual = error_coordinates(M)
    combined = sort_eigenvalues(np.linalg.eigvals(Mxe))
    controller = np.linalg.eigvals(A + B @ K)
    # the union computed apart, in double (as the 2n loop's eigenvalues are)
    expected = sort_eigenvalues(np.concatenate([controller, cl.eig_eigenvalues]))
    _, c_errors = match_poles(combined, expected)
    c_worst = max(float(c_errors.max()) if len(c_errors) else 0.0, residual)
    _, d_errors = match_poles(np.linalg.eigvals(M), expected)
    direct = float(d_errors.max()) if len(d_errors) else 0.0

    T = design.transformation.T
    cond = float(np.linalg.cond(T)) if T.size else math.inf
    notes: list[Finding] = []
    warnings: list[Finding] = []
    if split.met:
        notes.append(Finding("OBS", "met-by-unobservable", Severity.NOTE,
                             {"poles": _complexes(split.met)}))
    undetectable = unstabilisable(unobservable, float(np.linalg.norm(A)))
    if undetectable:
        warnings.append(unmovable_unstable("OBS", "unobservable", undetectable))
    if split.unreachable:
        warnings.append(Finding("OBS", "partially-observable", Severity.WARNING, {
            "poles": _complexes(split.unreachable), "rank": int(crate.rank), "n": int(n),
            "unobservable": _complexes(unobservable)}))
    unstable = [z for z in split.placed if complex(z).real >= 0]
    if unstable:
        warnings.append(Finding("OBS", "observer-poles-unstable", Severity.WARNING,
                                {"poles": _complexes(unstable)}))
    if not worst <= POLE_WARNING and not split.unreachable:
        ex = float(exact.max()) if len(exact) else 0.0
        rd = float(rounding.max()) if len(rounding) else 0.0
        warnings.append(Finding("OBS", "observer-pole-error", Severity.WARNING, {
            "error": worst, "limit": POLE_WARNING, "digits": correct_digits(worst),
            "exact": ex, "rounding": rd, "fragile": rd > ex}))
    if not c_worst <= POLE_WARNING:
        warnings.append(Finding("OBS", "combined-pole-error", Severity.WARNING,
                                {"error": c_worst}))
    if not direct <= POLE_WARNING:
        warnings.append(Finding("OBS", "combined-ill-conditioned", Severity.WARNING, {
            "direct": direct, "residual": residual, "digits": correct_digits(c_worst)}))
    if not cond <= CONDITION_WARNING:
        warnings.append(Finding("OBS", "observer-ill-conditioned-T", Severity.WARNING,
                                {"cond": cond, "digits": digits_at_risk(cond)}))
    slowest_obs = max((complex(z).real for z in eig), default=-math.inf)
    slowest_ctl = max((complex(z).real for z in controller), default=-math.inf)
    if slowest_obs > slowest_ctl:
        notes.append(Finding("OBS", "observer-slower", Severity.NOTE,
                             {"observer": slowest_obs, "controller": slowest_ctl}))
    return Obs(Q=canonical.controllability_matrix(A.T, C.T), design=design, L=L, A_observer=A_obs,
               eigenvalues=eig, requested=requested, speed=speed, desired=desired,
               matched=matched, pole_errors=errors, max_pole_error=worst,
               unobservable=unobservable, unreachable=tuple(split.unreachable),
               undetectable=tuple(undetectable), combined=M,
               combined_xe=Mxe, block_residual=residual, direct_error=direct,
               combined_eigenvalues=combined, combined_expected=expected,
               combined_errors=c_errors, combined_max_error=c_worst, condition_T=cond,
               notes=tuple(notes), warnings=tuple(warnings), exact_errors=exact,
               rounding_errors=rounding, rounding_method=cl.method,
               high_precision=cl.high_precision)
