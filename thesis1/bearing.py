"""The squeeze-film bearing: oil-film damping coefficients, their rotation, and A, B (ABMAT).

Chapter 3 of the thesis.  The coefficients are computed as THESIS1's ABMAT computes them, which
is eq. 3.2 with two printing errors of the thesis corrected by its own eq. 3.4 (the direct term
is 1 + 2ε², not (1 + 2ε)²; the cross term is 4ε/(1 − ε²)², not πε/(1 − ε²)²).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["DampingCoefficients", "polar_coefficients", "rotate", "damping_coefficients",
           "state_matrices", "stacked_state_matrices", "ROTOR_ARRAY_FIELDS"]


@dataclass(frozen=True)
class DampingCoefficients:
    """Linearised squeeze-film damping, in the local r–s axes and the fixed x–y axes (N s/m)."""

    crr: float
    crs: float
    csr: float
    css: float
    cxx: float
    cxy: float
    cyx: float
    cyy: float

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in ("crr", "crs", "csr", "css",
                                               "cxx", "cxy", "cyx", "cyy")}


def polar_coefficients(land_length: float, radius: float, clearance: float, viscosity: float,
                       eccentricity: float, film: str = "pi") -> tuple[float, float, float, float]:
    """Damping in the local r–s axes: (c_rr, c_rs, c_sr, c_ss).

    ``film="pi"``: the 180° (π) film of eq. 3.2, as ABMAT codes it::

        c_rr = ηl³R/(2c³) · π(1 + 2ε²)/(1 − ε²)^{5/2}
        c_rs = c_sr = ηl³R/(2c³) · 4ε/(1 − ε²)²
        c_ss = ηl³R/(2c³) · π/(1 − ε²)^{3/2}

    ``film="2pi"``: the full 360° film of eq. 3.5 — no cross terms, direct terms doubled.
    """
    e2 = eccentricity ** 2
    scale = viscosity * land_length ** 3 * radius / (2 * clearance ** 3)
    crr = scale * math.pi * (1 + 2 * e2) / (1 - e2) ** 2.5
    css = scale * math.pi / (1 - e2) ** 1.5
    if film == "2pi":
        return 2 * crr, 0.0, 0.0, 2 * css
    crs = scale * 4 * eccentricity / (1 - e2) ** 2
    return crr, crs, crs, css


def rotate(crr: float, crs: float, csr: float, css: float,
           phi: float) -> tuple[float, float, float, float]:
    """The r–s coefficients in the fixed x–y axes, eq. 3.12 (φ in radians): (c_xx, c_xy, c_yx, c_yy).

    THESIS1 sets c_yx = c_xy; with c_rs = c_sr (both films) eq. 3.12 gives the same.
    """
    c, s = math.cos(phi), math.sin(phi)
    cxx = crr * c * c + css * s * s - (csr + crs) * c * s
    cxy = crs * c * c - csr * s * s + (crr - css) * c * s
    cyx = csr * c * c - crs * s * s + (crr - css) * c * s
    cyy = css * c * c + crr * s * s + (crs + csr) * c * s
    return cxx, cxy, cyx, cyy


def damping_coefficients(rotor) -> DampingCoefficients:
    """Both sets of damping coefficients for a :class:`thesis1.model.Rotor`."""
    polar = polar_coefficients(rotor.land_length, rotor.radius, rotor.clearance,
                               rotor.viscosity, rotor.eccentricity, rotor.film)
    return DampingCoefficients(*polar, *rotate(*polar, rotor.attitude_angle_rad))


def state_matrices(rotor, damping: DampingCoefficients | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A and B of eq. 4.2 for the states (x, ẋ, y, ẏ) and inputs (U_x, U_y)."""
    d = damping or damping_coefficients(rotor)
    k, M = rotor.spring_stiffness, rotor.mass
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-k / M, -d.cxx / M, 0.0, -d.cxy / M],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, -d.cyx / M, -k / M, -d.cyy / M],
    ])
    B = np.array([[0.0, 0.0], [1.0 / M, 0.0], [0.0, 0.0], [0.0, 1.0 / M]])
    return A, B


