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
from ..model import Model, ModelError, did_you_mean
from ..model.schema import CHECKS, FIELD, INTER_PARAMETERS, MAGNITUDE_LIMIT
from ..poles import sort_order
from ..system import System

__all__ = ["Sweep", "sweep", "sweep_values", "resolve_parameter", "require_rotor",
           "PARAMETERS", "MAX_STEPS", "NOT_A_ROTOR"]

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
        with np.errstate(all="ignore"):
            mag = np.abs(self.eigenvalues)
            return np.where(mag > 0, -self.eigenvalues.real / np.where(mag > 0, mag, 1.0),
                            np.nan)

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


def sweep_values(start: float, stop: float, steps: int, log: bool = False) -> np.ndarray:
    """``steps`` values from ``start`` to ``stop``, evenly or (``log``) geometrically spaced.

    Raises
    ------
    ValueError
        The message starts with the option at fault (``"--steps: …"``) when there is one.
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 2:
        raise ValueError(f"--steps: expected a whole number of at least 2, got {steps!r}")
    if steps > MAX_STEPS:
        raise ValueError(f"--steps: at most {MAX_STEPS}, got {steps}")
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise ValueError("--from and --to must be finite")
    if start == stop:
        raise ValueError(f"--from and --to are equal ({start:g}): nothing to sweep")
    if log:
        if start <= 0 or stop <= 0:
            raise ValueError(f"--log needs positive --from and --to, got {start:g} and "
                             f"{stop:g}")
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
