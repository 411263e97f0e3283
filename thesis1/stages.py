"""THESIS1's stages, in its order: ABMAT, EIGEN, RUN1, COM, TMAT, ATRA, SEIG, DEIG, GAIN, COE, RUN2.

Each stage is a pure function named after its Fortran subroutine.  It takes the immutable
:class:`Context` (the model, the desired poles and the results of the stages before it) and
returns a frozen result holding its named matrices; :meth:`sections` lists them under the
Fortran's own headings for the presenters (text report, app), :meth:`to_json` as plain data.

>>> from thesis1 import load_models, run
>>> model = load_models("data/models.toml")[2]          # Model III
>>> result = run(model)                                  # the first pole set
>>> result["GAIN"].K                                     # u = K x + v (eq. 2.69)

Sign convention (the thesis's): u = K x + v, closed loop A + B K.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Callable, ClassVar, Mapping, Sequence

import numpy as np

from . import canonical
from .bearing import DampingCoefficients, damping_coefficients, state_matrices
from .models import Model
from .simulate import Trajectory, propagate

__all__ = ["Context", "Section", "StageError", "Run", "STAGE_NAMES", "PIPELINE", "run",
           "run_all", "abmat", "eigen", "run1", "com", "tmat", "atra", "seig", "deig", "gain",
           "coe", "run2", "modes", "match_poles", "POLE_WARNING", "POLE_FAILURE"]

#: COE warns when the largest relative pole error passes this, and fails the run past
#: :data:`POLE_FAILURE`.
POLE_WARNING = 1e-6
POLE_FAILURE = 0.1
#: COM and TMAT warn when cond(P) or cond(T) passes this: the companion form may then lose
#: up to log10(cond) of the 16 digits (measured in benchmarks/bench_numerics.py).
CONDITION_WARNING = 1e10
ROBUST_HINT = 'try method = "robust"'


class StageError(RuntimeError):
    """A stage cannot go on (e.g. B̂ singular); the run stops there with this message."""


@dataclass(frozen=True)
class Section:
    """One printed block of a stage: the Fortran heading and what is under it.

    ``kind`` tells presenters how to show ``value``: "matrix" (2-D array), "eigenvalues"
    (complex list), "modes" (list of :class:`Mode`), "trace" (:class:`Trajectory` and labels),
    "crate", "coefficients" (name → number), "text".
    """

    heading: str
    value: Any
    kind: str = "matrix"


def _c(z: complex) -> list[float]:
    return [float(np.real(z)), float(np.imag(z))]


def _m(a: np.ndarray) -> list[list[float]]:
    return np.asarray(a, dtype=float).tolist()


def _sorted_eigenvalues(values: np.ndarray) -> np.ndarray:
    """Slowest first (largest real part), each complex pair with +Im first."""
    values = np.asarray(values, dtype=complex)
    return values[np.lexsort((-values.imag, np.round(-values.real, 12)))]


# ---------------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Abmat:
    """ABMAT: the damping coefficients (rotors) and the state-space matrices."""

    name: ClassVar[str] = "ABMAT"
    title: ClassVar[str] = "state-space matrices A, B from the oil-film coefficients"
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray | None
    damping: DampingCoefficients | None
    state_labels: tuple[str, ...]
    state_units: tuple[str, ...]

    def sections(self) -> list[Section]:
        out = []
        if self.damping is not None:
            out.append(Section("DAMPING COEFFICIENTS", self.damping.as_dict(), "coefficients"))
        out.append(Section("DYNAMIC MATRIX", self.A))
        out.append(Section("INPUT MATRIX", self.B))
        if self.C is not None:
            out.append(Section("OUTPUT MATRIX", self.C))
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"A": _m(self.A), "B": _m(self.B)}
        if self.C is not None:
            d["C"] = _m(self.C)
        if self.damping is not None:
            d["damping"] = self.damping.as_dict()
        return d


@dataclass(frozen=True)
class Mode:
    """One eigenvalue read as a mode (§4.1.1): ωn, ζ, time constant, 2 % settling time."""

    eigenvalue: complex
    natural_frequency: float
    damping_ratio: float
    time_constant: float
    settling_time: float
    direction: str

    def to_json(self) -> dict[str, Any]:
        def num(v: float) -> float | None:
            return None if math.isinf(v) or math.isnan(v) else v

        return {"eigenvalue": _c(self.eigenvalue), "wn": self.natural_frequency,
                "zeta": num(self.damping_ratio), "time_constant": num(self.time_constant),
                "settling_time": num(self.settling_time), "direction": self.direction}


def modes(A: np.ndarray, directions: Sequence[str]) -> list[Mode]:
    """The modes of A, slowest first.

    ``directions[i]`` names the direction state i belongs to (for the rotor "x", "x", "y",
    "y"); a mode is given the direction whose states carry the largest part of its eigenvector.
    """
    values, vectors = np.linalg.eig(np.asarray(A, dtype=float))
    order = np.lexsort((-values.imag, np.round(-values.real, 12)))
    out = []
    names = list(dict.fromkeys(directions))
    for i in order:
        lam = complex(values[i])
        v = np.abs(vectors[:, i]) ** 2
        weight = {d: float(sum(v[j] for j in range(len(v)) if directions[j] == d))
                  for d in names}
        wn = abs(lam)
        sigma = -lam.real
        zeta = sigma / wn if wn > 0 else float("nan")
        tc = 1.0 / sigma if sigma != 0 else math.inf
        out.append(Mode(eigenvalue=lam, natural_frequency=wn, damping_ratio=zeta,
                        time_constant=tc if tc > 0 else math.inf,
                        settling_time=4.0 * tc if tc > 0 else math.inf,
                        direction=max(names, key=lambda d: weight[d])))
    return out


@dataclass(frozen=True)
class Eigen:
    """EIGEN: the eigenvalues of A (IMSL's EIGRF in THESIS1) and their modes."""

    name: ClassVar[str] = "EIGEN"
    title: ClassVar[str] = "open-loop eigenvalues and modes"
    eigenvalues: np.ndarray
    modes: tuple[Mode, ...]

    @property
    def settling_times(self) -> dict[str, float]:
        """2 % settling time of each direction: that of its slowest mode (4/|σ|)."""
        out: dict[str, float] = {}
        for mode in self.modes:
            out[mode.direction] = max(out.get(mode.direction, 0.0), mode.settling_time)
        return out

    @property
    def stable(self) -> bool:
        return bool(np.all(self.eigenvalues.real < 0))

    def sections(self) -> list[Section]:
        return [Section("EIGEN SOLUTION", self.eigenvalues, "eigenvalues"),
                Section("MODES", list(self.modes), "modes")]

    def to_json(self) -> dict[str, Any]:
        return {"eigenvalues": [_c(z) for z in self.eigenvalues],
                "modes": [m.to_json() for m in self.modes],
                "settling_times": {k: (None if math.isinf(v) else v)
                                   for k, v in self.settling_times.items()},
                "stable": self.stable}


@dataclass(frozen=True)
class Response:
    """RUN1 / RUN2: the sampled states (and, closed loop, the control effort)."""

    name: str
    heading: str
    trajectory: Trajectory
    x0: np.ndarray
    dt: float
    steps: int
    state_labels: tuple[str, ...]
    state_units: tuple[str, ...]
    u: np.ndarray | None = None
    reference: np.ndarray | None = None
    y: np.ndarray | None = None
    warnings: tuple[str, ...] = ()

    @property
    def title(self) -> str:
        return "open-loop response" if self.name == "RUN1" else "closed-loop response"

    @property
    def t(self) -> np.ndarray:
        return self.trajectory.t

    @property
    def x(self) -> np.ndarray:
        return self.trajectory.x

    @property
    def u_peak(self) -> np.ndarray | None:
        if self.u is None:
            return None
        return np.max(np.abs(self.u), axis=0) if len(self.u) else np.zeros(self.u.shape[1])

    def sections(self) -> list[Section]:
        out = [Section(self.heading, self, "trace")]
        for w in self.warnings:
            out.append(Section("WARNING", w, "text"))
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"dt": self.dt, "steps": self.steps, "x0": self.x0.tolist(),
                             "t": self.t.tolist(), "x": self.x.tolist(),
                             "overflow_at": self.trajectory.overflow_at}
        if self.u is not None:
            d["u_peak"] = self.u_peak.tolist()
            d["u"] = self.u.tolist()
        if self.reference is not None:
            d["reference"] = self.reference.tolist()
            d["y"] = self.y.tolist()
        if self.warnings:
            d["warnings"] = list(self.warnings)
        return d


