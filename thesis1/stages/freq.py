"""FREQ: the frequency domain of §3.2.4 — G(s) = C (sI − A)⁻¹ B (eq. 3.17) open and closed loop,
its transfer functions T_ij = N_ij(s)/Δ(s) (eq. 3.18–3.21), the uncoupled forms at φ₀ = 0° and
90° (eq. 3.22–3.23), the resonances, and the rotor's response to its mass unbalance (§3.2.1).

Not a THESIS1 subroutine: THESIS1 stopped at time responses.  FREQ runs after COE (and OBS)
and RUN2, on ABMAT's A, B and COE's A + B K (the sign u = K x + v of eq. 2.69: the closed loop
is from v to y).

The numerics are :mod:`thesis1.frequency` (each loop reduced once to its Schur form, the grid
evaluated at O(n²) a point with an estimated condition number per point, the resonances
confirmed by direct solves); this module holds the result types and the stage.  What FREQ
finds is data (:class:`~thesis1.findings.Finding`, codes in the FREQ block of
:mod:`thesis1.present.findings`); nothing here draws or formats.
"""

from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass
from functools import cached_property
from typing import Any, ClassVar

import numpy as np

from .. import frequency as fq
from ..findings import Finding, Severity
from ..frequency import (COND_WARNING, MAX_DEFAULT_POINTS, MIN_POINTS, POINTS_PER_DECADE,
                         default_grid, frequency_response, orbit_peak, phase_deg,
                         transfer_numerators, unbalance_response)
from .base import Context, StageError
from .gain import Gain

__all__ = ["Freq", "Channel", "Peak", "CrossTerms", "Unbalance", "freq", "frequency_response",
           "default_grid", "channel_name", "transfer_numerators", "phase_deg", "orbit_peak",
           "unbalance_response", "COND_WARNING", "POINTS_PER_DECADE", "MIN_POINTS",
           "MAX_DEFAULT_POINTS"]


@dataclass(frozen=True)
class Channel:
    """One transfer function T_ij(s) = N_ij(s)/Δ(s) of G(s) (eq. 3.19): output i, input j
    (1-based in ``name`` as the thesis writes them: T₃₂ is output 3 (y) over input 2 (U_y))."""

    name: str
    output: int
    input: int
    numerator: np.ndarray          # highest power first, n coefficients (degree ≤ n − 1)
    equation: str | None = None    # the thesis's equation for this channel ("3.21")


@dataclass(frozen=True)
class Peak:
    """A resonance of one channel of the open loop: where |G_ij(jω)| has a local maximum, how
    high, and what the closed loop has at the same frequency."""

    channel: str
    output: int
    input: int
    omega: float
    magnitude_open: float
    magnitude_closed: float

    @property
    def reduction_db(self) -> float:
        """How many dB the feedback removes at the peak: 20 log10(|G_open| / |G_closed|)."""
        o, c = self.magnitude_open, self.magnitude_closed
        if not (math.isfinite(o) and math.isfinite(c)) or (o == 0 and c == 0):
            return math.nan
        if c == 0 or o == 0:
            return math.inf if c == 0 else -math.inf
        with np.errstate(all="ignore"):
            return float(20.0 * (np.log10(o) - np.log10(c)))


@dataclass(frozen=True)
class CrossTerms:
    """The check of eq. 3.22–3.23 for a rotor at φ₀ = 0° or 90°: do the cross damping terms
    c_xy, c_yx vanish, and how far is T₃₂ from the uncoupled 1/(M s² + c s + k_s)?"""

    angle_deg: float               # 0 or 90 (φ₀ modulo 180°)
    equation: str                  # "3.22" or "3.23"
    direct: str                    # "ss" (0°) or "rr" (90°): the coefficient of the reduced form
    cxy: float
    cyx: float
    c_direct: float                # c_ss or c_rr, N s/m
    vanish: bool                   # |c_xy|, |c_yx| ≤ 1e-12 × the direct terms
    reduced_error: float           # max |T₃₂ − T₃₂,uncoupled| / max |T₃₂| on the grid
    film: str


