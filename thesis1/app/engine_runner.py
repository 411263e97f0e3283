"""The widget that runs the engine for the screen: one job, no drawing.  It starts the stages
(and the methods' comparison) in workers through :func:`thesis1.app.engine.run_engine`, ends
them when asked, and posts what came back (:class:`Computed`, :class:`EngineFailed`,
:class:`Compared`, :class:`CompareFailed`) — the messages bubble to the screen."""

from __future__ import annotations

from typing import Any

from textual import work
from textual.widget import Widget
from textual.worker import get_current_worker

from ..model import Model
from .engine import EngineJob, run_engine
from .messages import CompareFailed, Compared, Computed, EngineFailed

__all__ = ["EngineRunner", "compared"]


def compared(model: Model, pole_set: int) -> tuple[Any, str] | None:
    """The comparison of the methods on ``model`` and its text (None: not available); run by
    :func:`~thesis1.app.engine.run_engine`, in a process for a long one."""
    try:
        from ..analysis.compare import compare
        from ..present.compare import comparison_text
    except ImportError:
        return None
    comparison = compare(model, pole_set)
    return comparison, comparison_text(comparison)


class EngineRunner(Widget):
    """Runs the engine; never shown."""

    DEFAULT_CSS = "EngineRunner { display: none; }"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        #: The engine's child processes (the latest is ``job``): ended by :meth:`stop`.
        self.job: EngineJob | None = None
        self.jobs: list[EngineJob] = []
        self.comparing = False

    def _started(self, job: EngineJob) -> None:
        self.jobs = [j for j in self.jobs if j.process.is_alive()] + [job]
        self.job = job

    def run(self, model: Model, pole_set: int, generation: int) -> None:
        """The stages on ``model``; a run still going is replaced (its process ended)."""
        self.engine_worker(model, pole_set, generation)

    def compare(self, model: Model, pole_set: int) -> bool:
        """The methods compared on ``model``; False when a comparison is still going."""
        if self.comparing:
            return False
        self.comparing = True
        self.compare_worker(model, pole_set)
        return True

    def stop(self) -> None:
        """End every run and comparison now (quitting)."""
        self.workers.cancel_group(self, "engine")
        self.workers.cancel_group(self, "compare")
        for job in self.jobs:
            job.cancel()
        self.jobs.clear()

    @work(thread=True, exclusive=True, group="engine")
    def engine_worker(self, model: Model, pole_set: int, generation: int) -> None:
        worker = get_current_worker()
        out = run_engine(model, pole_set, lambda: worker.is_cancelled, self._started)
        if out is None:
            return                                   # cancelled: a newer run, or quitting
        kind, value = out
        if kind == "ok":
            self.post_message(Computed(value, generation))
        else:
            self.post_message(EngineFailed(value, generation))

    @work(thread=True, exclusive=True, group="compare")
    def compare_worker(self, model: Model, pole_set: int) -> None:
        try:
            worker = get_current_worker()
            out = run_engine(model, pole_set, lambda: worker.is_cancelled, self._started,
                             func=compared)
            if out is None:
                return
            kind, value = out
            if kind == "error":
                self.post_message(CompareFailed(value))
            elif value is None:
                self.post_message(CompareFailed("method comparison is not available",
                                                "warning"))
            else:
                self.post_message(Compared(value[0], value[1], model.name, pole_set))
        finally:
            self.comparing = False
