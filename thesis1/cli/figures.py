"""``thesis1 figures [FILE] [--out DIR]``: every figure of the thesis's chapter 4."""

from __future__ import annotations


def add_arguments(p) -> None:
    """The options of ``thesis1 figures``."""
    p.description = ("Draw every figure of the thesis's chapter 4 with its caption: "
                     "Fig. 4.1.1 (eigenvalues of Models I–IV), Figs. 4.1.2–4.1.9 (free "
                     "responses of Models I–IV, x and y directions), Figs. 4.1.10–4.1.13 "
                     "(Model III's closed loop, x and y, both pole sets).  Written as text and "
                     "HTML, and as SVG and PNG when matplotlib is installed "
                     "(pip install 'thesis1[figures]'), with an index.html.")
    p.add_argument("file", nargs="?", help="models file (TOML) with models I, II, III and IV; "
                                           "default: the bundled data/models.toml")
    p.add_argument("--out", default="figures", metavar="DIR",
                   help="folder to write the figures into (default: ./figures)")


def handle(args) -> int:
    """Check the file and --out, draw, write; exit 0, or 1 when a run a figure draws failed
    its check (the figure is written all the same, its note says why)."""
    from ..model import bundled_models_path
    from .common import check_out_dir, load
    from .errors import EXIT_FAILED, EXIT_OK, ResourceError, emit, note

    path = args.file or str(bundled_models_path())
    models = load(path)
    from ..analysis.chapter4 import chapter4_runs
    from ..present.figures import chapter4_figures, figure_kinds, write_figures

    figures = chapter4_figures(chapter4_runs(models, path))   # bad input: FigureError (exit 2)
    check_out_dir(args.out)
    kinds = figure_kinds()
    from .progress import progress

    try:               # about 20 s (a minute or more with matplotlib): a bar on a terminal
        with progress(len(figures) * len(kinds) + 1, "figures") as bar:
            write_figures(figures, args.out, kinds, advance=bar.advance)
    except OSError as e:
        raise ResourceError(f"--out {args.out}: cannot write: {e.strerror or e}") from None
    suffix = "{" + ",".join(kinds) + "}"
    lines = [f"{fig.heading}\n    {args.out}/{fig.stem}.{suffix}"
             + "".join(f"\n    note: {n}" for n in fig.notes) for fig in figures]
    emit("\n".join(lines) + f"\nindex: {args.out}/index.html\n")
    if "svg" not in kinds:
        note("thesis1: SVG and PNG need matplotlib: pip install 'thesis1[figures]'")
    return EXIT_OK if all(f.ok for f in figures) else EXIT_FAILED