@dataclass(frozen=True)
class Com:
    """COM: the controllability matrix, the crate search and P (eq. 2.53–2.57)."""

    name: ClassVar[str] = "COM"
    title: ClassVar[str] = "controllability matrix and the selected vectors P"
    Q: np.ndarray
    crate: canonical.Crate
    P: np.ndarray
    uncontrollable_eigenvalues: np.ndarray
    condition_P: float
    warnings: tuple[str, ...] = ()

    @property
    def indices(self) -> tuple[int, ...]:
        return self.crate.indices

    @property
    def rank(self) -> int:
        return self.crate.rank

    @property
    def controllable(self) -> bool:
        return self.rank == self.Q.shape[0]

    def sections(self) -> list[Section]:
        out = [Section("CONTROLLABILITY MATRIX (B,BA,..(B1,B2)", self.Q),
               Section(f"CRATE SEARCH BY {self.crate.selection.upper()}", self.crate, "crate"),
               Section("SELECTED CONTROLLABILITY MATRIX", self.P)]
        if not self.controllable:
            n = self.Q.shape[0]
            out.append(Section("PARTIALLY CONTROLLABLE",
                               f"only {self.rank} of {n} states are controllable; "
                               f"these eigenvalues cannot be moved:", "text"))
            out.append(Section("UNCONTROLLABLE EIGENVALUES", self.uncontrollable_eigenvalues,
                               "eigenvalues"))
        out += [Section("WARNING", w, "text") for w in self.warnings]
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"Q": _m(self.Q), "indices": list(self.indices),
                             "rank": self.rank, "selection": self.crate.selection,
                             "crate": [list(r) for r in self.crate.cells], "P": _m(self.P),
                             "condition_P": self.condition_P}
        if not self.controllable:
            d["uncontrollable_eigenvalues"] = [_c(z) for z in self.uncontrollable_eigenvalues]
        return d


