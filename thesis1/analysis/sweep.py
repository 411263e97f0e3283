"""Bearing sweeps: the open-loop eigenvalues of a rotor against one INTER parameter 1–8.

The thesis's Models I–IV differ only in geometry (Table 4.1.1); the design question behind
them is how the modes move with clearance, eccentricity or viscosity.  :func:`sweep` changes
one parameter of a rotor model through a list of values — each edit validated as a models
file would be (:meth:`thesis1.models.Model.with_values`) — and runs the engine's ABMAT and
EIGEN on each: the eigenvalues of A (eq. 4.2) and their damping ratios ζ = −Re λ / |λ|.

Eigenvalues are tracked from one value to the next (each matched to the nearest of the
previous step), so column i of :attr:`Sweep.eigenvalues` is one branch of the root locus.

``thesis1 sweep FILE --model NAME --param clearance --from 5e-5 --to 1e-3 --steps 200 --log``
prints a table, a plotext figure (Re λ against the parameter, and the s-plane track) or the
JSON; Ctrl-C stops the sweep and keeps what was computed.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from ..models import INTER_PARAMETERS, Model, ModelError, did_you_mean

__all__ = ["Sweep", "sweep", "sweep_values", "resolve_parameter", "sweep_table",
           "sweep_figure", "sweep_command", "PARAMETERS", "PROGRESS_THRESHOLD"]

#: The parameters a sweep can change: INTER 1–8 (name → (number, Fortran label, unit)).
PARAMETERS = {name: (number, label, unit) for number, name, label, unit in INTER_PARAMETERS}

#: Sweeps of at least this many values show a progress bar (when stderr is a terminal).
PROGRESS_THRESHOLD = 50

#: The largest --steps accepted.
MAX_STEPS = 100_000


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
        return len(self.values)

    def to_json(self) -> dict[str, Any]:
        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        return {"model": self.model, "param": self.param, "unit": self.unit,
                "requested": self.requested, "completed": self.completed,
                "interrupted": self.interrupted, "values": self.values.tolist(),
                "eigenvalues": [[[float(z.real), float(z.imag)] for z in row]
                                for row in self.eigenvalues],
                "zeta": [[num(v) for v in row] for row in self.zeta]}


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
    """``steps`` values from ``start`` to ``stop``, evenly or (``log``) geometrically spaced."""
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


def _track(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """``current`` reordered so that entry i is the eigenvalue nearest branch i of
    ``previous`` (a one-to-one assignment)."""
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(previous[:, None] - current[None, :])
    rows, cols = linear_sum_assignment(cost)
    out = np.empty_like(current)
    out[rows] = current[cols]
    return out


def sweep(model: Model, param: str, values: Sequence[float],
          progress: Callable[[int, int], None] | None = None) -> Sweep:
    """The open-loop eigenvalues of ``model`` with INTER parameter ``param`` set to each value.

    Parameters
    ----------
    model : a rotor model (INTER parameters 1–8)
    param : the parameter name, or its INTER number 1–8
    values : the values, in the order to compute them
    progress : called as ``progress(done, total)`` after each value

    Returns
    -------
    Sweep
        A KeyboardInterrupt (Ctrl-C) during the sweep stops it: the Sweep returned holds the
        values computed so far, with ``interrupted=True``.

    Raises
    ------
    ValueError
        A general (A, B) model, an unknown parameter.
    thesis1.models.ModelError
        A value the parameter cannot take (e.g. eccentricity ≥ 1, clearance ≤ 0), naming the
        model and the field.
    """
    from ..stages import Context, eigen, system_of

    if not model.is_rotor:
        raise ValueError(f"model {model.name!r} is a general (A, B) system: a sweep changes "
                         f"a rotor's INTER parameters 1–8")
    name = resolve_parameter(param)
    values = np.asarray(values, dtype=float).reshape(-1)
    done_values: list[float] = []
    rows: list[np.ndarray] = []
    interrupted = False
    try:
        for k, v in enumerate(values):
            variant = model.with_values(**{name: float(v)})
            ctx = Context(model=variant, system=system_of(variant), poles=())
            lam = eigen(ctx).eigenvalues
            if rows:
                lam = _track(rows[-1], lam)
            rows.append(np.asarray(lam, dtype=complex))
            done_values.append(float(v))
            if progress is not None:
                progress(k + 1, len(values))
    except KeyboardInterrupt:
        interrupted = True
    n = model.n
    unit = model.rotor.angle_unit if name == "attitude_angle" else PARAMETERS[name][2]
    return Sweep(model=model.name, param=name, unit=unit,
                 values=np.array(done_values),
                 eigenvalues=np.array(rows, dtype=complex).reshape(len(rows), n),
                 requested=len(values), interrupted=interrupted)


# ---------------------------------------------------------------------------------------------
# Presenters
# ---------------------------------------------------------------------------------------------

def sweep_table(result: Sweep) -> str:
    """One line per value: the parameter, then Re, Im and ζ of each branch."""
    n = result.eigenvalues.shape[1] if result.eigenvalues.ndim == 2 else 0
    unit = f" ({result.unit})" if result.unit not in ("-", "") else ""
    head = [f"Model {result.model}: open-loop eigenvalues against {result.param}{unit}"]
    cols = [f"{result.param:>14}"] + [f"{'Re λ' + str(i + 1):>13}{'Im λ' + str(i + 1):>13}"
                                      f"{'ζ' + str(i + 1):>9}" for i in range(n)]
    head.append(" ".join(cols))
    zeta = result.zeta
    for v, lam, z in zip(result.values, result.eigenvalues, zeta):
        cells = [f"{v:>14.6g}"] + [f"{x.real:>13.6f}{x.imag:>13.6f}{zz:>9.5f}"
                                   for x, zz in zip(lam, z)]
        head.append(" ".join(cells))
    if result.interrupted:
        head.append(f"(interrupted: {result.completed} of {result.requested} values computed)")
    return "\n".join(head) + "\n"


def sweep_figure(result: Sweep, width: int = 100, height: int = 36, log: bool = False) -> str:
    """Two plotext panels as text: Re λ against the parameter, and the s-plane track.

    Long sweeps are drawn from at most 4 × ``width`` evenly spaced values (the table and the
    JSON keep them all)."""
    import plotext as plt

    from ..present.plots import _PLOTEXT_FAILURES, COLORS, _not_drawn

    stride = max(1, -(-result.completed // (4 * width)))
    values = result.values[::stride]
    lam = result.eigenvalues[::stride]
    x = [float(v) for v in values]
    n = lam.shape[1] if len(values) else 0
    try:
        plt.main()                    # the master figure: clf() clears only the active subplot
        plt.clf()
        plt.theme("clear")
        plt.limitsize(False)
        plt.plotsize(width, height)
        plt.subplots(2, 1)
        plt.subplot(1, 1)
        plt.theme("clear")
        for i in range(n):
            plt.plot(x, [float(z.real) for z in lam[:, i]], label=f"λ{i + 1}",
                     color=COLORS[i % len(COLORS)], marker="braille")
        if log:
            plt.xscale("log")
        plt.title(f"Model {result.model}: Re λ against {result.param}")
        plt.xlabel(f"{result.param} ({result.unit})")
        plt.ylabel("Re λ (1/s)")
        plt.subplot(2, 1)
        plt.theme("clear")
        for i in range(n):
            plt.plot([float(z.real) for z in lam[:, i]], [float(z.imag) for z in lam[:, i]],
                     label=f"λ{i + 1}", color=COLORS[i % len(COLORS)], marker="braille")
        plt.title("s-plane track")
        plt.xlabel("Re λ (1/s)")
        plt.ylabel("Im λ (rad/s)")
        text = plt.build()
    except _PLOTEXT_FAILURES as e:
        return _not_drawn(e)
    finally:
        plt.main()
        plt.clf()
    return plt.uncolorize(text) if hasattr(plt, "uncolorize") else text


class _ProgressBar:
    """A one-line progress bar on stderr, redrawn in place."""

    def __init__(self, stream, width: int = 40):
        self.stream = stream
        self.width = width

    def __call__(self, done: int, total: int) -> None:
        filled = int(self.width * done / total)
        self.stream.write(f"\rsweep [{'#' * filled}{'.' * (self.width - filled)}] "
                          f"{done}/{total}")
        if done == total:
            self.stream.write("\n")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


def sweep_command(model: Model, args) -> int:
    """``thesis1 sweep``: args.param, args.start, args.stop, args.steps, args.log, args.format.

    Exit 0; bad input → one line on stderr (file, model, the option and what is wrong), exit 2;
    Ctrl-C → what was computed is printed, exit 130.
    """
    from ..report import dumps

    source = getattr(args, "file", None)

    def fail(field: str | None, message: str) -> int:
        print(f"thesis1: {ModelError(message, path=source, model=model.name, field=field)}",
              file=sys.stderr)
        return 2

    if not model.is_rotor:
        return fail("--model", "is a general (A, B) system: a sweep changes a rotor's INTER "
                               "parameters 1–8")
    try:
        name = resolve_parameter(args.param)
    except ValueError as e:
        return fail("--param", str(e))
    try:
        values = sweep_values(args.start, args.stop, args.steps, bool(args.log))
    except ValueError as e:
        option, _, rest = str(e).partition(": ")
        return fail(option if rest else None, rest or str(e))
    for option, value in (("--from", args.start), ("--to", args.stop)):
        try:
            model.with_values(**{name: float(value)})
        except ModelError as e:
            return fail(f"{option} {value:g}", f"{name} {e.message}")
    show_progress = len(values) >= PROGRESS_THRESHOLD and sys.stderr.isatty()
    bar = _ProgressBar(sys.stderr) if show_progress else None
    try:
        result = sweep(model, name, values, progress=bar)
    except ModelError as e:           # a value inside the range the model refuses
        return fail(e.field, e.message)
    if result.interrupted:
        if bar is not None:
            bar.close()
        print(f"thesis1: sweep interrupted: {result.completed} of {result.requested} values "
              f"computed", file=sys.stderr)
    if getattr(args, "format", "text") == "json":
        text = dumps({"source": source, "sweep": result.to_json()})
    else:
        text = sweep_table(result)
        if result.completed >= 2:
            text += "\n" + sweep_figure(result, log=bool(args.log)) + "\n"
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        pass
    return 130 if result.interrupted else 0