@dataclass(frozen=True)
class Unbalance:
    """The steady-state orbit of a rotor under its mass unbalance, f = m e Ω² (cos Ωt, sin Ωt).

    ``amplitude_open``/``amplitude_closed``: (2, N) — the x then y amplitude (m) at each speed;
    ``force``: (N,) the largest |K x| along the closed-loop orbit (N).  The peaks are refined
    between the speeds of the grid (:func:`thesis1.frequency.unbalance_peaks`), within its range.
    """

    mass_eccentricity: float
    speed: np.ndarray
    amplitude_open: np.ndarray
    amplitude_closed: np.ndarray
    force: np.ndarray
    peak_open: tuple[float, float]          # x, y (m)
    peak_open_speed: tuple[float, float]    # rad/s
    peak_closed: tuple[float, float]
    peak_closed_speed: tuple[float, float]
    force_peak: float                       # N
    force_peak_speed: float                 # rad/s
    closed_at_open_peak: tuple[float, float]    # the closed loop's x, y at peak_open_speed
    open_loop_stable: bool
    closed_loop_stable: bool


@dataclass(frozen=True)
class Freq:
    """FREQ: G(s) of eq. 3.17 open loop (A, B) and closed loop (A + B K), on a log grid."""

    name: ClassVar[str] = "FREQ"
    omega: np.ndarray                        # (N,) rad/s, increasing
    output_labels: tuple[str, ...]
    input_labels: tuple[str, ...]
    output_units: tuple[str, ...]
    input_units: tuple[str, ...]
    C: np.ndarray                            # the outputs used (C, or I for a model without)
    open_loop: np.ndarray                    # (p, m, N) complex G(jω)
    closed_loop: np.ndarray                  # (p, m, N) complex
    characteristic_polynomial: np.ndarray    # Δ(s) of A, highest power first (eq. 3.18)
    closed_polynomial: np.ndarray            # of A + B K
    channels: tuple[Channel, ...]
    closed_channels: tuple[Channel, ...]
    peaks: tuple[Peak, ...]
    closed_peaks: tuple[Peak, ...]           # the closed loop's own resonances (open = closed)
    condition_open: float                    # the worst κ₁(jωI − A) on the grid (estimated)
    condition_closed: float
    condition_omega: tuple[float, float]     # where each worst is
    polynomial_error: float                  # max |N/Δ − G| / max |G| of the channels
    grid: str                                # "default" or "model"
    cross_terms: CrossTerms | None = None
    unbalance: Unbalance | None = None
    warnings: tuple[Finding, ...] = ()
    notes: tuple[Finding, ...] = ()          # what the reader should know, not a failure
    zero_modes: int = 0                      # modes at zero left out of the default grid
    characteristic_zeroed: tuple[int, ...] = ()   # powers of s in Δ(s) set to 0 (round-off)
    closed_zeroed: tuple[int, ...] = ()
    unconfirmed: tuple[int, int] = (0, 0)    # candidate maxima a direct solve did not confirm

    @cached_property
    def open_magnitude(self) -> np.ndarray:
        """|G(jω)| of the open loop (p, m, N)."""
        return np.abs(self.open_loop)

    @cached_property
    def closed_magnitude(self) -> np.ndarray:
        """|G(jω)| of the closed loop (p, m, N)."""
        return np.abs(self.closed_loop)

    @cached_property
    def open_phase(self) -> np.ndarray:
        """The open loop's phase in degrees, unwrapped along ω (p, m, N)."""
        return phase_deg(self.open_loop)

    @cached_property
    def closed_phase(self) -> np.ndarray:
        """The closed loop's phase in degrees, unwrapped along ω (p, m, N)."""
        return phase_deg(self.closed_loop)


# -- the stage -------------------------------------------------------------------------------

def _note(code: str, **values: Any) -> Finding:
    return Finding("FREQ", code, Severity.NOTE, values)


def _warning(code: str, **values: Any) -> Finding:
    return Finding("FREQ", code, Severity.WARNING, values)


def _grid(settings: Any, modes: np.ndarray) -> tuple[np.ndarray, str]:
    if settings is not None:
        return np.geomspace(settings.start, settings.stop, settings.points), "model"
    lo, hi, points = default_grid(modes)
    return np.geomspace(lo, hi, points), "default"


def _with_points(grid: np.ndarray, extra: list[float]) -> np.ndarray:
    pts = np.array([w for w in extra if grid[0] < w < grid[-1]])
    return fq.sorted_unique(np.concatenate([grid, pts])) if len(pts) else grid