@dataclass(frozen=True)
class Tmat:
    """INV, TTRA and TMAT: P⁻¹, the rows e_i (eq. 2.62) and T (eq. 2.63)."""

    name: ClassVar[str] = "TMAT"
    title: ClassVar[str] = "P⁻¹, the rows e_i and the transformation T"
    P_inverse: np.ndarray
    e: np.ndarray
    T: np.ndarray
    condition_T: float
    warnings: tuple[str, ...] = ()

    def sections(self) -> list[Section]:
        return [Section("INVERSE MATRIX", self.P_inverse),
                Section("TRANSPOSE MATRIX", self.e),
                Section("T-MATRIX", self.T)] + [Section("WARNING", w, "text")
                                                for w in self.warnings]

    def to_json(self) -> dict[str, Any]:
        return {"P_inverse": _m(self.P_inverse), "e": _m(self.e), "T": _m(self.T),
                "condition_T": self.condition_T}


@dataclass(frozen=True)
class Atra:
    """ATRA: Â = T A T⁻¹ and B̂ = T B (eq. 2.58, 2.64–2.65)."""

    name: ClassVar[str] = "ATRA"
    title: ClassVar[str] = "the companion form Â = T A T⁻¹, B̂ = T B"
    A_hat: np.ndarray
    B_hat: np.ndarray

    def sections(self) -> list[Section]:
        return [Section("A-TFORMED MATRIX (A*T*AINV)", self.A_hat),
                Section("B-TFORMED MATRIX", self.B_hat)]

    def to_json(self) -> dict[str, Any]:
        return {"A_hat": _m(self.A_hat), "B_hat": _m(self.B_hat)}


@dataclass(frozen=True)
class Seig:
    """SEIG: rows k_i of Â and B̂ — all that the companion form depends on (eq. 2.73)."""

    name: ClassVar[str] = "SEIG"
    title: ClassVar[str] = "the rows k_i of Â and B̂"
    rows: tuple[int, ...]
    A_rows: np.ndarray
    B_rows: np.ndarray

    def sections(self) -> list[Section]:
        return [Section("COEFF. OF CHARACTERISTIC MATRIX(SYSTEM)", self.A_rows),
                Section("INPUT B-MATRIX OF SYSTEM", self.B_rows)]

    def to_json(self) -> dict[str, Any]:
        return {"rows": list(self.rows), "A_rows": _m(self.A_rows), "B_rows": _m(self.B_rows)}


@dataclass(frozen=True)
class Deig:
    """DEIG: the desired companion matrix (eq. 2.71) and its rows k_i."""

    name: ClassVar[str] = "DEIG"
    title: ClassVar[str] = "the desired companion matrix"
    poles: tuple[complex, ...]
    coefficients: np.ndarray
    desired: np.ndarray
    desired_rows: np.ndarray

    def sections(self) -> list[Section]:
        return [Section("DESIRED MATRIX", self.desired),
                Section("COEFFICIENT OF DESIRED MATRIX", self.desired_rows)]

    def to_json(self) -> dict[str, Any]:
        return {"poles": [_c(p) for p in self.poles],
                "coefficients": self.coefficients.tolist(), "desired": _m(self.desired),
                "desired_rows": _m(self.desired_rows)}


