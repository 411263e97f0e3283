"""The output folder's pieces, and the trace cap.

The jobs are in modules of their own: the names (:mod:`thesis1.present.names`: a stem per run,
unique in the set, cut in linear time), the traces as CSV (:mod:`thesis1.present.trace_csv`)
and the set writer (:mod:`thesis1.present.outset`: whole sets under any signal, SIGKILL
included, switched in by one rename of ``DIR/current``).  This module re-exports them and
gives the callers one import.  Runs are reported and written as they finish (nothing of an
earlier run is held), so a batch peaks at the fixed cost plus about twice the largest run's
traces (benchmarks/bench_memory.py).  The cap on what one run may hold is checked before
anything runs, by the CLI (:mod:`thesis1.cli.limits`): a presenter is handed runs and limits.
"""

from __future__ import annotations

from ..io import atomic_write
from .names import run_stems, slug, stem_table
from .outset import (CURRENT, MANIFEST, REPORT, RESULTS, SETS, OutputError, SetWriter,
                     current_set, what_dir_holds, write_outputs)
from .trace_csv import write_trace_csv

__all__ = ["REPORT", "RESULTS", "MANIFEST", "SETS", "CURRENT", "OutputError", "SetWriter",
           "slug", "run_stems", "stem_table", "atomic_write", "write_trace_csv",
           "write_outputs", "what_dir_holds", "current_set"]
