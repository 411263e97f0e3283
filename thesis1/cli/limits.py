"""What a batch run may hold, checked before anything runs (``thesis1 run``, ``compare``,
``sweep``; bad input, exit 2).  Here in the CLI, not in ``present/``: a presenter is handed runs
and limits, it neither builds a System nor refuses a model."""

from __future__ import annotations

from typing import Any, Iterable

from ..model.errors import ModelError
from ..stages import system_of

__all__ = ["MAX_SAMPLE_VALUES", "FREQ_VALUE_COST", "sample_values", "freq_values",
           "check_output_size", "check_sweep_size"]

#: The largest number of trace values one run may hold (RUN1 steps × n + RUN2 steps × (n + m)
#: of one model and pole set, and FREQ's G(jω) at its cost below; ``compare`` and ``sweep``
#: apply the same cap to a run): 5·10⁷ numbers, 400 MB as float64.  Runs are written as they
#: finish and the outputs are streamed, so a batch peaks at about twice its largest run's
#: traces (benchmarks/bench_memory.py).
MAX_SAMPLE_VALUES = 50_000_000
#: What one complex value of FREQ's G(jω) costs, in trace values: G, its magnitude and phase,
#: the rebuilt N/Δ check and the JSON's lists — a 20-state, 10-input model at 10,000 points
#: (4·10⁶ values of G, open and closed loop) peaked at 500 MB, 7 trace values' 16 bytes each.
FREQ_VALUE_COST = 7


# -- how much a run would hold -----------------------------------------------------------------

def sample_values(model: Any) -> tuple[int, int, int, int, int]:
    """(values, RUN1 steps, RUN2 steps, n, m) of one run of ``model``: ``values`` = RUN1 steps
    × n + RUN2 steps × (n + m) — the numbers the traces of one pole set hold."""
    system = system_of(model)
    n, m = system.A.shape[0], system.B.shape[1]
    s1 = system.run1.steps if model.run1.steps is None else model.run1.steps
    s2 = system.run2.steps if model.run2.steps is None else model.run2.steps
    return s1 * n + s2 * (n + m), s1, s2, n, m


def freq_values(model: Any) -> tuple[int, int, int, int]:
    """(values, points, p, m) of FREQ on one run of ``model``: ``values`` = 2 loops × p
    outputs × m inputs × points, the complex values of G(jω) open and closed loop (p = the
    rows of C, or n); ``points`` the model's ``freq.points``, else the most the default grid
    has (:data:`~thesis1.stages.freq.MAX_DEFAULT_POINTS`)."""
    from ..stages.freq import MAX_DEFAULT_POINTS

    system = system_of(model)
    m = system.B.shape[1]
    p = system.A.shape[0] if system.C is None else system.C.shape[0]
    grid = getattr(model, "freq", None)
    points = MAX_DEFAULT_POINTS if grid is None else grid.points
    return 2 * p * m * points, points, p, m


def check_output_size(models: Iterable[Any], path: str | None = None,
                      freq: bool = False) -> None:
    """Refuse (`ModelError`, exit 2) the first model one run of which (one pole set) would
    hold more than :data:`MAX_SAMPLE_VALUES` trace numbers — with ``freq`` (``thesis1 run``:
    FREQ runs) FREQ's G(jω) counted at :data:`FREQ_VALUE_COST` each — before anything runs or
    is written.  Runs are written as they finish, so the number of models does not count."""
    for model in models:
        values, s1, s2, n, m = sample_values(model)
        g, points, p, _ = freq_values(model) if freq else (0, 0, 0, 0)
        if values + FREQ_VALUE_COST * g <= MAX_SAMPLE_VALUES:
            continue
        traces = (f"{s1} RUN1 steps × n = {n} + {s2} RUN2 steps × (n + m) = {n + m}: "
                  f"{values:,} trace values")
        if FREQ_VALUE_COST * g > values:
            grid = "freq.points" if getattr(model, "freq", None) is not None else None
            most = max(0, (MAX_SAMPLE_VALUES - values) // (FREQ_VALUE_COST * 2 * p * m))
            raise ModelError(
                f"FREQ on {points:,} points × p = {p} outputs × m = {m} inputs, open and "
                f"closed loop: {g:,} complex values of G(jω), held as {FREQ_VALUE_COST * g:,} "
                f"(with the traces' {values:,}: {values + FREQ_VALUE_COST * g:,}), more than "
                f"the {MAX_SAMPLE_VALUES:,} one run may hold; "
                + (f"lower freq.points (at most {most:,} for this model)" if grid else
                   f"give freq = {{ from, to, points }} with at most {most:,} points"),
                path=path, model=model.name, field=grid or "freq")
        field = "run2.steps" if s2 * (n + m) >= s1 * n else "run1.steps"
        more = f" (and FREQ's {FREQ_VALUE_COST * g:,})" if g else ""
        raise ModelError(f"{traces}{more}, more than the {MAX_SAMPLE_VALUES:,} one run may "
                         f"hold; lower steps (raise dt)",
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
