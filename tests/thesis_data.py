"""The thesis's own numbers, typed in from its tables (Tables 4.1.1–4.1.3, §4.1.1), and the
hand derivations the tests check thesis1 against — importable by every test module
(``from tests.thesis_data import TABLE_4_1_2``)."""

from __future__ import annotations

import math
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODELS_TOML = ROOT / "data" / "models.toml"

# Table 4.1.1 — land length, radius, clearance, viscosity (the rest is common to all four).
TABLE_4_1_1 = {
    "I": (0.024, 0.0016, 0.000126, 0.103),
    "II": (0.009, 0.09, 0.0004, 0.03),
    "III": (0.024, 0.0016, 0.0009, 0.103),
    "IV": (0.024, 0.0016, 0.000063, 0.103),
}
ATTITUDE, ECCENTRICITY, SPRING, MASS = 45.0, 0.6, 5.0e5, 25.0

# Model III's INTER parameters 1–8 as a models file writes them (the attitude angle in radians,
# as THESIS1's COS/SIN took it): the rotor lines of a [[model]] table.
MODEL_III_ROTOR_TOML = """\
land_length = 0.024
radius = 0.0016
clearance = 0.0009
attitude_angle = 45.0
angle_unit = "rad"
eccentricity = 0.6
spring_stiffness = 5.0e5
mass = 25.0
viscosity = 0.103
"""

# Table 4.1.2 — the dynamic matrices as printed (rows of A).
TABLE_4_1_2 = {
    "I": [[0.00, 1.00, 0.00, 0.00], [-20000.00, -85.532, 0.00, -45.622],
          [0.00, 0.00, 0.00, 1.00], [0.00, -45.622, -20000.00, -423.840]],
    "II": [[0.00, 1.00, 0.00, 0.00], [-20000.00, -2.309, 0.00, -1.232],
           [0.00, 0.00, 0.00, 1.00], [0.00, -1.232, -20000.00, -11.607]],
    "III": [[0.00, 1.00, 0.00, 0.00], [-20000.00, -0.234, 0.00, -0.125],
            [0.00, 0.00, 0.00, 1.00], [0.00, -0.125, -20000.00, -1.179]],
    "IV": [[0.00, 1.00, 0.00, 0.00], [-20000.00, -684.256, 0.00, -364.981],
           [0.00, 0.00, 0.00, 1.00], [0.00, -364.981, -20000.00, -3438.723]],
}

# Table 4.1.3 — open-loop eigenvalues as printed.
TABLE_4_1_3 = {
    "I": [complex(-39.794, 135.706), complex(-39.794, -135.706), -383.652, -52.130],
    "II": [complex(-1.074, 141.417), complex(-1.074, -141.417), complex(-5.883, 141.298),
           complex(-5.883, -141.298)],
    "III": [complex(-0.109, 141.421), complex(-0.109, -141.421), complex(-0.597, 141.420),
            complex(-0.597, -141.420)],
    "IV": [-603.580, -33.135, -3480.518, -5.746],
}

# §4.1.1 — the two desired sets and the gains the thesis prints for Model III.
FIRST_SET = [complex(-1, 0.5), complex(-1, -0.5), -1.25, -1.5]
SECOND_SET = [-2, -3, -4, -5]
K1_PRINTED = [[500000.00, 5.86, 25.00, 3.12], [-339.84, -589.05, 499634.00, 89.26]]
K2_PRINTED = [[500000.00, 5.86, 25.00, 3.12], [-3000.00, -3846.87, 498225.00, -320.05]]


def hand_damping(model: str, phi: float = 45.0):
    """c_xx, c_xy, c_yy recomputed from eq. 3.4's non-dimensional coefficients and eq. 3.12,
    independently of thesis1.bearing (π film; φ in radians as THESIS1 used it)."""
    l, R, c, eta = TABLE_4_1_1[model]
    e = ECCENTRICITY
    scale = math.pi * eta * R * (l / c) ** 3          # eq. 3.3: c_ij = C_ij π η R (l/c)³
    Crr = (1 + 2 * e * e) / (2 * (1 - e * e) ** 2.5)  # eq. 3.4
    Crs = 2 * e / (math.pi * (1 - e * e) ** 2)
    Css = 1 / (2 * (1 - e * e) ** 1.5)
    crr, crs, css = Crr * scale, Crs * scale, Css * scale
    co, si = math.cos(phi), math.sin(phi)
    cxx = crr * co ** 2 + css * si ** 2 - 2 * crs * co * si
    cxy = crs * co ** 2 - crs * si ** 2 + (crr - css) * co * si
    cyy = css * co ** 2 + crr * si ** 2 + 2 * crs * co * si
    return cxx, cxy, cyy




def hand_A_row(model: str) -> list[float]:
    """Row 2 of the dynamic matrix (eq. 4.2), ẍ = −(k_s x + c_xx ẋ + c_xy ẏ)/M, from
    :func:`hand_damping`."""
    cxx, cxy, _ = hand_damping(model)
    return [-SPRING / MASS, -cxx / MASS, 0.0, -cxy / MASS]


def e15_8(x: float) -> str:
    """Fortran's E15.8 written by hand: 0.dddddddd E±ee, right-aligned in 15 characters."""
    if x == 0:
        return "0.00000000E+00".rjust(15)
    mantissa, exponent = f"{abs(x):.7e}".split("e")
    return f"{'-' if x < 0 else ''}0.{mantissa.replace('.', '')}E{int(exponent) + 1:+03d}".rjust(15)


def listing_row(values) -> str:
    """A row of THESIS1's FORMAT(4(1X,E15.8)) after one blank."""
    return " " + "".join(" " + e15_8(v) for v in values)


def toml_matrix(M) -> str:
    """A matrix as a TOML array of rows, every float in its shortest round-trip form."""
    import numpy as np

    return "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]"
                           for row in np.atleast_2d(M)) + "]"


def system_toml(A, B, poles, name: str = "s", **keys) -> str:
    """One ``[[model]]`` table of a general system, as a user would write it; ``keys`` are
    more TOML keys (strings are quoted, numbers written as they are)."""
    def pole(p):
        p = complex(p)
        return repr(p.real) if p.imag == 0 else f'"{p.real!r}{p.imag:+.17g}j"'

    text = (f'[[model]]\nname = "{name}"\nA = {toml_matrix(A)}\nB = {toml_matrix(B)}\n'
            f'poles = [{", ".join(pole(p) for p in poles)}]\n')
    for k, v in keys.items():
        text += f'{k} = "{v}"\n' if isinstance(v, str) else f"{k} = {v!r}\n"
    return text


def system_model(A, B, poles, name: str = "s", **keys):
    """The validated model of :func:`system_toml` (through the same loader as a file)."""
    from thesis1.model import parse_models

    return parse_models(system_toml(A, B, poles, name, **keys), "test.toml")[0]