@dataclass(frozen=True)
class Gain:
    """GAIN: A*_m − Â_m, K̂ = B̂_m⁻¹ (A*_m − Â_m) (eq. 2.74) and K = K̂ T (eq. 2.76)."""

    name: ClassVar[str] = "GAIN"
    title: ClassVar[str] = "the feedback gain K = K̂ T"
    difference: np.ndarray
    K_hat: np.ndarray
    K: np.ndarray
    method: str = "luenberger"
    notes: tuple[str, ...] = ()

    def sections(self) -> list[Section]:
        out = [Section("DIFFERENCE OF EIGEN VALUES", self.difference),
               Section("GAIN MATRIX", self.K_hat),
               Section("TRANSFORMED GAIN MATRIX", self.K)]
        out += [Section("NOTE", n, "text") for n in self.notes]
        return out

    def to_json(self) -> dict[str, Any]:
        d = {"difference": _m(self.difference), "K_hat": _m(self.K_hat), "K": _m(self.K),
             "method": self.method}
        if self.notes:
            d["notes"] = list(self.notes)
        return d


@dataclass(frozen=True)
class Coe:
    """COE: A + B K, its eigenvalues, and THESIS1's question "same as desired?" answered."""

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

    @property
    def ok(self) -> bool:
        return self.status != "failed"

    @property
    def digits(self) -> int:
        """Correct significant digits of the worst placed pole (16 at most)."""
        if self.max_pole_error <= 0:
            return 16
        if not math.isfinite(self.max_pole_error):
            return 0
        return int(max(0, min(16, math.floor(-math.log10(self.max_pole_error)))))

    @property
    def verdict(self) -> str:
        if self.status == "ok":
            return (f"closed-loop eigenvalues match the desired ones ({self.digits} digits)")
        bad = [f"{_fmt(d)} landed at {_fmt(z)} (error {e:.1e})"
               for d, z, e in zip(self.desired, self.matched, self.pole_errors)
               if e > POLE_WARNING]
        head = ("closed-loop eigenvalues do NOT match the desired ones"
                if self.status == "failed" else
                f"closed-loop eigenvalues match the desired ones to only {self.digits} digits")
        return head + ": " + "; ".join(bad)

    def sections(self) -> list[Section]:
        out = [Section("CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)", self.A_closed),
               Section("EIGEN SOLUTION", self.eigenvalues, "eigenvalues"),
               Section("WHICH ARE SAME AS DESIRED ONES ?", self.verdict, "text")]
        if len(self.uncontrollable):
            out.append(Section("UNCONTROLLABLE EIGENVALUES (UNMOVED)", self.uncontrollable,
                               "eigenvalues"))
        if self.k_r is not None:
            out.append(Section("REFERENCE GAIN k_r", self.k_r))
        out += [Section("WARNING", w, "text") for w in self.warnings]
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"A_closed": _m(self.A_closed),
                             "eigenvalues": [_c(z) for z in self.eigenvalues],
                             "desired": [_c(z) for z in self.desired],
                             "matched": [_c(z) for z in self.matched],
                             "pole_errors": self.pole_errors.tolist(),
                             "max_pole_error": self.max_pole_error, "digits": self.digits,
                             "status": self.status, "verdict": self.verdict}
        if len(self.uncontrollable):
            d["uncontrollable_eigenvalues"] = [_c(z) for z in self.uncontrollable]
        if self.k_r is not None:
            d["k_r"] = _m(self.k_r)
        return d


def _fmt(z: complex) -> str:
    z = complex(z)
    if z.imag == 0:
        return f"{z.real:.6g}"
    return f"{z.real:.6g}{z.imag:+.6g}j"


# ---------------------------------------------------------------------------------------------
# The context and the stages
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Context:
    """What a stage sees: the model, the desired poles, and the results of earlier stages."""

    model: Model
    poles: tuple[complex, ...]
    pole_set: int = 1
    results: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def __getitem__(self, stage: str) -> Any:
        return self.results[stage]

    def __contains__(self, stage: str) -> bool:
        return stage in self.results

    def with_result(self, result: Any) -> "Context":
        return Context(self.model, self.poles, self.pole_set,
                       MappingProxyType({**self.results, result.name: result}))


def _rotor_labels(model: Model) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
    if model.is_rotor:
        return ("x", "x'", "y", "y'"), ("m", "m/s", "m", "m/s"), ("x", "x", "y", "y")
    n = model.n
    labels = tuple(f"x{i + 1}" for i in range(n))
    return labels, ("",) * n, labels


