"""The direct design procedure (Fallside–Seraji), §2.3.3–2.3.4, and the choice of q.

Single input (§2.3.3).  With G(s) = (sI − A)⁻¹ b = g(s)/F(s), F(s) = |sI − A|, the feedback
u = p x moves the characteristic polynomial from F(s) to H(s) = |sI − A − b p|, and

    Σ p_i g_i(s) = ± (H(s) − F(s))                                   (eq. 2.34)

(the thesis writes the sign of u = −p x; with its own u = p x, F − H = p g(s), by the matrix
determinant lemma).  The numerator vector is g(s) = adj(sI − A) b = Σ_k s^{n−1−k} w_k with
w_0 = b, w_k = A w_{k−1} + a_k b (the Faddeev–LeVerrier recursion, F = s^n + a_1 s^{n−1} + …),
so equating coefficients of like powers of s gives the linear system

    p [w_0, w_1, …, w_{n−1}] = (a_1 − α_1, …, a_n − α_n),

α_k being the coefficients of H(s).  [w_0 … w_{n−1}] is the controllability matrix times a
triangular Toeplitz matrix of ones on its diagonal: it is invertible exactly when (A, b) is
controllable.

Multi-input (§2.3.4).  K = q p: the closed-loop poles of (A, B, K) are those of the
single-input pair (A, B q) with feedback p (eq. 2.35–2.36).  The thesis leaves open "the way in
which q must be chosen"; :func:`choose_q` picks q on the unit sphere so that (A, B q) stays
controllable and ‖K‖ (or κ(V) of A + B K) is smallest.  q and −q give the same K, so for m = 2
one angle θ ∈ [0, π) is searched (a fine grid, then a bounded scalar refinement); for m > 2 a
multi-start Nelder–Mead on q/‖q‖ from the axes, the default q and quasi-random points of the
sphere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..choices import DIRECT_OBJECTIVES
from .errors import PlacementError, note
from .result import assess, eigenvector_condition, is_controllable

__all__ = ["numerator_coefficients", "single_input_gain", "direct_gain", "QChoice", "choose_q",
           "default_q", "direct_placement", "objective_value"]

#: Grid of angles for m = 2 (θ ∈ [0, π)), before the scalar refinement.
ANGLE_GRID = 360


def numerator_coefficients(A: np.ndarray, b: np.ndarray, a: np.ndarray | None = None
                           ) -> np.ndarray:
    """W = [w_0, …, w_{n−1}]: column k holds the coefficient of s^{n−1−k} in g(s) = adj(sI − A) b.

    g_i(s) of eq. 2.32 is row i of W times (s^{n−1}, …, s, 1)ᵀ.  ``a`` is [1, a_1, …, a_n] of
    F(s) = |sI − A| when the caller has it (the q search asks for it hundreds of times).
    """
    a = np.real(np.poly(A)) if a is None else a
    n = A.shape[0]
    w = [np.asarray(b, dtype=float)]
    for k in range(1, n):
        w.append(A @ w[-1] + a[k] * w[0])
    return np.column_stack(w)


def characteristic_pair(A, poles) -> tuple[np.ndarray, np.ndarray]:
    """(a, α): the coefficients [1, a_1, …, a_n] of |sI − A| and of the desired Π (s − p_i)."""
    a = np.real(np.poly(np.asarray(A, dtype=float)))
    alpha = np.real(np.poly(np.sort_complex(np.asarray(poles, dtype=complex))))
    return a, alpha


def single_input_gain(A, b, poles, pair: tuple[np.ndarray, np.ndarray] | None = None
                      ) -> np.ndarray:
    """p (length n) of u = p x placing the poles of (A, b), by eq. 2.34.  ``pair`` is
    :func:`characteristic_pair` of (A, poles) when the caller has it.

    Raises :class:`PlacementError` when (A, b) is not controllable.
    """
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float).reshape(-1)
    a, alpha = characteristic_pair(A, poles) if pair is None else pair
    W = numerator_coefficients(A, b, a)
    try:
        return np.linalg.solve(W.T, a[1:] - alpha[1:])
    except np.linalg.LinAlgError:
        raise PlacementError("direct: (A, B q) is not controllable: the coefficient matrix of "
                             "eq. 2.34 is singular", "direct-not-controllable") from None


def default_q(m: int) -> np.ndarray:
    """q = (1, 1, …, 1)/√m."""
    return np.ones(m) / math.sqrt(m)


def _canonical_sign(q: np.ndarray) -> np.ndarray:
    """q and −q give the same K = q p; report the one whose first non-zero entry is positive."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    nz = np.flatnonzero(np.abs(q) > 1e-12)
    return -q if len(nz) and q[nz[0]] < 0 else q


