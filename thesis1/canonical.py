"""The multi-input controllable companion form (thesis §2.4.3–2.4.7).

The pieces THESIS1's COM, TMAT, ATRA, SEIG, DEIG and GAIN are built from, for any n and m:

* :func:`crate_search` — the controllability indices p_i by searching the crate of vectors
  A^j b_i by rows (Scheme III, Luenberger, the default) or by columns (Scheme II), §2.4.4;
* :func:`selected_controllability_matrix` — P = [b_1 … A^{p_1−1} b_1, b_2 …], eq. 2.55;
* :func:`transformation` — the rows e_i = row k_i of P⁻¹ (eq. 2.61–2.62) and
  T = [e_1; e_1 A; …; e_m A^{p_m−1}] (eq. 2.63), completed for partially controllable systems
  by the orthogonal complement of the controllable subspace (§2.4.6, eq. 2.66–2.67);
* :func:`companion_matrix` and :func:`companion_rows` — the desired companion matrix of
  eq. 2.71 and the rows k_i = p_1 + … + p_i it is matched on (eq. 2.56–2.57, 2.73).

All functions are pure and take numpy arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .choices import DESIRED_FORMS, SELECTIONS
from .poles import sort_eigenvalues

__all__ = ["Crate", "crate_search", "controllability_indices", "controllability_matrix",
           "selected_controllability_matrix", "Transformation", "transformation",
           "companion_rows", "companion_matrix", "characteristic_coefficients",
           "transformed_system", "uncontrollable_part", "uncontrollable_subspace",
           "companion_gain", "CompanionDesign",
           "companion_design", "DesiredForm", "desired_form", "partition_poles",
           "DEFAULT_RANK_TOL", "decision_scaling"]

# DESIRED_FORMS (thesis1.choices): the forms of the desired matrix A*, THESIS1's one companion
# matrix of degree n̄ (eq. 2.71), or one companion block per controllability index.

#: Relative size of the part of A^j b_i outside the span of the vectors already selected below
#: which the vector counts as dependent.
DEFAULT_RANK_TOL = 1e-9


@dataclass(frozen=True)
class Crate:
    """The crate diagram of §2.4.4: ``cells[j][i]`` is 'x' (A^j b_i selected), '0' (the first
    dependent vector of column i) or '' (not examined)."""

    indices: tuple[int, ...]
    cells: tuple[tuple[str, ...], ...]
    selection: str

    @property
    def rank(self) -> int:
        """n̄, the dimension of the controllable subspace."""
        return sum(self.indices)


def _unit(v: np.ndarray) -> np.ndarray | None:
    """v / ‖v‖, scaled by max |v_i| first so that ‖v‖ neither underflows nor overflows; None
    when v is zero or not finite."""
    scale = float(np.max(np.abs(v))) if v.size else 0.0
    if not (scale > 0.0 and np.isfinite(scale)):
        return None
    w = v / scale
    return w / np.linalg.norm(w)


def _residual(basis: np.ndarray, v: np.ndarray) -> float:
    """‖v − projection of v on span(basis)‖ / ‖v‖, by twice-applied Gram–Schmidt."""
    w = _unit(v)
    if w is None:
        return 0.0
    for _ in range(2):
        if basis.shape[1]:
            w = w - basis @ (basis.T @ w)
    return float(np.linalg.norm(w))


def decision_scaling(A: np.ndarray, sweeps: int = 60, *, with_sweeps: bool = False
                     ) -> np.ndarray | tuple[np.ndarray, int]:
    """A diagonal D (powers of 2) such that the rows of D⁻¹ A D have comparable norms.

    Rank decisions must not depend on units: a state's scale (metres against metres per
    second, or a mass of 1e-9 kg) changes ‖A^j b_i‖'s components by orders of magnitude while
    the controllability indices are the same for every D (they are invariant under a change of
    state coordinates).  Each sweep moves every d_i by half of log₂(r_i/ρ), where r_i is the
    off-diagonal norm of row i of D⁻¹ A D and ρ the largest row norm (the diagonal, which no D
    changes, included): a row whose couplings are small next to the rest of the matrix — the
    structural 1 of ẋ = v beside dampings of 1e11 s⁻¹ — is scaled up until it counts.  Rows
    without couplings keep d_i = 1.  Powers of 2 make D⁻¹ A D exact (no rounding).

    **It stops when a sweep no longer improves** the balance, Σ log₂(r_i/ρ)² over the rows
    with couplings: a sweep is kept only when it lowers that sum (by more than 1e-9 of it,
    round-off); otherwise the D before it is returned.  The rounded half steps otherwise cycle
    — period 2 or 4, or a drift along a direction where the sum is flat (the loop with
    displacement sensors) — so a fixed number of sweeps ran to its cap on 8 of the 12 bundled
    closed loops, ending on whichever member of the cycle the cap fell on.  ``sweeps`` is a
    safety cap only; ``with_sweeps`` also returns the number of sweeps kept.
    """
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    e = np.zeros(n)                                  # d = 2**e
    kept = 0
    if n < 2 or not np.all(np.isfinite(A)):
        return (np.ones(n), 0) if with_sweeps else np.ones(n)
    absA = np.abs(A)
    diag = np.diag(absA).copy()
    off = absA - np.diag(diag)

    def measure(e: np.ndarray) -> tuple[np.ndarray, float, np.ndarray, float]:
        d = np.exp2(e)
        S = off * (d[None, :] / d[:, None])
        r = np.sqrt(np.sum(S * S, axis=1))
        rho = float(np.max(np.maximum(r, diag)))
        live = r > 0
        spread = float(np.sum(np.log2(r[live] / rho) ** 2)) if rho > 0 and live.any() \
            else 0.0
        return r, rho, live, spread

    r, rho, live, spread = measure(e)
    for _ in range(sweeps):
        if not rho > 0 or not np.any(live):
            break
        step = np.zeros(n)
        step[live] = np.round(0.5 * np.log2(r[live] / rho))
        step = np.clip(step, -64, 64)
        if not np.any(step):
            break
        trial = e + step
        trial = np.clip(trial - trial.max(), -900, 0)    # only the ratios matter
        r2, rho2, live2, spread2 = measure(trial)
        if not spread2 < spread - 1e-9 * max(1.0, spread):
            break
        e, r, rho, live, spread = trial, r2, rho2, live2, spread2
        kept += 1
    d = np.exp2(e)
    return (d, kept) if with_sweeps else d


def crate_search(A: np.ndarray, B: np.ndarray, selection: str = "rows",
                 tol: float = DEFAULT_RANK_TOL, *, rank_test: str = "staircase",
                 scaled: bool = True) -> Crate:
    """Select n̄ independent vectors A^j b_i, keeping every lower power of a selected chain.

    Parameters
    ----------
    A, B : arrays of shape (n, n) and (n, m)
    selection : {"rows", "columns"}
        ``"rows"`` searches the crate row by row — b_1, b_2, …, A b_1, A b_2, … (Scheme III;
        the indices do not depend on the order of the inputs).  ``"columns"`` follows each input
        as far as it goes before the next (Scheme II).
    tol : float
        A vector is dependent when its part outside the span of those selected is below
        ``tol`` times its length.
    rank_test : {"staircase", "powers"}
        ``"staircase"`` (the default) tests, in place of A^j b_i, the vector A q where q is the
        orthonormal new direction A^{j−1} b_i contributed (the orthogonal staircase, or block
        Arnoldi, form of the controllability matrix): it differs from A^j b_i only by vectors
        already selected, so the decisions are those of the crate of §2.4.4 in exact
        arithmetic, but they are not swamped by the dominant eigenvector as the powers A^j b_i
        are — on stiff systems (eigenvalues spread over decades) the tests on the powers
        declare controllable systems partially controllable from n ≈ 10 on.
        ``"powers"`` tests the powers A^j b_i themselves (the plain rank tests of §2.4.4).
    scaled : bool
        Decide on D⁻¹ A D, D⁻¹ B with D of :func:`decision_scaling` (the default): the indices
        do not depend on D in exact arithmetic, and with it they do not depend on the units
        in floating point either (a rotor with ε = 0.9999999 or M = 1e-9 kg is found
        controllable, as it is for any parameters).  ``False`` decides on A, B as given.

    Returns
    -------
    Crate
        The controllability indices p_i and the diagram; ``sum(p) = n̄ < n`` means the system is
        only partially controllable.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = B.shape
    if selection not in SELECTIONS:
        raise ValueError(f"selection must be 'rows' or 'columns', got {selection!r}")
    if rank_test not in ("staircase", "powers"):
        raise ValueError(f"rank_test must be 'staircase' or 'powers', got {rank_test!r}")
    staircase = rank_test == "staircase"
    if scaled:
        d = decision_scaling(A)
        A = A * (d[None, :] / d[:, None])
        B = B / d[:, None]
    basis = np.zeros((n, 0))
    cells = [["" for _ in range(m)] for _ in range(n + 1)]
    p = [0] * m

    def try_add(i: int, j: int, v: np.ndarray) -> bool:
        nonlocal basis
        if basis.shape[1] >= n:
            return False
        r = _residual(basis, v)
        if r > tol:
            w = _unit(v)
            w = w - basis @ (basis.T @ w)
            w = w - basis @ (basis.T @ w)
            basis = np.column_stack([basis, w / np.linalg.norm(w)])
            cells[j][i] = "x"
            p[i] += 1
            return True
        cells[j][i] = "0"
        return False

    def next_vector(v: np.ndarray) -> np.ndarray:
        # A times the new direction just selected (staircase), or the next power A^{j+1} b_i.
        return A @ basis[:, -1] if staircase else A @ v

    if selection == "rows":
        chains = [B[:, i].copy() for i in range(m)]
        alive = [True] * m
        for j in range(n):
            for i in range(m):
                if alive[i] and basis.shape[1] < n:
                    alive[i] = try_add(i, j, chains[i])
                    if alive[i]:
                        chains[i] = next_vector(chains[i])
            if not any(alive) or basis.shape[1] >= n:
                break
    else:
        for i in range(m):
            v = B[:, i].copy()
            for j in range(n):
                if basis.shape[1] >= n or not try_add(i, j, v):
                    break
                v = next_vector(v)
    depth = max((j for j in range(n + 1) if any(cells[j])), default=0) + 1
    return Crate(indices=tuple(p), cells=tuple(tuple(r) for r in cells[:depth]),
                 selection=selection)


