"""The output folder's pieces, and the trace cap.

The jobs are in modules of their own: the names (:mod:`thesis1.present.names`: a stem per run,
unique in the set, cut in linear time), the traces as CSV (:mod:`thesis1.present.trace_csv`),
what a run writes (:mod:`thesis1.present.outputs`) and the file-system protocol that makes a
set whole (:mod:`thesis1.output_set`: a folder ``DIR/<stamp>/`` renamed into place, named by
the plain file ``DIR/latest``).  This module re-exports them and gives the callers one import.
Runs are reported and written as they finish (nothing of an earlier run is held), so a batch
peaks at the fixed cost plus about twice the largest run's traces
(benchmarks/bench_memory.py).  The cap on what one run may hold is checked before anything
runs, by the CLI (:mod:`thesis1.cli.limits`): a presenter is handed runs and limits.
"""

from __future__ import annotations

from ..io import atomic_write
from ..output_set import LATEST, PointerError, latest_set, read_latest
from .names import run_stems, slug, stem_table
from .outputs import (MANIFEST, REPORT, RESULTS, OutputError, SetWriter, what_dir_holds,
                      write_outputs)
from .trace_csv import write_trace_csv

__all__ = ["REPORT", "RESULTS", "MANIFEST", "LATEST", "OutputError", "PointerError",
           "SetWriter", "slug", "run_stems", "stem_table", "atomic_write", "write_trace_csv",
           "write_outputs", "what_dir_holds", "latest_set", "read_latest"]