def direct_gain(A, B, poles, q) -> np.ndarray:
    """K = q p (§2.3.4) for the given q (normalised to ‖q‖ = 1)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    q = np.asarray(q, dtype=float).reshape(-1)
    if q.shape != (B.shape[1],):
        raise PlacementError(f"direct: q must have m = {B.shape[1]} entries, got {q.size}")
    norm = np.linalg.norm(q)
    if not math.isfinite(norm) or norm == 0:
        raise PlacementError("direct: q must be finite and not all zeros")
    q = q / norm
    b = B @ q
    if not is_controllable(A, b):
        raise PlacementError(f"direct: (A, B q) is not controllable for q = "
                             f"({', '.join(f'{v:.6g}' for v in q)}); choose another q")
    return np.outer(q, single_input_gain(A, b, poles))


def objective_value(A, B, poles, q, objective: str = "norm",
                    pair: tuple[np.ndarray, np.ndarray] | None = None) -> float:
    """‖K‖ (objective "norm") or κ(V) of A + B K ("condition") for K = q p; inf when (A, B q)
    is not controllable.  ``pair``: :func:`characteristic_pair` of (A, poles), if known."""
    q = np.asarray(q, dtype=float)
    norm = np.linalg.norm(q)
    if norm == 0 or not math.isfinite(norm):
        return math.inf
    q = q / norm
    b = B @ q
    if not is_controllable(A, b):
        return math.inf
    with np.errstate(all="ignore"):
        try:
            p = single_input_gain(A, b, poles, pair)
        except PlacementError:
            return math.inf
        if not np.all(np.isfinite(p)):
            return math.inf
        if objective == "norm":
            return float(np.linalg.norm(p))          # ‖q p‖_F = ‖q‖ ‖p‖ = ‖p‖
        return eigenvector_condition(A + np.outer(b, p))


@dataclass(frozen=True)
class QChoice:
    """The q found by :func:`choose_q` and what it gains over q = (1, …, 1)/√m."""

    q: np.ndarray
    objective: str
    value: float
    default_value: float
    evaluations: int

    @property
    def gain(self) -> float:
        """objective(default q) / objective(q found) (≥ 1; inf when the default q loses
        controllability)."""
        if self.value == 0:
            return math.inf
        return self.default_value / self.value


def choose_q(A, B, poles, objective: str = "norm") -> QChoice:
    """The unit q of K = q p for which (A, B q) is controllable and ‖K‖ (or κ(V)) is least.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    poles : n desired poles
    objective : {"norm", "condition"}
        ``"norm"`` minimises ‖K‖ = ‖p‖; ``"condition"`` minimises κ(V) of A + B K, the
        sensitivity of the placed poles.

    Returns
    -------
    QChoice

    Notes
    -----
    The objective grows without bound as (A, B q) approaches uncontrollability (eq. 2.34's
    matrix becomes singular), so the minimiser stays away from the q that lose
    controllability; a q the crate search finds uncontrollable scores inf and is never
    returned.  For m = 2, q = (cos θ, sin θ): a grid of :data:`ANGLE_GRID` angles on [0, π),
    then a bounded refinement around the best.  For m > 2: Nelder–Mead on q/‖q‖ from the four
    best of the ± axes, the default q and 2^⌈log₂ 16m⌉ scrambled-Sobol points of the sphere
    (seeded: the result is reproducible).
    """
    from scipy.optimize import minimize, minimize_scalar

    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    m = B.shape[1]
    if objective not in DIRECT_OBJECTIVES:
        raise PlacementError(f"direct: objective must be 'norm' or 'condition', got "
                             f"{objective!r}")
    count = 0
    pair = characteristic_pair(A, poles)        # the same for every q

    def f(q: np.ndarray) -> float:
        nonlocal count
        count += 1
        return objective_value(A, B, poles, q, objective, pair)

    q0 = default_q(m)
    v0 = f(q0)
    best_q, best_v = q0, v0
    if m == 1:
        return QChoice(q=np.ones(1), objective=objective, value=v0, default_value=v0,
                       evaluations=count)

    def consider(q: np.ndarray, v: float) -> None:
        nonlocal best_q, best_v
        if v < best_v:
            best_q, best_v = np.asarray(q, dtype=float) / np.linalg.norm(q), v

    if m == 2:
        def angle(theta: float) -> np.ndarray:
            return np.array([math.cos(theta), math.sin(theta)])

        thetas = np.arange(ANGLE_GRID) * (math.pi / ANGLE_GRID)
        values = np.array([f(angle(t)) for t in thetas])
        if np.any(np.isfinite(values)):
            k = int(np.argmin(values))
            consider(angle(thetas[k]), float(values[k]))
            step = math.pi / ANGLE_GRID
            res = minimize_scalar(lambda t: f(angle(t)), bounds=(thetas[k] - step,
                                                                 thetas[k] + step),
                                  method="bounded", options={"xatol": 1e-10})
            if math.isfinite(res.fun):
                consider(angle(res.x), float(res.fun))
    else:
        from scipy.stats import qmc

        starts = [q0] + [s * e for e in np.eye(m) for s in (1.0, -1.0)]
        z = qmc.Sobol(d=m, scramble=True, seed=12345).random_base2(
            int(math.ceil(math.log2(16 * m))))
        from scipy.stats import norm as normal

        g = normal.ppf(np.clip(z, 1e-12, 1 - 1e-12))  # Gaussian → uniform on the sphere
        starts += [v / np.linalg.norm(v) for v in g]
        scored = sorted(((f(s), i) for i, s in enumerate(starts)), key=lambda t: t[0])
        for v, i in scored[:4]:
            if not math.isfinite(v):
                continue
            consider(starts[i], v)

            def logf(x: np.ndarray) -> float:
                val = f(x)
                return math.log(val) if 0 < val < math.inf else 1e300

            res = minimize(logf, starts[i], method="Nelder-Mead",
                           options={"xatol": 1e-8, "fatol": 1e-12, "maxiter": 400 * m})
            consider(res.x, f(res.x))
    best_q = _canonical_sign(best_q)
    if not math.isfinite(best_v) or not is_controllable(A, B @ best_q):
        raise PlacementError("direct: no q on the unit sphere keeps (A, B q) controllable "
                             "(the system is not cyclic); K = q p cannot place these poles",
                             "direct-no-q")
    return QChoice(q=best_q, objective=objective, value=best_v, default_value=v0,
                   evaluations=count)


def direct_placement(A, B, poles, q=None, objective: str = "norm"):
    """The :class:`~thesis1.placement.Placement` of K = q p, with q given or chosen.

    The notes say which q was used and, when it was chosen, how much it gains over
    q = (1, …, 1)/√m in the objective.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    m = B.shape[1]
    details: dict = {}
    notes = []
    if q is not None:
        q = np.asarray(q, dtype=float).reshape(-1)
        K = direct_gain(A, B, poles, q)
        q = q / np.linalg.norm(q)
        notes.append(note("q-given", q=tuple(float(v) for v in q)))
    elif m == 1:
        q = np.ones(1)
        K = direct_gain(A, B, poles, q)
    else:
        choice = choose_q(A, B, poles, objective)
        q = choice.q
        K = direct_gain(A, B, poles, q)
        details["q_search"] = choice
        notes.append(note("q-chosen", q=tuple(float(v) for v in q), objective=objective,
                          value=float(choice.value), m=int(m),
                          default_value=float(choice.default_value), gain=float(choice.gain)))
    return assess("direct", A, B, K, poles, q=q, notes=notes, details=details)