def _cross_terms(ctx: Context, omega: np.ndarray, G: np.ndarray) -> CrossTerms | None:
    """Eq. 3.22–3.23 checked: φ₀ a multiple of 90°, a rotor, its outputs the states."""
    rotor = getattr(ctx.model, "rotor", None)
    d = ctx.system.damping
    if rotor is None or d is None or ctx.system.C is not None:
        return None
    phi = math.degrees(rotor.attitude_angle_rad) % 180.0
    near = min((0.0, 90.0, 180.0), key=lambda a: abs(phi - a))
    if abs(phi - near) > 1e-9 * 180.0:
        return None
    at90 = near == 90.0
    c_direct = d.crr if at90 else d.css
    scale = max(abs(d.cxx), abs(d.cyy), 1e-300)
    vanish = abs(d.cxy) <= 1e-12 * scale and abs(d.cyx) <= 1e-12 * scale
    k, M = rotor.spring_stiffness, rotor.mass
    s = 1j * omega
    reduced = 1.0 / (M * s * s + c_direct * s + k)                   # eq. 3.22/3.23 (N → m)
    T32 = G[2, 1]
    err = float(np.nanmax(np.abs(T32 - reduced)) / np.nanmax(np.abs(T32)))
    return CrossTerms(angle_deg=0.0 if not at90 else 90.0, equation="3.23" if at90 else "3.22",
                      direct="rr" if at90 else "ss", cxy=d.cxy, cyx=d.cyx, c_direct=c_direct,
                      vanish=vanish, reduced_error=err, film=rotor.film)


def _cross_finding(ct: CrossTerms) -> Finding:
    values = dict(angle_deg=ct.angle_deg, equation=ct.equation, direct=ct.direct, cxy=ct.cxy,
                  cyx=ct.cyx, reduced_error=ct.reduced_error, film=ct.film)
    return _note("cross-terms-vanish", **values) if ct.vanish else \
        _warning("cross-terms-do-not-vanish", **values)


def channel_name(i: int, j: int, p: int, m: int) -> str:
    """T_ij as the thesis writes it (eq. 3.19), 1-based: ``T32``; ``T12,3`` beyond 9."""
    return f"T{i + 1}{j + 1}" if p < 10 and m < 10 else f"T{i + 1},{j + 1}"


def _channels(C: np.ndarray, numerators: np.ndarray, rotor_states: bool
              ) -> tuple[Channel, ...]:
    eq = {(0, 1): "3.20", (2, 1): "3.21"} if rotor_states else {}
    p, m, _ = numerators.shape
    return tuple(Channel(name=channel_name(i, j, p, m),
                         output=i, input=j, numerator=numerators[i, j],
                         equation=eq.get((i, j)))
                 for i in range(p) for j in range(m))


def _stable(eigenvalues: np.ndarray) -> bool:
    return bool(np.all(np.asarray(eigenvalues).real < 0))