def abmat(ctx: Context) -> Abmat:
    """ABMAT: the oil-film coefficients (eq. 3.2/3.5, rotated by eq. 3.12) and A, B (eq. 4.2).

    A general system's A and B are taken as given.
    """
    model = ctx.model
    labels, units, _ = _rotor_labels(model)
    C = np.array(model.C, dtype=float) if model.C is not None else None
    if model.is_rotor:
        damping = damping_coefficients(model.rotor)
        A, B = state_matrices(model.rotor, damping)
        return Abmat(A=A, B=B, C=C, damping=damping, state_labels=labels, state_units=units)
    return Abmat(A=np.array(model.A, dtype=float), B=np.array(model.B, dtype=float), C=C,
                 damping=None, state_labels=labels, state_units=units)


def eigen(ctx: Context) -> Eigen:
    """EIGEN: eigenvalues of A, and per mode ωn, ζ, time constant, 2 % settling time (4/|σ|)
    and the direction it belongs to, as §4.1.1 reads them by hand."""
    A = ctx["ABMAT"].A
    _, _, directions = _rotor_labels(ctx.model)
    ms = modes(A, directions)
    return Eigen(eigenvalues=np.array([m.eigenvalue for m in ms]), modes=tuple(ms))


def _rotor_start(model: Model, closed: bool) -> np.ndarray:
    c, phi = model.rotor.clearance, model.rotor.attitude_angle_rad
    if closed:  # RUN2 starts from (c cos φ, 0, c sin φ, 0): THESIS1 swaps sin and cos.
        return np.array([c * math.cos(phi), 0.0, c * math.sin(phi), 0.0])
    return np.array([c * math.sin(phi), 0.0, c * math.cos(phi), 0.0])


def _run_plan(ctx: Context, closed: bool) -> tuple[float, int, np.ndarray]:
    model = ctx.model
    settings = model.run2 if closed else model.run1
    if model.is_rotor:
        dt, steps = (0.1, 5000) if closed else (0.01, 30)
        x0 = _rotor_start(model, closed)
    else:
        dt, steps = 0.05, 200
        x0 = np.zeros(model.n)
        if not (closed and settings.reference is not None):
            x0[0] = 1.0
    if settings.dt is not None:
        dt = settings.dt
    if settings.steps is not None:
        steps = settings.steps
    if settings.x0 is not None:
        x0 = np.array(settings.x0, dtype=float)
    return dt, steps, x0


def _overflow_warning(stage: str, traj: Trajectory, eigenvalues: np.ndarray) -> tuple[str, ...]:
    if traj.overflow_at is None:
        return ()
    unstable = [z for z in eigenvalues if z.real >= 0 and z.imag >= 0]
    head = f"{stage}: the response overflows at t = {traj.overflow_at:.6g} s and stops there; "
    if not unstable:
        return (head + "no pole is unstable: the growth is rounding error amplified by an "
                       "ill-conditioned matrix (see κ(V) in `thesis1 compare`)",)
    poles = ", ".join(f"{z.real:.6g}±{z.imag:.6g}j" if z.imag else _fmt(z) for z in unstable)
    return (head + f"unstable poles: {poles}",)


def run1(ctx: Context) -> Response:
    """RUN1: the free (open-loop) response ẋ = A x, propagated exactly.

    THESIS1's defaults for a rotor: dt = 0.01 s, 30 steps, x0 = (c sin φ, 0, c cos φ, 0).
    """
    ab = ctx["ABMAT"]
    dt, steps, x0 = _run_plan(ctx, closed=False)
    traj = propagate(ab.A, x0, dt, steps)
    return Response(name="RUN1", heading="OPEN LOOP STATES OF SYSTEM", trajectory=traj, x0=x0,
                    dt=dt, steps=steps, state_labels=ab.state_labels,
                    state_units=ab.state_units,
                    warnings=_overflow_warning("RUN1", traj, ctx["EIGEN"].eigenvalues))


def com(ctx: Context) -> Com:
    """COM: Q = [B, AB, …], the crate search for the indices p_i, and P (eq. 2.53–2.57).

    For a partially controllable system (§2.4.6) P has n̄ < n columns and the eigenvalues of
    the uncontrollable part are listed.
    """
    ab = ctx["ABMAT"]
    A, B = ab.A, ab.B
    crate = canonical.crate_search(A, B, ctx.model.selection)
    P = canonical.selected_controllability_matrix(A, B, crate.indices)
    n = A.shape[0]
    if crate.rank < n:
        W1 = canonical.transformation(A, P, crate.indices).complement
        unc = _sorted_eigenvalues(np.linalg.eigvals(W1.T @ A @ W1))
    else:
        unc = np.zeros(0, dtype=complex)
    cond = float(np.linalg.cond(P)) if P.shape[1] else math.inf
    warnings = ()
    if P.shape[1] and _companion_method(ctx) and not cond <= CONDITION_WARNING:
        warnings = (f"COM: cond(P) = {cond:.1e}: the selected controllability vectors are "
                    f"nearly dependent and the companion form may lose up to "
                    f"{_digits_at_risk(cond)} digits; {ROBUST_HINT}",)
    return Com(Q=canonical.controllability_matrix(A, B), crate=crate, P=P,
               uncontrollable_eigenvalues=unc, condition_P=cond, warnings=warnings)