def controllability_indices(A: np.ndarray, B: np.ndarray, selection: str = "rows",
                            tol: float = DEFAULT_RANK_TOL, *,
                            rank_test: str = "staircase") -> tuple[int, ...]:
    """The controllability indices (p_1, …, p_m) of :func:`crate_search`."""
    return crate_search(A, B, selection, tol, rank_test=rank_test).indices


def controllability_matrix(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Q grouped by input, as COM prints it: [b_1, A b_1, …, A^{n−1} b_1, b_2, …] (n × nm)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = B.shape
    cols = []
    for i in range(m):
        v = B[:, i]
        for _ in range(n):
            cols.append(v)
            v = A @ v
    return np.column_stack(cols)


def selected_controllability_matrix(A: np.ndarray, B: np.ndarray,
                                    indices: tuple[int, ...]) -> np.ndarray:
    """P = [b_1, A b_1, …, A^{p_1−1} b_1, b_2, …, A^{p_m−1} b_m] of eq. 2.55 (n × n̄)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    cols = []
    for i, p in enumerate(indices):
        v = B[:, i]
        for _ in range(p):
            cols.append(v)
            v = A @ v
    return np.column_stack(cols) if cols else np.zeros((B.shape[0], 0))


def companion_rows(indices: tuple[int, ...]) -> tuple[int, ...]:
    """The rows k_i = p_1 + … + p_i (1-based) of eq. 2.56, for the inputs with p_i > 0."""
    rows, k = [], 0
    for p in indices:
        if p:
            k += p
            rows.append(k)
    return tuple(rows)


@dataclass(frozen=True)
class Transformation:
    """What TMAT builds: P⁻¹ (completed to n × n), the rows e_i, the chains e_i A^j, and T."""

    P_inverse: np.ndarray
    e: np.ndarray
    chains: np.ndarray
    T: np.ndarray
    complement: np.ndarray


def transformation(A: np.ndarray, P: np.ndarray, indices: tuple[int, ...]) -> Transformation:
    """T of eq. 2.63 from P of eq. 2.55.

    e_i is row k_i of P⁻¹; T stacks e_i A^j for j < p_i, input by input.  When P has only
    n̄ < n columns (§2.4.6), P is completed by an orthonormal basis W₁ of the orthogonal
    complement of its span before inverting, and the last n − n̄ rows of T are W₁ᵀ: the
    uncontrollable coordinates then see neither B nor the controllable states (eq. 2.67).
    """
    A = np.asarray(A, dtype=float)
    n, n_bar = P.shape
    if n_bar < n:
        q, _ = np.linalg.qr(P, mode="complete") if n_bar else (np.eye(n), None)
        W1 = q[:, n_bar:]
        P_ext = np.column_stack([P, W1])
    else:
        W1 = np.zeros((n, 0))
        P_ext = P
    P_inv = np.linalg.inv(P_ext)
    k = companion_rows(indices)
    e = P_inv[[ki - 1 for ki in k], :] if k else np.zeros((0, n))
    chains = []
    used = [p for p in indices if p]
    for ei, p in zip(e, used):
        row = ei
        for _ in range(p):
            chains.append(row)
            row = row @ A
    chains_arr = np.array(chains) if chains else np.zeros((0, n))
    T = np.vstack([chains_arr, W1.T]) if n_bar < n else chains_arr
    return Transformation(P_inverse=P_inv, e=e, chains=chains_arr, T=T, complement=W1)


def characteristic_coefficients(poles) -> np.ndarray:
    """[1, a_1, …, a_n] of Δ(λ) = Π (λ − λ_i) (eq. 2.51); real for a conjugate-closed list."""
    c = np.atleast_1d(np.poly(np.asarray(poles, dtype=complex)))
    return np.real_if_close(c, tol=1e6).real if np.iscomplexobj(c) else c


def companion_matrix(poles) -> np.ndarray:
    """The desired companion matrix of eq. 2.71: ones above the diagonal, last row −a_n … −a_1."""
    a = characteristic_coefficients(poles)
    n = len(a) - 1
    AD = np.diag(np.ones(n - 1), 1) if n > 1 else np.zeros((n, n))
    AD[-1, :] = -a[1:][::-1]
    return AD


def uncontrollable_part(A: np.ndarray, complement: np.ndarray) -> np.ndarray:
    """W₁ᵀ A W₁: the dynamics of the uncontrollable coordinates (§2.4.6, eq. 2.67), whose
    eigenvalues no feedback moves (empty when the system is completely controllable)."""
    A = np.asarray(A, dtype=float)
    return complement.T @ A @ complement


def uncontrollable_subspace(A: np.ndarray, B: np.ndarray, indices: tuple[int, ...]
                            ) -> tuple[np.ndarray, np.ndarray]:
    """W₁, an orthonormal basis of the complement of the controllable subspace (§2.4.6), and
    the eigenvalues of W₁ᵀ A W₁ (slowest first) — the ones no feedback moves.  Both are empty
    when the system is completely controllable."""
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    if sum(indices) >= n:
        return np.zeros((n, 0)), np.zeros(0, dtype=complex)
    P = selected_controllability_matrix(A, B, indices)
    W1 = transformation(A, P, indices).complement
    return W1, sort_eigenvalues(np.linalg.eigvals(uncontrollable_part(A, W1)))


def transformed_system(A: np.ndarray, B: np.ndarray, T: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Â = T A T⁻¹ and B̂ = T B (eq. 2.58, 2.64–2.65), T⁻¹ applied by a solve."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    TA = T @ A
    A_hat = np.linalg.solve(T.T, TA.T).T
    return A_hat, T @ B


def companion_gain(A_rows: np.ndarray, B_rows: np.ndarray, desired_rows: np.ndarray,
                   indices: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The difference A*ₘ − Âₘ and K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ) of eq. 2.74.

    Parameters
    ----------
    A_rows, B_rows : the rows k_i of Â (n̄ × n) and B̂ (n̄ × m) (eq. 2.73)
    desired_rows : the rows k_i of the desired companion matrix (n̄ × n̄)
    indices : the controllability indices; inputs with p_i = 0 get zero gain

    Returns
    -------
    difference : (rows × n̄) array
    K_hat : (m × n) array, zero outside the used inputs and the first n̄ columns

    Raises
    ------
    numpy.linalg.LinAlgError
        When B̂ₘ (the used columns of the rows k_i of B̂) is singular.
    """
    n_bar = int(sum(indices))
    m = B_rows.shape[1]
    n = A_rows.shape[1]
    used = [i for i, p in enumerate(indices) if p]
    difference = desired_rows - A_rows[:, :n_bar]
    K_used = np.linalg.solve(B_rows[:, used], difference)
    K_hat = np.zeros((m, n))
    K_hat[used, :n_bar] = K_used
    return difference, K_hat


@dataclass(frozen=True)
class CompanionDesign:
    """Every intermediate of THESIS1's construction COM … GAIN, and K = K̂ T (eq. 2.76)."""

    crate: Crate
    P: np.ndarray
    transformation: Transformation
    A_hat: np.ndarray
    B_hat: np.ndarray
    rows: tuple[int, ...]
    desired: np.ndarray
    difference: np.ndarray
    K_hat: np.ndarray
    K: np.ndarray


def _units(poles) -> list[tuple[complex, ...]]:
    """The poles as real ones and conjugate pairs (+Im first)."""
    rest = [complex(p) for p in poles]
    out: list[tuple[complex, ...]] = []
    while rest:
        p = rest.pop(0)
        if abs(p.imag) <= 1e-9 * max(1.0, abs(p)):
            out.append((complex(p.real, 0.0),))
            continue
        j = min(range(len(rest)), key=lambda k: abs(rest[k] - p.conjugate()), default=None)
        if j is None:
            raise ValueError(f"the poles are not closed under conjugation: {p} has no partner")
        q = rest.pop(j)
        out.append((p, q) if p.imag > 0 else (q, p))
    return out


def partition_poles(poles, sizes: tuple[int, ...]) -> tuple[tuple[complex, ...], ...] | None:
    """Deal the poles out to blocks of the given sizes: conjugate pairs stay together, and
    poles are dealt by modulus, round robin, so that no block gets repeated or clustered roots
    when that can be avoided (each block's companion matrix is then well conditioned).

    Returns None when no partition keeps every pair together (more odd blocks than real poles).
    """
    units = sorted(_units(poles), key=lambda u: (abs(u[0]), -u[0].real, abs(u[0].imag)))
    reals = sum(1 for u in units if len(u) == 1)
    if sum(s % 2 for s in sizes) > reals:
        return None
    free = list(sizes)
    blocks: list[list[complex]] = [[] for _ in sizes]
    turn = 0
    for k, u in enumerate(units):
        rest = units[k + 1:]
        rest_reals = sum(1 for v in rest if len(v) == 1)

        def feasible(j: int) -> bool:
            if free[j] < len(u):
                return False
            after = list(free)
            after[j] -= len(u)
            return sum(c % 2 for c in after) <= rest_reals

        def spread(j: int) -> float:
            # distance to the closest root already in block j (larger is better)
            return min((abs(u[0] - z) / max(1.0, abs(u[0])) for z in blocks[j]), default=np.inf)

        candidates = [j for j in range(len(sizes)) if feasible(j)]
        if not candidates:
            return None
        order = candidates[turn % len(candidates):] + candidates[:turn % len(candidates)]
        j = max(order, key=lambda j: (min(spread(j), 1e300), -order.index(j)))
        blocks[j] += list(u)
        free[j] -= len(u)
        turn += 1
    return tuple(tuple(b) for b in blocks)


@dataclass(frozen=True)
class DesiredForm:
    """The desired matrix A* and how the poles were given to its blocks.

    ``merged_from``: the blocks p_i asked for when two neighbouring odd ones had to be merged
    so that every complex pair stays in one block (``sizes`` are then the merged ones); empty
    when the blocks are the p_i."""

    form: str
    matrix: np.ndarray
    sizes: tuple[int, ...]
    partition: tuple[tuple[complex, ...], ...]
    merged_from: tuple[int, ...] = ()

    @property
    def merged(self) -> bool:
        """Whether blocks were merged (:attr:`merged_from`)."""
        return bool(self.merged_from)


def desired_form(poles, indices: tuple[int, ...], form: str = "companion") -> DesiredForm:
    """A* for the poles: THESIS1's single companion matrix of degree n̄ (eq. 2.71,
    ``form="companion"``), or (``form="blocks"``) block-diagonal with one companion block per
    nonzero controllability index p_i, the poles dealt out by :func:`partition_poles`.

    Both have the structure of Â outside the rows k_i (ones on the superdiagonal inside each
    chain of the crate), so K̂ = B̂ₘ⁻¹ (A*ₘ − Âₘ) of eq. 2.74 places them; the block form's
    characteristic polynomials have degree p_i instead of n̄, so their roots are far less
    sensitive to rounding.  When the pairs cannot be kept together with the blocks p_i, two
    neighbouring odd blocks are merged into one companion block (``merged_from`` keeps the
    blocks p_i asked for).
    """
    if form not in DESIRED_FORMS:
        raise ValueError(f"desired form must be one of {', '.join(DESIRED_FORMS)}, got {form!r}")
    poles = [complex(p) for p in poles]
    n_bar = len(poles)
    if form == "companion" or n_bar == 0:
        AD = companion_matrix(poles) if poles else np.zeros((0, 0))
        return DesiredForm("companion", AD, (n_bar,) if n_bar else (), (tuple(poles),))
    sizes = [p for p in indices if p]
    asked = tuple(sizes)
    partition = partition_poles(poles, tuple(sizes))
    while partition is None and len(sizes) > 1:
        # merge the first two neighbouring odd blocks (or the last two) and try again
        odd = [i for i in range(len(sizes) - 1) if sizes[i] % 2 and sizes[i + 1] % 2]
        i = odd[0] if odd else len(sizes) - 2
        sizes[i:i + 2] = [sizes[i] + sizes[i + 1]]
        partition = partition_poles(poles, tuple(sizes))
    if partition is None:                                   # pragma: no cover (one block)
        partition = (tuple(poles),)
    AD = np.zeros((n_bar, n_bar))
    k = 0
    for size, block in zip(sizes, partition):
        AD[k:k + size, k:k + size] = companion_matrix(block)
        k += size
    return DesiredForm("blocks", AD, tuple(sizes), partition,
                       asked if tuple(sizes) != asked else ())


def companion_design(A: np.ndarray, B: np.ndarray, poles, selection: str = "rows",
                     tol: float = DEFAULT_RANK_TOL, form: str = "companion",
                     crate: Crate | None = None) -> CompanionDesign:
    """K of u = K x + v by the multi-input controllable companion form, from the same functions
    the stages COM … GAIN call: :func:`crate_search` (§2.4.4),
    :func:`selected_controllability_matrix` (eq. 2.55), :func:`transformation` (eq. 2.63),
    :func:`transformed_system` (eq. 2.58), :func:`companion_rows` (eq. 2.73),
    :func:`companion_matrix` (eq. 2.71) and :func:`companion_gain` (eq. 2.74).

    ``poles`` are the n̄ poles to place (n̄ = the controllable dimension); ``form`` is the
    desired form (:func:`desired_form`); ``crate``, when the caller has made the crate search
    already, is used instead of searching again.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if crate is None:
        crate = crate_search(A, B, selection, tol)
    P = selected_controllability_matrix(A, B, crate.indices)
    tr = transformation(A, P, crate.indices)
    A_hat, B_hat = transformed_system(A, B, tr.T)
    rows = companion_rows(crate.indices)
    idx = [k - 1 for k in rows]
    poles = list(poles)
    if len(poles) != crate.rank:
        raise ValueError(f"expected {crate.rank} poles for the controllable part, got "
                         f"{len(poles)}")
    AD = desired_form(poles, crate.indices, form).matrix
    difference, K_hat = companion_gain(A_hat[idx, :], B_hat[idx, :], AD[idx, :], crate.indices)
    return CompanionDesign(crate=crate, P=P, transformation=tr, A_hat=A_hat, B_hat=B_hat,
                           rows=rows, desired=AD, difference=difference, K_hat=K_hat,
                           K=K_hat @ tr.T)