def _polynomials(A: np.ndarray, B: np.ndarray, C: np.ndarray, eig: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Δ(s) and the N_ij(s) of one loop, each coefficient below its rounding level set to 0;
    and the powers of s zeroed in Δ."""
    poly, level, zeroed = fq.characteristic_polynomial(A, eig)
    num = transfer_numerators(A, B, C, poly)
    num = np.where(np.abs(num) <= fq.numerator_levels(A, B, C, poly, level), 0.0, num)
    n = len(poly) - 1
    return poly, num, tuple(int(n - k) for k in np.flatnonzero(zeroed))


def _condition_finding(label: str, cond: np.ndarray, grid: np.ndarray) -> Finding | None:
    worst = float(np.max(cond)) if len(cond) else 1.0
    if worst <= COND_WARNING:
        return None
    singular = not worst * fq.EPS < 1.0
    digits = 0 if singular else int(math.floor(-math.log10(worst * fq.EPS)))
    return _warning("ill-conditioned", loop=label, omega=float(grid[int(np.argmax(cond))]),
                    cond=worst, digits=digits, singular=singular)


def freq(ctx: Context) -> Freq:
    """FREQ (:func:`_freq`); arithmetic that cannot be done in doubles (a system at the edge
    of the floats) stops the run with a :class:`StageError` naming it, never a traceback."""
    try:
        return _freq(ctx)
    except (ValueError, ZeroDivisionError, OverflowError, FloatingPointError) as e:
        raise StageError("FREQ", "not-in-double-precision", error=type(e).__name__,
                         reason=str(e)) from None


def _freq(ctx: Context) -> Freq:
    """FREQ: G(jω) open and closed loop on a log grid, T_ij, Δ(s), the resonances and, for a
    rotor with ``unbalance``, the unbalance response (eq. 3.17–3.23, §3.2.1).

    The grid is the model's ``freq = { from, to, points }`` or, by default, a decade below the
    slowest to a decade above the fastest mode of either loop that is not at zero
    (:func:`default_grid`, :func:`thesis1.frequency.zero_modes`), with each resonance's peak
    and half-power frequencies added so that the curves pass through their peaks.
    """
    system = ctx.system
    A, B, K = system.A, system.B, ctx.get(Gain).K
    Acl = A + B @ K
    n, m = B.shape
    C = system.C if system.C is not None else np.eye(n)
    with np.errstate(all="ignore"):
        eig_open, eig_closed = np.linalg.eigvals(A), np.linalg.eigvals(Acl)
    if not (np.all(np.isfinite(eig_open)) and np.all(np.isfinite(eig_closed))):
        raise StageError("FREQ", "not-finite")
    modes = np.concatenate([eig_open, eig_closed])
    at_zero = np.concatenate([fq.zero_modes(eig_open, A), fq.zero_modes(eig_closed, Acl)])
    grid, kind = _grid(getattr(ctx.model, "freq", None), modes[~at_zero])
    warnings: list[Finding] = []
    notes: list[Finding] = []
    if kind == "default" and at_zero.any():
        notes.append(_note("grid-without-zero-modes", count=int(at_zero.sum()),
                           largest=float(np.max(np.abs(modes[at_zero]))), start=float(grid[0])))
    loops = [_Loop(A, B, C, grid, eig_open), _Loop(Acl, B, C, grid, eig_closed)]
    if kind == "default":          # the curves pass through every peak (and its half-power)
        extra = [w for lp in loops for _, _, w, _ in lp.peaks]
        extra += [lam.imag + d * abs(lam.real) for lam in modes if lam.imag > 0 for d in (-1, 1)]
        grid = _with_points(grid, extra)
    (G_open, cond_open), (G_closed, cond_closed) = (lp.on(grid) for lp in loops)
    poly_open, num_open, zeroed_open = _polynomials(A, B, C, eig_open)
    poly_closed, num_closed, zeroed_closed = _polynomials(Acl, B, C, eig_closed)
    poly_err = _polynomial_error(num_open, poly_open, grid, G_open)
    if not poly_err <= 1e-6:
        warnings.append(_warning("polynomial-error", error=poly_err, states=n))
    names = [[channel_name(i, j, C.shape[0], m) for j in range(m)] for i in range(C.shape[0])]
    G_at = loops[1].red(np.array([w for _, _, w, _ in loops[0].peaks]))[0]
    peaks = tuple(Peak(names[i][j], i, j, w, mv, float(np.abs(G_at[i, j, k])))
                  for k, (i, j, w, mv) in enumerate(loops[0].peaks))
    closed_peaks = tuple(Peak(names[i][j], i, j, w, mv, mv) for i, j, w, mv in loops[1].peaks)
    for loop, lp, powers in (("open", loops[0], zeroed_open), ("closed", loops[1], zeroed_closed)):
        if powers:
            notes.append(_note("coefficients-at-rounding-level", loop=loop, powers=powers))
        if lp.lost:
            notes.append(_note("unconfirmed-maxima", loop=loop, count=lp.lost))
    warnings += [f for f in (_condition_finding("A", cond_open, grid),
                             _condition_finding("A + B K", cond_closed, grid)) if f is not None]
    if kind == "model":
        warnings += _missed_peak(peaks, grid, G_open)
    cross = _cross_terms(ctx, grid, G_open)
    ub = getattr(ctx.model, "unbalance", None)
    _stability(ctx, eig_open, eig_closed, ub, cross, notes, warnings)
    unb = None
    if ub is not None and system.damping is not None and system.scaling is not None:
        warnings.append(_warning("unbalance-nondimensional"))
    elif ub is not None and system.damping is not None:
        unb = _unbalance(system, A, B, K, ub, grid, eig_open, eig_closed)
    rotor_states = system.C is None and system.damping is not None
    return Freq(omega=grid, output_labels=tuple(system.state_labels) if system.C is None else
                tuple(f"y{i + 1}" for i in range(C.shape[0])),
                input_labels=("U_x", "U_y") if system.damping is not None and m == 2 else
                tuple(f"u{j + 1}" for j in range(m)),
                output_units=tuple(system.state_units) if system.C is None else
                ("",) * C.shape[0], input_units=tuple(system.input_units),
                C=C, open_loop=G_open, closed_loop=G_closed,
                characteristic_polynomial=poly_open, closed_polynomial=poly_closed,
                channels=_channels(C, num_open, rotor_states),
                closed_channels=_channels(C, num_closed, rotor_states),
                peaks=peaks, closed_peaks=closed_peaks,
                condition_open=float(np.max(cond_open)),
                condition_closed=float(np.max(cond_closed)),
                condition_omega=(float(grid[int(np.argmax(cond_open))]),
                                 float(grid[int(np.argmax(cond_closed))])),
                polynomial_error=poly_err, grid=kind, cross_terms=cross, unbalance=unb,
                warnings=tuple(warnings), notes=tuple(notes),
                zero_modes=int(at_zero.sum()), characteristic_zeroed=zeroed_open,
                closed_zeroed=zeroed_closed, unconfirmed=(loops[0].lost, loops[1].lost))


class _Loop:
    """One loop's reduction, its evaluation on the grid packed around its modes, and its
    confirmed resonances (:func:`thesis1.frequency.resonances`)."""

    def __init__(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, grid: np.ndarray,
                 eig: np.ndarray) -> None:
        self.red = fq.reduce(A, B, C)
        self.dense = fq.dense_grid(grid, eig)
        self.evaluated = self.red.evaluate(self.dense)
        self.peaks, self.lost = fq.resonances(self.red, A, B, C, self.dense, self.evaluated)

    def on(self, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """G and κ on the final grid, from the evaluation already made where it has them."""
        return fq.on_grid(self.red, grid, self.dense, *self.evaluated[:2])


def _polynomial_error(num: np.ndarray, poly: np.ndarray, grid: np.ndarray,
                      G: np.ndarray) -> float:
    """max |N/Δ − G| / max |G| over the grid (a point where G is singular left out)."""
    with np.errstate(all="ignore"), _warnings.catch_warnings():
        _warnings.simplefilter("ignore", RuntimeWarning)        # all-NaN columns (singular ω)
        rebuilt = fq.rational_jw(num, poly, grid)
        scale = np.nanmax(np.abs(G), axis=(0, 1))
        return float(np.nanmax(np.abs(rebuilt - G) / scale)) if G.size else 0.0


def _missed_peak(peaks: tuple[Peak, ...], grid: np.ndarray, G: np.ndarray) -> list[Finding]:
    """A model grid that steps over a resonance by more than 1 dB (the first one)."""
    for p in peaks:
        k = np.searchsorted(grid, p.omega)
        best = float(np.max(np.abs(G[p.output, p.input, max(0, k - 1):k + 1])))
        if best > 0 and 20 * math.log10(p.magnitude_open / best) > 1.0:
            return [_warning("grid-misses-peak", channel=p.channel, omega=p.omega,
                             db=20 * math.log10(p.magnitude_open / best))]
    return []


def _stability(ctx: Context, eig_open: np.ndarray, eig_closed: np.ndarray, ub: Any,
               cross: CrossTerms | None, notes: list[Finding],
               warnings: list[Finding]) -> None:
    """The observer's, the loops' stability and the cross terms' findings."""
    if "OBS" in ctx:
        notes.append(_note("observer-separation"))
    if not _stable(eig_open):
        notes.append(_note("open-loop-not-stable", real=float(np.max(eig_open.real))))
        if ub is not None:
            warnings.append(_warning("no-open-loop-orbit"))
    if not _stable(eig_closed):
        warnings.append(_warning("closed-loop-not-stable", real=float(np.max(eig_closed.real))))
    if cross is not None:
        (notes if cross.vanish else warnings).append(_cross_finding(cross))


def _unbalance(system: Any, A: np.ndarray, B: np.ndarray, K: np.ndarray, ub: Any,
               grid: np.ndarray, eig_open: np.ndarray, eig_closed: np.ndarray) -> Unbalance:
    """The unbalance orbit on its speeds (FREQ's grid by default) and its peaks."""
    speeds = grid if ub.speeds is None else np.geomspace(ub.speeds.start, ub.speeds.stop,
                                                         ub.speeds.points)
    xy = (system.state_labels.index("x"), system.state_labels.index("y"))
    me = ub.mass_eccentricity
    amp_o, amp_c, force, _ = unbalance_response(A, B, K, me, speeds, xy)
    pk = fq.unbalance_peaks(A, B, K, me, speeds, eig_open, eig_closed, xy)
    return Unbalance(mass_eccentricity=me, speed=speeds, amplitude_open=amp_o,
                     amplitude_closed=amp_c, force=force, peak_open=pk.open,
                     peak_open_speed=pk.open_speed, peak_closed=pk.closed,
                     peak_closed_speed=pk.closed_speed, force_peak=pk.force,
                     force_peak_speed=pk.force_speed, closed_at_open_peak=pk.closed_at_open_peak,
                     open_loop_stable=_stable(eig_open), closed_loop_stable=_stable(eig_closed))