def _companion_method(ctx: Context) -> bool:
    """True when K comes from the companion form (T matters), i.e. method "luenberger"."""
    return ctx.model.method == "luenberger"


def _digits_at_risk(cond: float) -> int:
    return 16 if not math.isfinite(cond) else int(min(16, max(0, math.floor(math.log10(cond)))))


def tmat(ctx: Context) -> Tmat:
    """INV, TTRA, TMAT: P⁻¹, the rows e_i = row k_i of P⁻¹, and T (eq. 2.61–2.63)."""
    c = ctx["COM"]
    tr = canonical.transformation(ctx["ABMAT"].A, c.P, c.indices)
    cond = float(np.linalg.cond(tr.T))
    warnings = ()
    if _companion_method(ctx) and not cond <= CONDITION_WARNING:
        warnings = (f"TMAT: cond(T) = {cond:.1e}: the companion form is ill-conditioned and "
                    f"may lose up to {_digits_at_risk(cond)} digits; {ROBUST_HINT}",)
    return Tmat(P_inverse=tr.P_inverse, e=tr.e, T=tr.T, condition_T=cond, warnings=warnings)


def atra(ctx: Context) -> Atra:
    """ATRA: Â = T A T⁻¹ and B̂ = T B (eq. 2.58)."""
    ab, T = ctx["ABMAT"], ctx["TMAT"].T
    TA = T @ ab.A
    A_hat = np.linalg.solve(T.T, TA.T).T
    return Atra(A_hat=A_hat, B_hat=T @ ab.B)


def seig(ctx: Context) -> Seig:
    """SEIG: rows k_i of Â and B̂ (Â_m, B̂_m of eq. 2.73)."""
    rows = canonical.companion_rows(ctx["COM"].indices)
    at = ctx["ATRA"]
    idx = [k - 1 for k in rows]
    return Seig(rows=rows, A_rows=at.A_hat[idx, :], B_rows=at.B_hat[idx, :])


def _placeable_poles(ctx: Context) -> tuple[complex, ...]:
    """The n̄ poles to place: all of them, or — for a partially controllable system given n
    poles — those left after removing the closest match of each uncontrollable eigenvalue."""
    c = ctx["COM"]
    poles = list(ctx.poles)
    if len(poles) == c.rank:
        return tuple(poles)
    if len(poles) != c.Q.shape[0]:
        raise StageError(f"expected {c.rank} poles for the controllable part, got {len(poles)}")
    for z in c.uncontrollable_eigenvalues:
        j = min(range(len(poles)), key=lambda k: abs(poles[k] - z))
        poles.pop(j)
    return tuple(poles)


def deig(ctx: Context) -> Deig:
    """DEIG: the desired companion matrix of eq. 2.71 (degree n̄) and its rows k_i."""
    poles = _placeable_poles(ctx)
    AD = canonical.companion_matrix(poles) if poles else np.zeros((0, 0))
    rows = ctx["SEIG"].rows
    return Deig(poles=poles, coefficients=canonical.characteristic_coefficients(poles),
                desired=AD, desired_rows=AD[[k - 1 for k in rows], :])