#: The rotor fields :func:`stacked_state_matrices` takes as arrays (INTER parameters 1–8).
ROTOR_ARRAY_FIELDS = ("land_length", "radius", "clearance", "attitude_angle", "eccentricity",
                      "spring_stiffness", "mass", "viscosity")


def stacked_state_matrices(rotor, **arrays) -> tuple[np.ndarray, np.ndarray]:
    """A and B of eq. 4.2 for many values of some rotor parameters at once.

    The same arithmetic as :func:`polar_coefficients` (eq. 3.2, or eq. 3.5 for the 2π film),
    :func:`rotate` (eq. 3.12) and :func:`state_matrices`, on numpy arrays: every INTER field
    given in ``arrays`` takes those values (broadcast together), the others are the rotor's.

    Parameters
    ----------
    rotor : thesis1.model.Rotor
        The fixed parameters, its ``film`` and its ``angle_unit`` (an ``attitude_angle``
        array is in that unit, as the rotor's own value is).
    **arrays : array_like
        Field name (one of :data:`ROTOR_ARRAY_FIELDS`) → values.

    Returns
    -------
    A : (N, 4, 4) float array
        One state matrix per value (N = the broadcast size; 1 with no arrays).
    B : (N, 4, 2) float array
        The input matrices (they depend on the mass only).

    Notes
    -----
    No check is made: a value that makes an entry overflow gives inf or nan there, as the
    scalar functions would raise; callers validate (:mod:`thesis1.analysis.sweep`).
    """
    unknown = sorted(set(arrays) - set(ROTOR_ARRAY_FIELDS))
    if unknown:
        raise TypeError(f"not a rotor array field: {', '.join(unknown)}")
    v = {k: np.asarray(arrays.get(k, getattr(rotor, k)), dtype=float)
         for k in ROTOR_ARRAY_FIELDS}
    shape = np.broadcast_shapes(*(a.shape for a in v.values()))
    v = {k: np.broadcast_to(a, shape).reshape(-1) for k, a in v.items()}
    N = v["clearance"].shape[0]
    eps = v["eccentricity"]
    e2 = eps ** 2
    scale = v["viscosity"] * v["land_length"] ** 3 * v["radius"] / (2 * v["clearance"] ** 3)
    crr = scale * math.pi * (1 + 2 * e2) / (1 - e2) ** 2.5           # eq. 3.2
    css = scale * math.pi / (1 - e2) ** 1.5
    if rotor.film == "2pi":                                           # eq. 3.5
        crr, css, crs = 2 * crr, 2 * css, np.zeros(N)
    else:
        crs = scale * 4 * eps / (1 - e2) ** 2
    csr = crs
    phi = v["attitude_angle"]
    if rotor.angle_unit != "rad":
        phi = phi * (math.pi / 180.0)                                 # as math.radians
    c, s = np.cos(phi), np.sin(phi)                                   # eq. 3.12
    cxx = crr * c * c + css * s * s - (csr + crs) * c * s
    cxy = crs * c * c - csr * s * s + (crr - css) * c * s
    cyx = csr * c * c - crs * s * s + (crr - css) * c * s
    cyy = css * c * c + crr * s * s + (crs + csr) * c * s
    k, M = v["spring_stiffness"], v["mass"]
    A = np.zeros((N, 4, 4))                                           # eq. 4.2
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -k / M
    A[:, 1, 1] = -cxx / M
    A[:, 1, 3] = -cxy / M
    A[:, 2, 3] = 1.0
    A[:, 3, 1] = -cyx / M
    A[:, 3, 2] = -k / M
    A[:, 3, 3] = -cyy / M
    B = np.zeros((N, 4, 2))
    B[:, 1, 0] = 1.0 / M
    B[:, 3, 1] = 1.0 / M
    return A, B
