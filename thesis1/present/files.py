"""The output folder's pieces, and the trace cap.

The jobs are in modules of their own: the names (:mod:`thesis1.present.names`: a stem per run,
unique in the set, cut in linear time), the traces as CSV (:mod:`thesis1.present.trace_csv`)
and the set writer (:mod:`thesis1.present.outset`: whole sets under any signal, SIGKILL
included, switched in by one rename of ``DIR/current``).  This module re-exports them and
holds the cap on what one run may hold:

* **Bounded memory**: runs are reported and written as they finish (nothing of an earlier run
  is held), so a batch peaks at the fixed cost plus about twice the largest run's traces
  (benchmarks/bench_memory.py); :func:`check_output_size` refuses, before anything runs, a run
  whose traces would hold more than :data:`MAX_SAMPLE_VALUES` numbers.
"""

from __future__ import annotations

from typing import Any, Iterable

from ..io import atomic_write
from .names import run_stems, slug, stem_table
from .outset import (CURRENT, MANIFEST, REPORT, RESULTS, SETS, OutputError, SetWriter,
                     current_set, what_dir_holds, write_outputs)
from .trace_csv import write_trace_csv

__all__ = ["REPORT", "RESULTS", "MANIFEST", "SETS", "CURRENT", "MAX_SAMPLE_VALUES",
           "OutputError", "SetWriter", "slug", "run_stems", "stem_table", "atomic_write",
           "write_trace_csv", "write_outputs", "check_output_size", "check_sweep_size",
           "sample_values",
           "what_dir_holds", "current_set"]

#: The largest number of trace values one run may hold (RUN1 steps × n + RUN2 steps × (n + m)
#: of one model and pole set; ``compare`` counts every method it runs on the model): 5·10⁷
#: numbers, 400 MB as float64.  Runs are written as they finish and the outputs are streamed,
#: so a batch peaks at about twice its largest run's traces (benchmarks/bench_memory.py).
MAX_SAMPLE_VALUES = 50_000_000


# -- how much a run would hold -----------------------------------------------------------------

def sample_values(model: Any) -> tuple[int, int, int, int, int]:
    """(values, RUN1 steps, RUN2 steps, n, m) of one run of ``model``: ``values`` = RUN1 steps
    × n + RUN2 steps × (n + m) — the numbers the traces of one pole set hold."""
    from ..stages import system_of

    system = system_of(model)
    n, m = system.A.shape[0], system.B.shape[1]
    s1 = system.run1.steps if model.run1.steps is None else model.run1.steps
    s2 = system.run2.steps if model.run2.steps is None else model.run2.steps
    return s1 * n + s2 * (n + m), s1, s2, n, m


def check_output_size(models: Iterable[Any], path: str | None = None) -> None:
    """Refuse (`ModelError`, exit 2) the first model one run of which (one pole set) would
    hold more than :data:`MAX_SAMPLE_VALUES` trace numbers — before anything runs or is
    written.  Runs are written as they finish, so the number of models does not count."""
    from ..model import ModelError

    for model in models:
        values, s1, s2, n, m = sample_values(model)
        if values <= MAX_SAMPLE_VALUES:
            continue
        field = "run2.steps" if s2 * (n + m) >= s1 * n else "run1.steps"
        raise ModelError(f"{s1} RUN1 steps × n = {n} + {s2} RUN2 steps × (n + m) = {n + m}: "
                         f"{values:,} trace values, more than the {MAX_SAMPLE_VALUES:,} one "
                         f"run may hold; lower steps (raise dt)",
                         path=path, model=model.name, field=field)


def check_sweep_size(model: Any, count: int, path: str | None = None,
                     field: str = "--steps") -> None:
    """Refuse (`ModelError`, exit 2) a sweep of ``count`` values whose eigenvalues (``count``
    × n complex numbers, two values each) would pass :data:`MAX_SAMPLE_VALUES`."""
    from ..model import ModelError

    n = model.n
    values = 2 * count * n
    if values > MAX_SAMPLE_VALUES:
        raise ModelError(f"{count:,} values × n = {n} eigenvalues: {values:,} numbers, more "
                         f"than the {MAX_SAMPLE_VALUES:,} one run may hold; lower --steps",
                         path=path, model=model.name, field=field)
