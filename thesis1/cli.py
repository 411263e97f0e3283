"""The ``thesis1`` command: arguments and exit codes.

    thesis1 [FILE] [--model NAME]          the terminal app (THESIS1's INTER menu and stages)
    thesis1 run FILE [--model NAME ...] [--format text|json] [--out DIR]
    thesis1 models FILE
    thesis1 compare FILE [--model NAME ...] [--format text|json]
    thesis1 sweep FILE --model NAME --param P --from X --to Y [--steps N] [--log]

Exit status: 0 when every run passed COE's check, 1 when one failed it, 2 for bad input (one
line on stderr naming the file, the model and the field).  Nothing numeric is imported until a
command needs it, so ``thesis1 --help`` is instant; batch commands never import textual.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2

COMMANDS = ("run", "models", "compare", "sweep")

DESCRIPTION = """\
thesis1 — THESIS1 (1988): state-feedback pole placement for a rigid rotor on squeeze-film
bearings by the multi-input controllable companion form, for any (A, B).

commands:
  thesis1 [FILE] [--model NAME]   open the terminal app (default FILE: the bundled models)
  thesis1 run FILE                run every stage (ABMAT … RUN2) in batch, text or JSON
  thesis1 models FILE             list the models of a file
  thesis1 compare FILE            compare the pole-placement methods on each model
  thesis1 sweep FILE ...          open-loop eigenvalues against a bearing parameter

`thesis1 COMMAND --help` describes a command."""


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 and a one-line message for bad arguments."""

    def error(self, message: str):  # noqa: D401
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {message}\n")


def _app_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="thesis1", description=DESCRIPTION,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", nargs="?", help="models file (TOML); default: the bundled "
                                           "data/models.toml")
    p.add_argument("--model", help="open on this model")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    return p


def _run_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="thesis1 run", description="Run THESIS1's stages on every model and pole "
                "set of FILE and print the results stage by stage (text) or as one JSON "
                "document.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", action="append", default=[], metavar="NAME",
                   help="only this model (repeatable)")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.add_argument("--out", metavar="DIR", help="also write the report (text, JSON), the traces "
                   "(CSV) and, for models with plotter output on, the plots into DIR")
    p.add_argument("--method", help="pole-placement method for every model (see `thesis1 "
                   "compare`); default: each model's own, else luenberger")
    p.add_argument("--no-plots", action="store_true",
                   help="leave the plots out of the text output")
    return p


def _models_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="thesis1 models", description="List the models of FILE.")
    p.add_argument("file", help="models file (TOML)")
    return p


def _compare_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="thesis1 compare", description="Every pole-placement method that applies, "
                "side by side on each model: K, ‖K‖, pole error, κ(V), peak effort, settling.")
    p.add_argument("file", help="models file (TOML)")
    p.add_argument("--model", action="append", default=[], metavar="NAME")
    p.add_argument("--pole-set", type=int, default=1, metavar="N")
    p.add_argument("--format", choices=("text", "json"), default="text")
    return p


def _sweep_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="thesis1 sweep", description="The open-loop eigenvalues (and their ζ) of a "
                "rotor model against one INTER parameter 1–8.")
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
    return p


