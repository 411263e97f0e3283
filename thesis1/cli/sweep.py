"""``thesis1 sweep FILE``: open-loop eigenvalues against one bearing parameter."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of ``thesis1 sweep``."""
    p.description = ("The open-loop eigenvalues (and their ζ) of a rotor model against one "
                     "INTER parameter 1–8.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", required=True, metavar="NAME")
    p.add_argument("--param", required=True, metavar="P",
                   help="land_length, radius, clearance, attitude_angle, eccentricity, "
                        "spring_stiffness, mass or viscosity")
    p.add_argument("--from", dest="start", type=float, required=True, metavar="X")
    p.add_argument("--to", dest="stop", type=float, required=True, metavar="Y")
    p.add_argument("--steps", type=int, default=50, metavar="N")
    p.add_argument("--log", action="store_true", help="space the values logarithmically")
    p.add_argument("--format", choices=("text", "json"), default="text")


def handle(args) -> int:
    """Load the model and sweep (a `ModelError` is turned into exit 2 by the caller)."""
    from ..analysis.sweep import sweep_command
    from .common import load

    models = load(args.file, [args.model])
    return sweep_command(models[0], args)
