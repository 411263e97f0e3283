"""The engine, run where it can be stopped: the app never computes, it calls
:func:`thesis1.stages.run` here, from a worker thread.

A run that may be long (robust's Tits–Yang iterations, a large system) goes to a child
process, which :meth:`EngineJob.cancel` terminates at once: ``q``, ``ctrl+q`` and a new edit
end it (the worker that waits for it is cancelled by Textual and stops the process).  A short
run (the thesis's 4-state rotors: milliseconds) stays in the thread, where starting a
process would cost more than the run.

Plain module: no Textual import.
"""

from __future__ import annotations

import copyreg
import multiprocessing
import types
from typing import Any, Callable

from ..model import Model
from ..stages import run as run_stages

__all__ = ["EngineJob", "in_process", "run_engine", "PROCESS_STATES"]

#: From this many states on (or with method = "robust") the engine runs in a process.
PROCESS_STATES = 12
#: How often the waiting thread looks whether it was cancelled (seconds).
POLL = 0.05


def _proxy(d: dict) -> types.MappingProxyType:
    return types.MappingProxyType(d)


# A run's results hold read-only mappings; they cross the process boundary as dicts.
copyreg.pickle(types.MappingProxyType, lambda mp: (_proxy, (dict(mp),)))


def in_process(model: Model) -> bool:
    """Whether the engine runs ``model`` in a child process (it may take long)."""
    return model.method == "robust" or model.n >= PROCESS_STATES


def _child(conn: Any, func: Callable[..., Any], args: tuple) -> None:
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

    def __init__(self, *args: Any, func: Callable[..., Any] = run_stages) -> None:
        # fork: the child has the engine imported already (a spawned one would take ~1 s).
        ctx = multiprocessing.get_context("fork")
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
    if not in_process(model):
        try:
            return ("ok", func(model, pole_set))
        except Exception as e:  # the engine promises not to raise; never crash if it does
            return ("error", f"{type(e).__name__}: {e}")
    job = EngineJob(model, pole_set, func=func)
    if started is not None:
        started(job)
    return job.wait(should_stop)