def _fail(message: str) -> int:
    print(f"thesis1: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT


def _load(path: str, names: Sequence[str] = ()):
    from .models import load_models, select_models

    models = load_models(path)
    return select_models(models, names, path)


def _check_out_dir(out: str) -> None:
    """Refuse an --out folder that cannot be written, before anything runs."""
    import os
    import tempfile
    from pathlib import Path

    from .models import ModelError

    p = Path(out)
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=p, prefix=".thesis1-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise ModelError(f"cannot write there: {e.strerror or e}", field=f"--out {out}") \
            from None


def cmd_run(args) -> int:
    from .models import ModelError

    try:
        models = _load(args.file, args.model)
        if args.method is not None:
            from .models import METHODS, did_you_mean

            if args.method not in METHODS:
                raise ModelError(f"expected one of {', '.join(METHODS)}, got "
                                 f"{args.method!r}{did_you_mean(args.method, METHODS)}",
                                 field="--method")
            if args.method == "ackermann":
                wide = next((m for m in models if m.m > 1), None)
                if wide is not None:
                    raise ModelError(f"ackermann is single-input only and this model has "
                                     f"m = {wide.m} inputs; use --method direct (K = q p) "
                                     f"or select single-input models with --model",
                                     path=args.file, model=wide.name, field="--method")
            models = [m.with_values(method=args.method) for m in models]
        if args.out:
            _check_out_dir(args.out)
    except ModelError as e:
        return _fail(str(e))
    from . import report
    from .stages import run_all

    runs = run_all(models)
    if args.format == "json":
        text = report.dumps(report.json_document(runs, args.file))
    else:
        text = report.text_report(runs, plots=False if args.no_plots else None)
    if args.out:
        try:
            written = report.write_outputs(runs, args.out, args.file)
        except OSError as e:
            return _fail(f"--out {args.out}: cannot write: {e.strerror or e}")
        for p in written:
            print(f"wrote {p}", file=sys.stderr)
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        pass
    return EXIT_OK if all(r.ok for r in runs) else EXIT_FAILED


def cmd_models(args) -> int:
    from .models import ModelError

    try:
        models = _load(args.file)
    except ModelError as e:
        return _fail(str(e))
    print(f"{'name':<20} {'kind':<7} {'n':>2} {'m':>2} {'pole sets':>9}  description")
    for m in models:
        kind = "rotor" if m.is_rotor else "system"
        print(f"{m.name:<20} {kind:<7} {m.n:>2} {m.m:>2} {len(m.pole_sets):>9}  "
              f"{m.description}")
    return EXIT_OK


def cmd_compare(args) -> int:
    from .models import ModelError

    try:
        models = _load(args.file, args.model)
        from .methods.compare import compare_command
    except ModelError as e:
        return _fail(str(e))
    except ImportError:
        return _fail("compare: the methods module is not available in this build")
    return compare_command(models, args)


def cmd_sweep(args) -> int:
    from .models import ModelError

    try:
        models = _load(args.file, [args.model])
        from .sweep import sweep_command
    except ModelError as e:
        return _fail(str(e))
    except ImportError:
        return _fail("sweep: not available in this build")
    return sweep_command(models[0], args)


def cmd_app(args) -> int:
    from .models import ModelError, bundled_models_path

    path = args.file or str(bundled_models_path())
    try:
        models = _load(path)
        if args.model:
            from .models import select_models

            select_models(models, [args.model], path)
    except ModelError as e:
        return _fail(str(e))
    if not sys.stdout.isatty() and not sys.stdin.isatty():
        return _fail("the app needs a terminal; for batch output use `thesis1 run FILE`")
    from .app.main import Thesis1App

    Thesis1App(path, models, model_name=args.model).run()
    return EXIT_OK


def _glue_negative_values(args: list[str]) -> list[str]:
    """``--from -1e-3`` → ``--from=-1e-3``: argparse takes "-1e-3" for an option."""
    out: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("--from", "--to") and i + 1 < len(args) and args[i + 1].startswith("-"):
            try:
                float(args[i + 1])
            except ValueError:
                pass
            else:
                out.append(f"{a}={args[i + 1]}")
                i += 2
                continue
        out.append(a)
        i += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in COMMANDS:
        command, rest = argv[0], _glue_negative_values(argv[1:])
        parser = {"run": _run_parser, "models": _models_parser, "compare": _compare_parser,
                  "sweep": _sweep_parser}[command]()
        args = parser.parse_args(rest)
        handler = {"run": cmd_run, "models": cmd_models, "compare": cmd_compare,
                   "sweep": cmd_sweep}[command]
    else:
        args = _app_parser().parse_args(argv)
        if args.version:
            from . import __version__

            print(f"thesis1 {__version__}")
            return EXIT_OK
        handler = cmd_app
    try:
        return handler(args)
    except KeyboardInterrupt:
        print("thesis1: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