def gain(ctx: Context) -> Gain:
    """GAIN: K̂_c = B̂_m⁻¹ (A*_m − Â_m) on the first n̄ columns (eq. 2.74), K̂ = [K̂_c, 0],
    K = K̂ T (eq. 2.76).  Inputs the crate search did not use get zero gain.

    A model whose ``method`` is not "luenberger" gets its K from :func:`thesis1.methods.place`
    (ackermann, direct, modal, robust) instead; K̂ and the difference are then empty and the
    notes say what the method reports (the q chosen, poles it misses)."""
    method = ctx.model.method
    if method != "luenberger":
        from .methods import PlacementError, place

        ab = ctx["ABMAT"]
        try:
            placement = place(method, ab.A, ab.B, ctx["DEIG"].poles,
                              q=ctx.model.direct_q if method == "direct" else None,
                              objective=ctx.model.direct_objective)
        except PlacementError as e:
            raise StageError(str(e)) from None
        empty = np.zeros((0, 0))
        return Gain(difference=empty, K_hat=empty, K=placement.K, method=method,
                    notes=(f"K by {method}, not THESIS1's companion form",) + placement.notes)
    n_bar = ctx["COM"].rank
    s, d = ctx["SEIG"], ctx["DEIG"]
    m = s.B_rows.shape[1]
    used = [i for i, p in enumerate(ctx["COM"].indices) if p]
    difference = d.desired_rows - s.A_rows[:, :n_bar]
    Bm = s.B_rows[:, used]
    try:
        K_used = np.linalg.solve(Bm, difference)
    except np.linalg.LinAlgError:
        raise StageError("B̂_m, the rows k_i of B̂, is singular: cannot solve eq. 2.74") from None
    n = ctx["ABMAT"].A.shape[0]
    K_hat = np.zeros((m, n))
    K_hat[used, :n_bar] = K_used
    notes = []
    unused = [i + 1 for i in range(m) if i not in used]
    if unused:
        notes.append(f"input(s) {', '.join(map(str, unused))} not selected by the crate search: "
                     f"zero gain")
    return Gain(difference=difference, K_hat=K_hat, K=K_hat @ ctx["TMAT"].T,
                notes=tuple(notes))


def match_poles(actual: np.ndarray, desired: Sequence[complex]) -> tuple[np.ndarray, np.ndarray]:
    """Pair each desired pole with a distinct actual eigenvalue (least total distance).

    Returns the matched eigenvalues and the relative errors |λ − d| / |d| (absolute when d = 0).
    """
    actual = np.asarray(actual, dtype=complex)
    desired = np.asarray(desired, dtype=complex)
    if not len(desired):
        return np.zeros(0, dtype=complex), np.zeros(0)
    cost = np.abs(desired[:, None] - actual[None, :])
    # When every desired pole has one strictly nearest eigenvalue and these are all distinct,
    # that pairing is the unique least-distance assignment (each row is at its minimum), so
    # scipy.optimize (a fifth of a second to import) is needed only for ambiguous cases.
    cols = np.argmin(cost, axis=1)
    nearest = cost[np.arange(len(desired)), cols]
    strict = np.sum(cost > nearest[:, None], axis=1) == cost.shape[1] - 1
    if strict.all() and len(set(cols.tolist())) == len(cols):
        rows = np.arange(len(desired))
    else:
        from scipy.optimize import linear_sum_assignment

        rows, cols = linear_sum_assignment(cost)
    matched = np.empty(len(desired), dtype=complex)
    matched[rows] = actual[cols]
    scale = np.where(np.abs(desired) > 0, np.abs(desired), 1.0)
    return matched, np.abs(matched - desired) / scale


def coe(ctx: Context) -> Coe:
    """COE: A + B K and its eigenvalues, compared with the desired poles.

    THESIS1 printed the eigenvalues and asked "WHICH ARE SAME AS DESIRED ONES?"; thesis1
    answers: the largest relative error, a warning above 1e-6, a failed run above 10 %.
    With an output matrix C, also the reference gain k_r = −(C (A + B K)⁻¹ B)⁻¹, which makes
    y settle at the reference (the lecture's k_r, in the sign u = K x + k_r r).
    """
    ab, K = ctx["ABMAT"], ctx["GAIN"].K
    Acl = ab.A + ab.B @ K
    eig = _sorted_eigenvalues(np.linalg.eigvals(Acl))
    desired = ctx["DEIG"].poles
    unc = ctx["COM"].uncontrollable_eigenvalues
    matched, errors = match_poles(eig, desired)
    worst = float(errors.max()) if len(errors) else 0.0
    status = "ok" if worst <= POLE_WARNING else ("warning" if worst <= POLE_FAILURE else "failed")
    k_r = None
    if ab.C is not None:
        try:
            G = ab.C @ np.linalg.solve(Acl, ab.B)
            k_r = -np.linalg.pinv(G) if G.shape[0] != G.shape[1] else -np.linalg.inv(G)
        except np.linalg.LinAlgError:
            k_r = None
    warnings = ()
    if not worst <= POLE_WARNING and ctx["GAIN"].method != "robust":
        warnings = (f"COE: largest relative pole error {worst:.1e} > {POLE_WARNING:g}; "
                    f"{ROBUST_HINT}",)
    return Coe(A_closed=Acl, eigenvalues=eig, desired=tuple(desired), matched=matched,
               pole_errors=errors, max_pole_error=worst, status=status, uncontrollable=unc,
               k_r=k_r, warnings=warnings)


