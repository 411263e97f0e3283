"""Every set of named choices a model (and the engine) takes, declared once.

The bottom of thesis1's import graph, with no imports at all: the schema
(:mod:`thesis1.model.schema`) builds its ``"choice"`` keys from these tuples, the engine
(:mod:`thesis1.canonical`, :mod:`thesis1.placement`) checks its arguments against them, and the
command line offers them (``--method``, ``--desired-form``) without loading numpy.  The first
entry of each is the default.  :mod:`thesis1.model` exports them; import them from there unless
the importer sits below the model layer.
"""

from __future__ import annotations

__all__ = ["METHODS", "DESIRED_FORMS", "SELECTIONS", "FILMS", "ANGLE_UNITS", "CONVENTIONS",
           "DIRECT_OBJECTIVES", "STATES"]

#: The pole-placement methods, in the order the comparison lists them (``method``).
METHODS: tuple[str, ...] = ("luenberger", "ackermann", "direct", "modal", "robust", "output",
                            "lqr")
#: DEIG's desired closed loop: one companion block, or blocks of the controllability indices.
DESIRED_FORMS: tuple[str, ...] = ("companion", "blocks")
#: The crate search's order in COM (``selection``): row by row (Scheme III) or input by input.
SELECTIONS: tuple[str, ...] = ("rows", "columns")
#: The squeeze film of a rotor model: the π film (eq. 3.2) or the 2π film (eq. 3.5).
FILMS: tuple[str, ...] = ("pi", "2pi")
#: The unit of a rotor's attitude angle (THESIS1 passed it to COS/SIN: radians).
ANGLE_UNITS: tuple[str, ...] = ("deg", "rad")
#: The sign GAIN also shows K in: the thesis's u = K x + v, or the lecture's u = −K x.
CONVENTIONS: tuple[str, ...] = ("thesis", "lecture")
#: What the direct method's choose_q minimises: ‖K‖ or κ(V) of A + B K.
DIRECT_OBJECTIVES: tuple[str, ...] = ("norm", "condition")
#: The states of a rotor: THESIS1's physical ones, or the non-dimensional ones of eq. 3.14.
STATES: tuple[str, ...] = ("physical", "nondimensional")
