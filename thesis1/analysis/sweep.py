"""Bearing sweeps: the open-loop eigenvalues of a rotor against one INTER parameter 1–8.

The thesis's Models I–IV differ only in geometry (Table 4.1.1); the design question behind
them is how the modes move with clearance, eccentricity or viscosity.  :func:`sweep` changes
one parameter of a rotor model through a list of values and returns the eigenvalues of A
(eq. 4.2) at each, with their damping ratios ζ = −Re λ / |λ|.  It only computes: the text
table, the figure and the JSON are :mod:`thesis1.present.sweep`'s, the command
``thesis1 sweep`` is :mod:`thesis1.cli.sweep`'s.

All the values are computed at once: the damping coefficients of eq. 3.2 (or 3.5) rotated by
eq. 3.12 and the state matrices of eq. 4.2 for every value in one stacked (N, 4, 4) array
(:func:`thesis1.bearing.stacked_state_matrices`), validated as a models file would be (the
same :class:`~thesis1.model.ModelError` as :meth:`~thesis1.model.Model.with_values` for
the first bad value), then their eigenvalues with ``numpy.linalg.eigvals`` chunk by chunk, so
that Ctrl-C keeps the finished chunks and the progress callback fires after each.

Eigenvalues are tracked from one value to the next (each matched to the previous value's as
the one-to-one assignment of least total distance, over all n! pairings), so column i of
:attr:`Sweep.eigenvalues` is one branch of the root locus; the first value's are in THESIS1's
order (slowest first, +Im first).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import permutations
from typing import Callable, Sequence

import numpy as np

from ..bearing import stacked_state_matrices
from ..findings import Finding, Stopped
from ..model import Model, ModelError, did_you_mean
from ..model.schema import CHECKS, FIELD, INTER_PARAMETERS, MAGNITUDE_LIMIT
from ..poles import damping_ratio, sort_order
from ..system import System

__all__ = ["Sweep", "sweep", "sweep_values", "SweepRangeError", "resolve_parameter", "require_rotor",
           "PARAMETERS", "MAX_STEPS", "NOT_A_ROTOR", "ClosedLoopSweep", "closed_loop_sweep",
           "nominal_gain", "NoNominalGain"]

#: The parameters a sweep can change: INTER 1–8 (name → (number, Fortran label, unit)).
PARAMETERS = {name: (number, label, unit) for number, name, label, unit in INTER_PARAMETERS}

#: The largest --steps accepted.
MAX_STEPS = 100_000

#: Why a general (A, B) model cannot be swept.
NOT_A_ROTOR = "is a general (A, B) system: a sweep changes a rotor's INTER parameters 1–8"

#: At most this many values per chunk of eigenvalues (and at least 100 chunks when there are
#: that many values, so that a progress bar moves).
CHUNK = 2048


@dataclass(frozen=True)
class Sweep:
    """The open-loop eigenvalues of a model at each value of one parameter.

    Attributes
    ----------
    model : the name of the model swept
    param : the INTER parameter name (e.g. "clearance")
    unit : its unit
    values : (k,) the parameter values computed (k ≤ requested when interrupted)
    eigenvalues : (k, n) complex; column i follows one branch
    requested : how many values were asked for
    interrupted : True when Ctrl-C stopped the sweep
    """

    model: str
    param: str
    unit: str
    values: np.ndarray
    eigenvalues: np.ndarray
    requested: int
    interrupted: bool = False

    @property
    def zeta(self) -> np.ndarray:
        """(k, n) damping ratios ζ = −Re λ / |λ| (nan for λ = 0)."""
        return damping_ratio(self.eigenvalues)

    @property
    def completed(self) -> int:
        """How many values were computed."""
        return len(self.values)


def resolve_parameter(param: str | int) -> str:
    """The INTER parameter named (or numbered 1–8) by ``param``; ValueError with the near name."""
    text = str(param).strip()
    if text.isdigit() and 1 <= int(text) <= len(INTER_PARAMETERS):
        return INTER_PARAMETERS[int(text) - 1][1]
    if text in PARAMETERS:
        return text
    names = list(PARAMETERS)
    hint = did_you_mean(text.lower().replace("-", "_").replace(" ", "_"), names, cutoff=0.5)
    raise ValueError(f"unknown parameter {text!r}{hint}; INTER parameters 1–8: "
                     f"{', '.join(names)}")


class SweepRangeError(ValueError):
    """:func:`sweep_values` refuses its arguments: the argument at fault (``field``: "steps",
    "range" for start and stop together, or "log"), a stable ``code`` and its figures
    (``values``).  The caller words it in its own vocabulary (the CLI's flags)."""

    def __init__(self, field: str, code: str, **values) -> None:
        super().__init__(code)
        self.field, self.code, self.values = field, code, values


def sweep_values(start: float, stop: float, steps: int, log: bool = False) -> np.ndarray:
    """``steps`` values from ``start`` to ``stop``, evenly or (``log``) geometrically spaced.

    Raises
    ------
    SweepRangeError
        ``steps`` not a whole number ≥ 2 (code ``too-few-steps``) or above :data:`MAX_STEPS`
        (``too-many-steps``); ``start``/``stop`` not finite (``not-finite``) or equal
        (``empty-range``); ``log`` with a bound ≤ 0 (``log-not-positive``).
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 2:
        raise SweepRangeError("steps", "too-few-steps", steps=steps)
    if steps > MAX_STEPS:
        raise SweepRangeError("steps", "too-many-steps", steps=steps, limit=MAX_STEPS)
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise SweepRangeError("range", "not-finite", start=start, stop=stop)
    if start == stop:
        raise SweepRangeError("range", "empty-range", start=start, stop=stop)
    if log:
        if start <= 0 or stop <= 0:
            raise SweepRangeError("log", "log-not-positive", start=start, stop=stop)
        return np.geomspace(start, stop, steps)
    return np.linspace(start, stop, steps)


def require_rotor(model: Model) -> None:
    """Raise :class:`ModelError` (:data:`NOT_A_ROTOR`, naming the model) unless ``model`` is a
    rotor: a sweep needs one."""
    if not model.is_rotor:
        raise ModelError(NOT_A_ROTOR, model=model.name)


def _suspects(name: str, values: np.ndarray, A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """(N,) bool: the values that may break a rule of the models file — every value that does
    is among them.  The rules are those :func:`thesis1.model.build_model` applies to a
    rotor field: a finite number at most MAGNITUDE_LIMIT in magnitude, in the field's range of
    the schema (:data:`thesis1.model.schema.CHECKS`: land length, radius, clearance, mass and
    viscosity positive, the spring stiffness not negative, ε in [0, 1)), and A and B of
    eq. 4.2 finite and within MAGNITUDE_LIMIT."""
    with np.errstate(invalid="ignore"):
        bad = ~(np.abs(values) <= MAGNITUDE_LIMIT)               # also inf and nan
        check = FIELD[name].check
        if check is not None:
            test = np.frompyfunc(CHECKS[check][0], 1, 1)        # the schema's own test
            bad |= ~test(values).astype(bool)
        for M in (A, B):
            flat = M.reshape(len(M), -1)
            bad |= ~(np.max(np.abs(flat), axis=1) <= MAGNITUDE_LIMIT)   # also inf and nan
    return bad


def _validate(model: Model, name: str, values: np.ndarray, A: np.ndarray,
              B: np.ndarray) -> None:
    """Raise the :class:`ModelError` of ``model.with_values(name=v)`` for the first value v
    that a models file would refuse.  The suspects (:func:`_suspects`) and both ends of the
    range are validated one by one, so the error is the file's own, word for word."""
    suspects = np.flatnonzero(_suspects(name, values, A, B))
    for i in sorted({0, len(values) - 1, *suspects.tolist()}):
        model.with_values(**{name: float(values[i])})


def _chunk_size(total: int) -> int:
    """Values per chunk: at most :data:`CHUNK`, about 100 chunks (one value each up to 100)."""
    return max(1, min(CHUNK, -(-total // 100)))


def _sorted_rows(lam: np.ndarray) -> np.ndarray:
    """Each row of ``lam`` (k, n) in THESIS1's order (:func:`thesis1.poles.sort_eigenvalues`:
    slowest first, each pair +Im first), all rows at once."""
    order = sort_order(lam, axis=-1)
    return np.take_along_axis(lam, order, axis=-1)


class _Tracker:
    """The branch order of the eigenvalues from one value to the next.

    Each value's eigenvalues are first put in THESIS1's order (so the same matrix always gives
    the same row, whatever LAPACK returned).  Between consecutive values, the pairing with the
    least total distance Σ_i |λ_i(k) − λ_σ(i)(k+1)| is chosen among all n! permutations σ (for
    the rotor's n = 4, 24) — the one-to-one assignment of least total cost, as a linear-
    assignment solver finds it; the orders are then composed along the sweep by a prefix scan
    over the permutations' composition table, all in numpy.

    On an exact tie — two real eigenvalues that meet and leave as a conjugate pair are equally
    far from both of its members — the first permutation in lexicographic order is taken: the
    branch of the slower real eigenvalue goes on with +Im (and, where a pair becomes two real
    eigenvalues, the +Im branch becomes the slower one), however fine the steps.
    """

    def __init__(self, n: int):
        self.perms = np.array(list(permutations(range(n))), dtype=np.intp)      # (P, n)
        index = {tuple(p): j for j, p in enumerate(self.perms.tolist())}
        # compose[a, b] = the permutation i ↦ perms[a][perms[b][i]] ("b, then a")
        self.compose = np.array([[index[tuple(pa[pb])] for pb in self.perms]
                                 for pa in self.perms], dtype=np.intp)
        self.last: np.ndarray | None = None          # the last row, in branch order

    def __call__(self, lam: np.ndarray) -> np.ndarray:
        """``lam`` (k, n), each row as LAPACK returned it → in branch order."""
        lam = _sorted_rows(np.asarray(lam, dtype=complex))
        if not len(lam):
            return lam
        if self.last is None:
            self.last = lam[0]
            return np.concatenate([lam[:1], self(lam[1:])])
        seq = np.concatenate([self.last[None, :], lam])                     # (k+1, n)
        n = lam.shape[1]
        # cost[j, p] = Σ_a |seq[j, a] − seq[j+1, perms[p, a]]|
        dist = np.abs(seq[:-1, :, None] - seq[1:, None, :])                 # (k, n, n)
        cost = dist[:, np.arange(n), self.perms].sum(axis=2)                # (k, P)
        step = np.argmin(cost, axis=1)                                      # (k,)
        # order[j] = step[j] ∘ step[j−1] ∘ … ∘ step[0]  (Hillis–Steele prefix scan)
        order = step
        d = 1
        while d < len(order):
            order = order.copy()
            order[d:] = self.compose[order[d:], order[:-d]]
            d *= 2
        out = np.take_along_axis(lam, self.perms[order], axis=1)
        self.last = out[-1]
        return out


def sweep(model: Model, param: str | int, values: Sequence[float],
          progress: Callable[[int, int], None] | None = None) -> Sweep:
    """The open-loop eigenvalues of ``model`` with INTER parameter ``param`` set to each value.

    Parameters
    ----------
    model : thesis1.model.Model
        A rotor model (INTER parameters 1–8).
    param : str or int
        The parameter name, or its INTER number 1–8.
    values : sequence of float
        The values, in the order to compute them.
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk of values (one value per chunk
        up to 100 values, then about 100 chunks).

    Returns
    -------
    Sweep
        A KeyboardInterrupt (Ctrl-C) during the sweep stops it: the Sweep returned holds the
        chunks finished so far, with ``interrupted=True``.

    Raises
    ------
    thesis1.model.ModelError
        A general (A, B) model (:data:`NOT_A_ROTOR`); a value the parameter cannot take
        (e.g. eccentricity ≥ 1, clearance ≤ 0) — the error of
        :meth:`~thesis1.model.Model.with_values` for the first such value, naming the model
        and the field.  Nothing is computed then.
    ValueError
        An unknown parameter.
    """
    require_rotor(model)
    name = resolve_parameter(param)
    values = np.asarray(values, dtype=float).reshape(-1)
    system = model.system if model.system is not None else System.from_model(model)
    n = system.n
    with np.errstate(all="ignore"):
        A, _B = stacked_state_matrices(model.rotor, **{name: values})
    if len(values):
        _validate(model, name, values, A, _B)
    track = _Tracker(n)
    rows: list[np.ndarray] = []
    interrupted = False
    try:
        size = _chunk_size(len(values))
        for start in range(0, len(values), size):
            lam = track(np.linalg.eigvals(A[start:start + size]))
            rows.append(lam)
            if progress is not None:
                progress(start + len(lam), len(values))
    except KeyboardInterrupt:
        interrupted = True
    eigenvalues = np.concatenate(rows) if rows else np.empty((0, n), dtype=complex)
    unit = model.rotor.angle_unit if name == "attitude_angle" else PARAMETERS[name][2]
    return Sweep(model=model.name, param=name, unit=unit,
                 values=values[:len(eigenvalues)].copy(), eigenvalues=eigenvalues,
                 requested=len(values), interrupted=interrupted)


# ---------------------------------------------------------------------------------------------
# The nominal K against drift: the closed-loop sweep
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ClosedLoopSweep:
    """The gain designed at the model's own values, held fixed while one parameter drifts.

    Attributes
    ----------
    open_loop : the :class:`Sweep` of the open-loop eigenvalues of A(p)
    gain : (m, n) K of f = K x in the physical states (N per m and per m/s; for a model in
        non-dimensional states, GAIN's K_physical), designed at the model's own values
    method, pole_set : how K was designed (the model's method, which pole set)
    nominal : the model's own value of the parameter
    eigenvalues : (k, n) complex, the eigenvalues of A(p) + B(p) K at each value, tracked
    stable : (k,) bool, every eigenvalue with Re < 0
    stable_range : (lo, hi), the stretch of stable values around the nominal one (or, when
        the nominal value is outside the sweep or unstable, the first stable stretch), with
        each end refined by bisection between grid points; None when no value is stable
    first_unstable : (below, above), the first unstable value found by bisection beyond each
        end of ``stable_range`` (None where the loop is stable to the end of the sweep)
    design_error : why the design of K at the nominal point failed (COE's finding, or the
        Stopped of a run that stopped in COE), else None
    """

    open_loop: Sweep
    gain: np.ndarray
    method: str
    pole_set: int
    nominal: float
    eigenvalues: np.ndarray
    stable: np.ndarray
    stable_range: tuple[float, float] | None
    first_unstable: tuple[float | None, float | None]
    design_error: Finding | Stopped | None = None

    @property
    def values(self) -> np.ndarray:
        return self.open_loop.values

    @property
    def zeta(self) -> np.ndarray:
        """(k, n) damping ratios of the closed-loop eigenvalues (nan for λ = 0)."""
        return damping_ratio(self.eigenvalues)


class NoNominalGain(Exception):
    """The pipeline stopped before GAIN at the model's own values: no K to hold.  ``stopped``
    says where and why (a :class:`~thesis1.findings.Stopped`), ``model`` names the model; the
    caller words it (bad input for ``thesis1 sweep --closed-loop``)."""

    def __init__(self, stopped: Stopped | None, model: str) -> None:
        super().__init__(model)
        self.stopped, self.model = stopped, model


def nominal_gain(model: Model, pole_set: int = 1) -> tuple[np.ndarray, Finding | Stopped | None]:
    """K of f = K x in the physical states, designed by the model's own method at its own
    values (the pipeline up to COE), and why the design failed (else None): COE's first
    warning (or its ``closed-loop-check``) when its check failed, the Stopped of a run that
    stopped in COE.

    Raises :class:`NoNominalGain` when the run stopped before GAIN.
    """
    from ..stages import pole_check_finding, run

    r = run(model, pole_set, until="COE")
    if "GAIN" not in r:
        raise NoNominalGain(r.error, model.name)
    g = r["GAIN"]
    K = g.K_physical if getattr(g, "K_physical", None) is not None else g.K
    coe = r.context.results.get("COE")
    failed: Finding | Stopped | None = None
    if coe is None:
        failed = r.error
    elif not coe.ok:
        failed = (tuple(coe.warnings) or (pole_check_finding("COE", coe),))[0]
    return np.array(K, dtype=float), failed


def _stable(lam: np.ndarray) -> np.ndarray:
    return np.all(lam.real < 0, axis=-1)


def closed_loop_sweep(model: Model, param: str | int, values: Sequence[float],
                      pole_set: int = 1, progress: Callable[[int, int], None] | None = None,
                      bisections: int = 60) -> ClosedLoopSweep:
    """The eigenvalues of A(p) + B(p) K, K designed at the model's own values (eq. 2.69's
    u = K x + v with v = 0), for each value p of INTER parameter ``param``.

    The open loop is :func:`sweep`'s; K is held in physical units (f = K x, N per m and per
    m/s) so that it is the same controller whatever the parameter does to the states' scale
    (B(p) = 1/M changes with the mass).  Where the loop changes from stable to unstable between
    two grid values, the boundary is bisected (``bisections`` halvings at most, down to
    1e-12 relative): :attr:`ClosedLoopSweep.first_unstable` is the first unstable value found.

    Raises the same errors as :func:`sweep`.
    """
    open_loop = sweep(model, param, values, progress=progress)
    name = open_loop.param
    K, failed = nominal_gain(model, pole_set)
    vals = open_loop.values
    n = K.shape[1]

    def closed(v: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            A, B = stacked_state_matrices(model.rotor, **{name: np.asarray(v, dtype=float)})
            return np.linalg.eigvals(A + B @ K)

    track = _Tracker(n)
    lam = track(closed(vals)) if len(vals) else np.empty((0, n), dtype=complex)
    stable = _stable(lam)
    nominal = float(getattr(model.rotor, name))

    def boundary(good: float, bad: float) -> tuple[float, float]:
        """Bisect between a stable and an unstable value: the first unstable value found."""
        for _ in range(bisections):
            if abs(bad - good) <= 1e-12 * max(abs(bad), abs(good)):
                break
            mid = 0.5 * (good + bad)
            if _stable(closed(np.array([mid])))[0]:
                good = mid
            else:
                bad = mid
        return bad, good           # the first unstable value, the last stable one

    stable_range = None
    first = (None, None)
    if stable.any():
        order = np.argsort(vals, kind="stable")
        sv, ss = vals[order], stable[order]
        inside = sv[0] <= nominal <= sv[-1]
        if inside:
            k = int(np.searchsorted(sv, nominal))
            k = min(k, len(sv) - 1)
            if not ss[k] and k > 0 and ss[k - 1]:
                k -= 1
        if not inside or not ss[k]:
            k = int(np.flatnonzero(ss)[0])
        lo = hi = k
        while lo > 0 and ss[lo - 1]:
            lo -= 1
        while hi < len(sv) - 1 and ss[hi + 1]:
            hi += 1
        low, high = float(sv[lo]), float(sv[hi])
        below = above = None
        if lo > 0:
            below, low = boundary(float(sv[lo]), float(sv[lo - 1]))
        if hi < len(sv) - 1:
            above, high = boundary(float(sv[hi]), float(sv[hi + 1]))
        stable_range = (low, high)
        first = (below, above)
    return ClosedLoopSweep(open_loop=open_loop, gain=K, method=model.method, pole_set=pole_set,
                           nominal=nominal, eigenvalues=lam, stable=stable,
                           stable_range=stable_range, first_unstable=first,
                           design_error=failed)