def run2(ctx: Context) -> Response:
    """RUN2: the closed-loop response ẋ = (A + B K) x + B k_r r, propagated exactly.

    THESIS1's defaults for a rotor: dt = 0.1 s, 5000 steps, x0 = (c cos φ, 0, c sin φ, 0).
    The control effort u = K x + k_r r is returned with its peak per input.
    """
    ab, K, c = ctx["ABMAT"], ctx["GAIN"].K, ctx["COE"]
    dt, steps, x0 = _run_plan(ctx, closed=True)
    ref = ctx.model.run2.reference
    forcing = u_ref = None
    warnings: list[str] = []
    if ref is not None:
        if c.k_r is None:
            raise StageError("the reference gain k_r could not be computed ((A + B K) or "
                             "C (A + B K)⁻¹ B is singular)")
        u_ref = c.k_r @ np.asarray(ref, dtype=float)
        forcing = ab.B @ u_ref
    traj = propagate(c.A_closed, x0, dt, steps, forcing)
    u = traj.x @ K.T
    if u_ref is not None:
        u = u + u_ref
    y = traj.x @ ab.C.T if (ref is not None and ab.C is not None) else None
    warnings += _overflow_warning("RUN2", traj, c.eigenvalues)
    return Response(name="RUN2", heading="CLOSED LOOP STATES AFTER STATE FEEDBACK",
                    trajectory=traj, x0=x0, dt=dt, steps=steps, state_labels=ab.state_labels,
                    state_units=ab.state_units, u=u,
                    reference=None if ref is None else np.asarray(ref, dtype=float), y=y,
                    warnings=tuple(warnings))


StageFunction = Callable[[Context], Any]

#: THESIS1's stages in its order (the main program of Appendix III).
PIPELINE: tuple[tuple[str, StageFunction], ...] = (
    ("ABMAT", abmat), ("EIGEN", eigen), ("RUN1", run1), ("COM", com), ("TMAT", tmat),
    ("ATRA", atra), ("SEIG", seig), ("DEIG", deig), ("GAIN", gain), ("COE", coe),
    ("RUN2", run2),
)
STAGE_NAMES: tuple[str, ...] = tuple(name for name, _ in PIPELINE)


@dataclass(frozen=True)
class Run:
    """One model and one pole set through the pipeline."""

    model: Model
    pole_set: int
    poles: tuple[complex, ...]
    context: Context
    error: str | None = None

    def __getitem__(self, stage: str) -> Any:
        return self.context[stage]

    def __contains__(self, stage: str) -> bool:
        return stage in self.context

    @property
    def stages(self) -> Mapping[str, Any]:
        return self.context.results

    @property
    def ok(self) -> bool:
        """True when every stage ran and COE's check passed."""
        return self.error is None and "COE" in self.context and self.context["COE"].ok

    @property
    def warnings(self) -> list[str]:
        out = []
        for result in self.context.results.values():
            out += list(getattr(result, "warnings", ()))
        coe = self.context.results.get("COE")
        if coe is not None and coe.status != "ok" and not coe.warnings:
            out.append("COE: " + coe.verdict)        # once: COE's own warning has the figure
        return out

    @property
    def label(self) -> str:
        return self.model.name if len(self.model.pole_sets) == 1 else \
            f"{self.model.name} (pole set {self.pole_set})"


def run(model: Model, pole_set: int = 1, poles: Sequence[complex] | None = None,
        until: str | None = None) -> Run:
    """Run THESIS1's stages on one model and one of its pole sets (1-based).

    ``poles`` overrides the model's pole set; ``until`` stops after the named stage.  A stage
    that cannot go on stops the run with :attr:`Run.error` set; nothing is raised.
    """
    if poles is None:
        if not 1 <= pole_set <= len(model.pole_sets):
            raise ValueError(f"model {model.name!r} has {len(model.pole_sets)} pole set(s), "
                             f"not {pole_set}")
        poles = model.pole_sets[pole_set - 1]
    ctx = Context(model=model, poles=tuple(complex(p) for p in poles), pole_set=pole_set)
    error = None
    for name, stage in PIPELINE:
        try:
            with np.errstate(all="ignore"):
                ctx = ctx.with_result(stage(ctx))
        except (StageError, np.linalg.LinAlgError) as e:
            error = f"{name}: {e}"
            break
        if name == until:
            break
    return Run(model=model, pole_set=pole_set, poles=ctx.poles, context=ctx, error=error)


def run_all(models: Sequence[Model]) -> list[Run]:
    """Every model with every one of its pole sets, in file order."""
    return [run(m, i + 1) for m in models for i in range(len(m.pole_sets))]
