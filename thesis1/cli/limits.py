"""What a batch run may hold, checked before anything runs (``thesis1 run``, ``compare``,
``sweep``; bad input, exit 2).  Here in the CLI, not in ``present/``: a presenter is handed runs
and limits, it neither builds a System nor refuses a model."""

from __future__ import annotations

from typing import Any, Iterable

from ..model.errors import ModelError
from ..stages import system_of

__all__ = ["MAX_SAMPLE_VALUES", "sample_values", "check_output_size", "check_sweep_size"]

#: The largest number of trace values one run may hold (RUN1 steps × n + RUN2 steps × (n + m)
#: of one model and pole set; ``compare`` and ``sweep`` apply the same cap to a run): 5·10⁷
#: numbers, 400 MB as float64.  Runs are written as they finish and the outputs are streamed,
#: so a batch peaks at about twice its largest run's traces (benchmarks/bench_memory.py).
MAX_SAMPLE_VALUES = 50_000_000


# -- how much a run would hold -----------------------------------------------------------------

def sample_values(model: Any) -> tuple[int, int, int, int, int]:
    """(values, RUN1 steps, RUN2 steps, n, m) of one run of ``model``: ``values`` = RUN1 steps
    × n + RUN2 steps × (n + m) — the numbers the traces of one pole set hold."""
    system = system_of(model)
    n, m = system.A.shape[0], system.B.shape[1]
    s1 = system.run1.steps if model.run1.steps is None else model.run1.steps
    s2 = system.run2.steps if model.run2.steps is None else model.run2.steps
    return s1 * n + s2 * (n + m), s1, s2, n, m


def check_output_size(models: Iterable[Any], path: str | None = None) -> None:
    """Refuse (`ModelError`, exit 2) the first model one run of which (one pole set) would
    hold more than :data:`MAX_SAMPLE_VALUES` trace numbers — before anything runs or is
    written.  Runs are written as they finish, so the number of models does not count."""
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
    n = model.n
    values = 2 * count * n
    if values > MAX_SAMPLE_VALUES:
        raise ModelError(f"{count:,} values × n = {n} eigenvalues: {values:,} numbers, more "
                         f"than the {MAX_SAMPLE_VALUES:,} one run may hold; lower --steps",
                         path=path, model=model.name, field=field)
