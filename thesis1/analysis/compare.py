"""The methods side by side on one model: ``thesis1 compare`` and the app's comparison view.

For each method that applies, the model is run through the engine's stages with that method
(:func:`thesis1.stages.run` on ``model.with_values(method=…)``), so every row is what
``thesis1 run --method …`` would print: K from GAIN, the pole error from COE, and the
closed-loop response from RUN2 (THESIS1's RUN2 settings: for a rotor dt = 0.1 s, 5000 steps,
x0 = (c cos φ, 0, c sin φ, 0)).  The columns:

=================  ===========================================================================
K                  the gain of u = K x + v
‖K‖                its Frobenius norm
max pole error     the largest relative error |λ − λ_d| / |λ_d| of the placed poles (COE)
κ(V)               condition number of the unit-column eigenvector matrix of A + B K: how far
                   a relative perturbation ε of A + B K can move the poles (≈ κ(V)·ε·‖A+BK‖)
peak |u|           max over inputs and samples of |u_i(t_k)| in RUN2
gain change %      MARGINS: the smallest change of one input's gain (%) that makes the loop
                   unstable (inf: none does)
disk margin        MARGINS: the multi-loop disk margin 2 / max σ̄(S − T)
settling (s)       the latest of the states' own settling times
                   (:func:`thesis1.step_info.state_settling_times`: each state within 2 % of
                   its own peak for good, RUN2's "settled 2%"), so that no unit weighs
                   more than another (metres against m/s); each state's in
                   :attr:`Row.settling_per_state`
=================  ===========================================================================

The best (smallest) value of each numeric column (:attr:`Comparison.best`) is found among the
methods that place the poles and whose RUN2 did not overflow (a method missing them by more
than COE's 10 %, or whose response overflowed, is listed but never best).  Output feedback
(``output``, §2.2) places p = rank C poles: it is run with the p slowest of the set (conjugate
pairs kept whole), without the model's observer (u = K₀ y needs none), and listed beside the
state-feedback methods (with the observer, when the model has one).  This module only computes: the table and the JSON are :mod:`thesis1.present.compare`'s,
the command ``thesis1 compare`` is :mod:`thesis1.cli.compare`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..choices import DESIRED_FORMS
from ..findings import Finding, Stopped
from ..placement import METHODS, eigenvector_condition, gain_norm
from ..placement.output import output_rank
from ..poles import POLE_FAILURE, sort_eigenvalues
from ..stages import pole_check_finding
from ..step_info import state_settling_times

__all__ = ["Row", "Comparison", "compare", "model_refused", "COLUMNS", "LARGER_BETTER"]

#: The numeric columns: attribute → heading.
COLUMNS: Mapping[str, str] = {
    "norm_K": "‖K‖",
    "max_pole_error": "max pole error",
    "kappa_V": "κ(V)",
    "u_peak": "peak |u|",
    "settling_time": "settling (s)",
    "gain_change": "gain change %",
    "disk_margin": "disk margin",
}
#: The columns where more is better (MARGINS's: the smallest gain change that destabilises, in
#: %, and the multi-loop disk margin); the others are best when smallest.
LARGER_BETTER = frozenset({"gain_change", "disk_margin"})


def _final_state(run) -> np.ndarray | None:
    """x_∞ of RUN2: zero without a reference, −(A + B K)⁻¹ B k_r r with one."""
    resp = run["RUN2"]
    if resp.reference is None:
        return None
    ab, c = run["ABMAT"], run["COE"]
    try:
        return -np.linalg.solve(c.A_closed, ab.B @ (c.k_r @ resp.reference))
    except np.linalg.LinAlgError:
        return None


@dataclass(frozen=True)
class Row:
    """One method on one model."""

    method: str
    K: np.ndarray
    norm_K: float
    max_pole_error: float
    kappa_V: float
    u_peak: float
    settling_time: float
    #: GAIN's notes (less the method's own), COE's warnings when the check did not pass, RUN2's
    #: warnings
    notes: tuple[Finding, ...] = ()
    desired_form: str = "companion"
    #: RUN2's response overflowed (its figures are not to be trusted nor starred).
    overflowed: bool = False
    #: Each state's own settling time (s), in the order of the states.
    settling_per_state: tuple[float, ...] = ()
    #: The poles this row placed (output feedback: the p slowest of the set), when not all.
    placed_poles: tuple[complex, ...] = ()
    #: The closed loop is asymptotically stable (COE).
    stable: bool = True
    #: MARGINS: the smallest relative gain change (%) that destabilises, the disk margin.
    gain_change: float = math.nan
    disk_margin: float = math.nan
    #: The achieved closed-loop eigenvalues, COE's (:attr:`thesis1.stages.coe.Coe.achieved`).
    achieved: tuple[complex, ...] = ()

    @property
    def competes(self) -> bool:
        """Whether the row may be best of a column: it places its poles (COE's 10 %), its loop
        is stable and its RUN2 did not overflow."""
        return self.max_pole_error <= POLE_FAILURE and not self.overflowed and self.stable

    def competes_in(self, col: str) -> bool:
        """Whether the row may be best of column ``col``: of a margin column, any stable loop
        whose RUN2 did not overflow (LQR's included: it places no requested pole); of the
        others, only a row that :attr:`competes`."""
        if col in LARGER_BETTER:
            return self.stable and not self.overflowed
        return self.competes

    @property
    def label(self) -> str:
        """The method, and for THESIS1's method the desired form when it is not the default."""
        return self.method if self.desired_form == "companion" else \
            f"{self.method} ({self.desired_form})"


@dataclass(frozen=True)
class Comparison:
    """The rows of :func:`compare`, the best method of each column, and the methods skipped."""

    model: str
    pole_set: int
    poles: tuple[complex, ...]
    rows: tuple[Row, ...]
    #: label → why it was not run, a :class:`~thesis1.findings.Stopped`: the model's refusal
    #: (stage ``MODEL``: ``method-not-applicable``, ``output-splits-a-pair``,
    #: ``model-refused``) or the stage that stopped the run
    skipped: Mapping[str, Stopped] = field(default_factory=dict)

    @property
    def best(self) -> dict[str, str]:
        """Column → the row (its label: the method, and its desired form for luenberger) with
        the smallest finite value (the first of equals).

        Only methods that place the poles compete: a row whose pole error passes COE's failure
        limit (10 %) is shown but never best — its small gain buys the wrong poles; nor is a
        row whose RUN2 overflowed."""
        out = {}
        for col in COLUMNS:
            values = [(getattr(r, col), r.label) for r in self.rows
                      if _ranked(getattr(r, col), col) and r.competes_in(col)]
            if values:
                pick = max if col in LARGER_BETTER else min
                out[col] = pick(values, key=lambda v: v[0])[1]
        return out

    def is_best(self, row: Row, col: str) -> bool:
        """Whether ``row``'s value of column ``col`` equals the best (to 1e-9 relative): every
        row that ties the best, not only the method :attr:`best` names."""
        best = self.best.get(col)
        if best is None:
            return False
        ref = getattr(next(r for r in self.rows if r.label == best), col)
        v = getattr(row, col)
        if col in LARGER_BETTER:
            return _ranked(v, col) and row.competes_in(col) and v >= ref * (1 - 1e-9)
        return (math.isfinite(v) and row.competes and v <= ref * (1 + 1e-9) + 1e-300)


def _ranked(v: float, col: str) -> bool:
    """A value that can be best: finite, or +inf where more is better (no gain change
    destabilises)."""
    return math.isfinite(v) or (col in LARGER_BETTER and v == math.inf)


def _row(method: str, run, desired_form: str = "companion") -> Row:
    g, c, resp = run["GAIN"], run["COE"], run["RUN2"]
    K = np.asarray(g.K, dtype=float)
    notes = [n for n in g.notes
             if n.code != "placement-method"]              # the row's method says it
    if c.status != "ok":                                   # COE's own warning has the figure
        notes += list(c.warnings) or [pole_check_finding("COE", c)]
    notes += list(resp.warnings)
    u_peak = float(np.max(resp.u_peak)) if resp.u_peak is not None and len(resp.u_peak) \
        else math.nan
    overflowed = resp.trajectory.overflow_at is not None
    n = run.system.n
    if overflowed:
        u_peak, settle = math.inf, math.inf
        per_state = (math.inf,) * n
    else:
        per_state = tuple(float(v) for v in state_settling_times(resp.t, resp.x,
                                                                  _final_state(run)))
        settle = max(per_state) if per_state else math.inf
    placed = tuple(run.poles) if method == "output" else ()
    gain_change, disk = _margins_of(run)
    return Row(method=method, K=K, norm_K=gain_norm(K),
               max_pole_error=math.nan if c.chosen else c.max_pole_error,
               gain_change=gain_change, disk_margin=disk,
               kappa_V=eigenvector_condition(c.A_closed), u_peak=u_peak,
               settling_time=settle, notes=tuple(notes), desired_form=desired_form,
               overflowed=overflowed, settling_per_state=per_state, placed_poles=placed,
               achieved=tuple(complex(z) for z in c.achieved),
               stable=c.closed_loop_stability is None or c.closed_loop_stability.asymptotic)


def _margins_of(run) -> tuple[float, float]:
    """MARGINS's smallest destabilising gain change (%, inf when none) and multi-loop disk
    margin (nan when MARGINS did not run or the loop is unstable)."""
    if "MARGINS" not in run or not run["MARGINS"].state_feedback.stable:
        return math.nan, math.nan
    s = run["MARGINS"].state_feedback
    changes = [lm.gain_change for lm in s.loop_at_a_time if lm.gain_change is not None]
    disk = s.multiloop_disk_margin
    return (100.0 * min(changes) if changes else math.inf,
            math.nan if disk is None else float(disk))


def _slowest(poles, p: int) -> tuple[complex, ...] | None:
    """The p slowest poles (smallest |Re|, then |λ|), conjugate pairs whole; None when p
    poles closed under conjugation cannot be chosen so."""

    rest = list(sort_eigenvalues(np.asarray(poles, dtype=complex)))
    out: list[complex] = []
    while rest and len(out) < p:
        z = rest.pop(0)
        if abs(z.imag) > 1e-12 * max(1.0, abs(z)):
            j = min(range(len(rest)), key=lambda k: abs(rest[k] - z.conjugate()))
            pair = [z, rest.pop(j)]
            if len(out) + 2 > p:
                continue
            out += pair
        else:
            out.append(z)
    return tuple(out) if len(out) == p else None


def model_refused(e) -> Stopped:
    """A :class:`~thesis1.model.ModelError` (a variant of the model that the models file's
    checks refuse) as the skip it is: stage ``MODEL``, code ``model-refused``, the ``field``
    and the check's own line as ``reason`` (bad input is worded where it is found, as a
    library's refusal is in ``placement-failed``)."""
    return Stopped("MODEL", "model-refused", {"field": e.field, "reason": e.message})


def compare(model, pole_set: int = 1, methods: Sequence[str] = METHODS,
            desired_forms: Sequence[str] = DESIRED_FORMS) -> Comparison:
    """Every method that applies, run through the engine's stages on ``model``.

    Parameters
    ----------
    model : thesis1.model.Model
    pole_set : int, 1-based
    methods : the methods to try (default all, in :data:`METHODS` order)
    desired_forms : the desired forms THESIS1's method (luenberger) is run with — both by
        default: the single companion matrix of eq. 2.71 and one block per index

    Returns
    -------
    Comparison
        ``rows`` for the methods that placed the poles; ``skipped`` method → why not, a
        :class:`~thesis1.findings.Stopped` (ackermann for m > 1, modal for a defective A, a
        stage that stopped the run).

    Raises
    ------
    ValueError
        ``pole_set`` out of range (the message names the model).
    """
    from ..model.schema import format_pole, method_not_applicable
    from ..model import ModelError
    from ..stages import run

    if not 1 <= pole_set <= len(model.pole_sets):
        raise ValueError(f"model {model.name!r} has {len(model.pole_sets)} pole set(s), not "
                         f"{pole_set}")
    rows: list[Row] = []
    skipped: dict[str, Stopped] = {}
    poles_asked = tuple(complex(z) for z in model.pole_sets[pole_set - 1])
    for method in methods:
        if method_not_applicable(method, model.m, poles_asked) is not None:
            # the models file's own check (its words: thesis1.model.method_not_applicable)
            skipped[method] = Stopped("MODEL", "method-not-applicable",
                                      {"method": method, "m": model.m, "poles": poles_asked})
            continue
        forms = desired_forms if method == "luenberger" else ("companion",)
        for form in forms:
            label = method if form == "companion" else f"{method} ({form})"
            poles = None
            if method == "output" and model.C is not None:   # p = rank C of the set (§2.2)
                p = output_rank(model.C)
                poles = _slowest(model.pole_sets[pole_set - 1], p)
                if poles is None:
                    skipped[label] = Stopped("MODEL", "output-splits-a-pair",
                                             {"p": p, "poles": poles_asked})
                    continue
            try:
                variant = model.with_values(method=method, desired_form=form) if poles is None \
                    else model.with_values(method=method, desired_form=form,
                                           poles=[format_pole(z) for z in poles],
                                           observer_poles=None, observer=None)
            except ModelError as e:
                skipped[label] = model_refused(e)
                continue
            result = run(variant, 1 if poles is not None else pole_set)
            if result.error is not None:
                skipped[label] = result.error
                continue
            rows.append(_row(method, result, form))
    return Comparison(model=model.name, pole_set=pole_set,
                      poles=tuple(model.pole_sets[pole_set - 1]), rows=tuple(rows),
                      skipped=skipped)
