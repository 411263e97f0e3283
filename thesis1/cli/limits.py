"""What a batch run may hold: the trace values of every model and pole set, checked before
anything runs (``thesis1 run``; bad input, exit 2).  (Moved here from ``present/files.py``:
a presenter is handed runs and limits, it neither builds a System nor refuses a model.)"""

from __future__ import annotations

from typing import Any, Iterable

from ..model.errors import ModelError
from ..stages import system_of

__all__ = ["MAX_SAMPLE_VALUES", "sample_values", "check_output_size"]

#: The largest number of trace values (RUN1 steps × n + RUN2 steps × (n + m), over every pole
#: set of every model run at once) thesis1 accepts: 5·10⁷ numbers, 400 MB as float64.  The
#: outputs are streamed, so a run peaks at about twice its traces (benchmarks/bench_memory.py).
MAX_SAMPLE_VALUES = 50_000_000


def sample_values(model: Any) -> tuple[int, int, int, int, int]:
    """(values, RUN1 steps, RUN2 steps, n, m) of one model: ``values`` = (RUN1 steps × n +
    RUN2 steps × (n + m)) × its pole sets — the numbers its traces hold."""
    system = system_of(model)
    n, m = system.A.shape[0], system.B.shape[1]
    s1 = system.run1.steps if model.run1.steps is None else model.run1.steps
    s2 = system.run2.steps if model.run2.steps is None else model.run2.steps
    return (s1 * n + s2 * (n + m)) * len(model.pole_sets), s1, s2, n, m


def check_output_size(models: Iterable[Any], path: str | None = None) -> None:
    """Refuse (`ModelError`, exit 2) models whose traces would hold more than
    :data:`MAX_SAMPLE_VALUES` numbers together — before anything runs or is written."""
    total = 0
    for model in models:
        values, s1, s2, n, m = sample_values(model)
        total += values
        if total <= MAX_SAMPLE_VALUES:
            continue
        field = "run2.steps" if s2 * (n + m) >= s1 * n else "run1.steps"
        if values > MAX_SAMPLE_VALUES:
            sets = len(model.pole_sets)
            what = (f"{s1} RUN1 steps × n = {n} + {s2} RUN2 steps × (n + m) = {n + m}"
                    + (f", × {sets} pole sets" if sets > 1 else "")
                    + f": {values:,} trace values")
        else:
            what = f"with this model the traces hold {total:,} values"
        raise ModelError(f"{what}, more than the {MAX_SAMPLE_VALUES:,} one run may hold; "
                         f"lower steps (raise dt) or run fewer models (--model)",
                         path=path, model=model.name, field=field)
