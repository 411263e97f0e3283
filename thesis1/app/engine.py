"""The engine, run where it can be stopped: the app never computes, it calls
:func:`thesis1.stages.run` (and the methods' comparison) here, from a worker thread.

A run that may be long (robust's Tits–Yang iterations, a large system) goes to a child
process, which :meth:`EngineJob.cancel` terminates at once: ``q``, ``ctrl+q`` and a new edit
end it (the worker that waits for it is cancelled by Textual and stops the process).  A short
run (the thesis's 4-state rotors: milliseconds) stays in the thread, where starting a
process would cost more than the run.

The children come from a ``forkserver`` (``spawn`` where there is none): a process started
fresh, once, with the engine imported (:data:`PRELOAD`), which forks each run from its own
single thread.  The app itself never forks: a fork of a process whose Textual, worker and
OpenBLAS threads are alive may deadlock the child on a lock one of them held, and the child
inherits the app's signal handlers — a forked engine ended by SIGTERM woke the app's own
handler through the shared wakeup descriptor.  :func:`warm_up` starts the server early, so
that the first long run does not wait for the imports.

What crosses to the child is ``(model, pole_set)``; what comes back is the run (its
:class:`~thesis1.stages.Context` pickles itself) or a line saying what failed.

Plain module: no Textual import.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any, Callable

from ..model import Model, with_system

__all__ = ["EngineJob", "in_process", "run_engine", "compared", "warm_up", "engine_context",
           "prepare",
           "PROCESS_STATES", "PRELOAD"]

#: From this many states on (or with method = "robust") the engine runs in a process.
PROCESS_STATES = 12
#: How often the waiting thread looks whether it was cancelled (seconds).
POLL = 0.05
#: What the engine's server imports once, before it forks any run.
PRELOAD = ["thesis1.stages", "thesis1.app.engine", "thesis1.analysis.compare",
           "thesis1.present.compare"]

_context: Any = None
_context_lock = threading.Lock()


def engine_context() -> Any:
    """The multiprocessing context of the engine's children: ``forkserver`` with
    :data:`PRELOAD` (``spawn`` where forkserver does not exist)."""
    import multiprocessing

    global _context
    with _context_lock:
        if _context is None:
            if "forkserver" in multiprocessing.get_all_start_methods():
                ctx = multiprocessing.get_context("forkserver")
                ctx.set_forkserver_preload(PRELOAD)
            else:                                       # pragma: no cover - Windows
                ctx = multiprocessing.get_context("spawn")
            _context = ctx
        return _context


def prepare() -> None:
    """Ready the engine's processes before the first one starts: the context, and
    multiprocessing's resource tracker, which must be started while ``sys.stderr`` is the
    process's own (Textual's capture of it has no descriptor, and the tracker passes stderr's
    to its child: "bad value(s) in fds_to_keep") — the app calls it before it runs, or after
    its first frame with stderr given back for the call (:meth:`Thesis1App.ready_engine`)."""
    from multiprocessing import resource_tracker

    engine_context()
    resource_tracker.ensure_running()


def run_stages(model: Model, pole_set: int = 1) -> Any:
    """:func:`thesis1.stages.run` (the engine is imported by its first run, in the worker's
    thread or the server, not with the app)."""
    from ..stages import run

    return run(model, pole_set)


def _nothing() -> None:
    """The warm-up's child: it does nothing (the server's imports were the point)."""


def warm_up() -> None:
    """Start the engine's server now, with the engine imported (a first child that does
    nothing), so that the first long run starts at once."""
    p = engine_context().Process(target=_nothing, daemon=True, name="thesis1-warm-up")
    p.start()
    p.join()


def in_process(model: Model) -> bool:
    """Whether the engine runs ``model`` in a child process (it may take long)."""
    return model.method == "robust" or model.n >= PROCESS_STATES


def compared(model: Model, pole_set: int) -> tuple[Any, str]:
    """The comparison of the methods on ``model`` and its text, as the app shows it."""
    from ..analysis.compare import compare
    from ..present.compare import comparison_text

    comparison = compare(model, pole_set)
    return comparison, comparison_text(comparison)


def _orphaned(parent: int) -> None:
    """In the child: end when the server (and with it the app) has gone — a child the app
    can no longer end never computes on for no one."""
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:
            os._exit(1)


def _child(conn: Any, func: Callable[..., Any], args: tuple) -> None:
    threading.Thread(target=_orphaned, args=(os.getppid(),), daemon=True).start()
    try:
        result = ("ok", func(*args))
    except BaseException as e:  # the engine promises not to raise; say so if it does
        result = ("error", f"{type(e).__name__}: {e}")
    try:
        conn.send(result)
    finally:
        conn.close()


class EngineJob:
    """``func(*args)`` (the engine: :func:`thesis1.stages.run` by default) in a child
    process; :meth:`wait` for it, :meth:`cancel` it."""

    def __init__(self, *args: Any, func: Callable[..., Any] | None = None) -> None:
        ctx = engine_context()
        func = func or run_stages
        self._recv, send = ctx.Pipe(duplex=False)
        self.process = ctx.Process(target=_child, args=(send, func, args), daemon=True,
                                   name="thesis1-engine")
        self.process.start()
        send.close()

    @property
    def pid(self) -> int | None:
        return self.process.pid

    def wait(self, should_stop: Callable[[], bool]) -> tuple[str, Any] | None:
        """("ok", run) or ("error", text); None when ``should_stop`` said so first (the
        process is then ended)."""
        try:
            while True:
                if should_stop():
                    return None
                if self._recv.poll(POLL):
                    try:
                        return self._recv.recv()
                    except EOFError:
                        if should_stop():            # ended by cancel(): not an error
                            return None
                        return ("error", f"the engine's process ended (exit code "
                                         f"{self.process.exitcode})")
                if not self.process.is_alive() and not self._recv.poll(0):
                    return ("error", f"the engine's process ended (exit code "
                                     f"{self.process.exitcode})")
        finally:
            self.cancel()
            self._recv.close()          # the pipe is this thread's alone: closed once, here

    def cancel(self) -> None:
        """End the process now (nothing happens when it has ended).  Safe from any thread:
        the app's thread ends the process while the worker's thread waits on the pipe."""
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(1.0)
            if self.process.is_alive():
                self.process.kill()
        self.process.join(1.0)


def run_engine(model: Model, pole_set: int, should_stop: Callable[[], bool],
               started: Callable[[EngineJob], None] | None = None,
               func: Callable[..., Any] | None = None) -> tuple[str, Any] | None:
    """``func(model, pole_set)`` (the stages: :func:`thesis1.stages.run`): ("ok", its
    result), ("error", text), or None when cancelled.

    In a child process when :func:`in_process` says so (``started`` is told of it), else
    here.
    """
    func = func or run_stages
    try:                        # built here when the app's start left it (after its first frame)
        with_system(model)
    except Exception as e:  # noqa: BLE001 — its file was checked whole: never crash if it does
        return ("error", f"{type(e).__name__}: {e}")
    if not in_process(model):
        try:
            return ("ok", func(model, pole_set))
        except Exception as e:  # the engine promises not to raise; never crash if it does
            return ("error", f"{type(e).__name__}: {e}")
    job = EngineJob(model, pole_set, func=func)
    if started is not None:
        started(job)
    return job.wait(should_stop)
