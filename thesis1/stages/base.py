"""What every stage shares: the :class:`Context` it reads, :class:`StageError`,
:class:`PoleCheck` (the status of a stage that checks placed poles) and the one
``unmovable-unstable`` finding of COE and OBS.  What the presenters make
of a result (its sections, summary, JSON) is :mod:`thesis1.present.results`'s business."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping, TypeVar

from ..findings import Finding, Severity, Stopped
from ..poles import correct_digits
from ..system import System

__all__ = ["Context", "StageError", "PoleCheck", "unmovable_unstable"]


class StageError(RuntimeError):
    """A stage cannot go on (e.g. B̂ singular): the run stops there, with :attr:`stopped`
    (a :class:`~thesis1.findings.Stopped`: the stage, a stable code and its figures).

    ``StageError(stage, code, **values)``; the runner fills an empty ``stage``."""

    def __init__(self, stage: str, code: str, **values: Any) -> None:
        super().__init__(code)
        self.stopped = Stopped(stage, code, values)

    def at(self, stage: str) -> Stopped:
        """:attr:`stopped`, its stage ``stage`` when the raiser left it empty."""
        s = self.stopped
        return s if s.stage else Stopped(stage, s.code, s.values)


R = TypeVar("R")


@dataclass(frozen=True)
class Context:
    """What a stage sees: the model, its System, the desired poles, and the earlier results.

    ``ctx.get(Com)`` returns COM's result typed (an IDE can follow it); ``ctx["COM"]`` is the
    same by name.
    """

    model: Any
    system: System
    poles: tuple[complex, ...]
    pole_set: int = 1
    results: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def __getitem__(self, stage: str) -> Any:
        return self.results[stage]

    def __contains__(self, stage: str) -> bool:
        return stage in self.results

    def get(self, result_type: type[R]) -> R:
        """The result of the stage whose result class is ``result_type``."""
        return self.results[result_type.name]  # type: ignore[attr-defined]

    def with_result(self, result: Any) -> "Context":
        return Context(self.model, self.system, self.poles, self.pole_set,
                       MappingProxyType({**self.results, result.name: result}))

    def __reduce__(self):
        """Pickled (the app's engine process sends its runs back) with its results as a
        dict: a read-only mapping does not pickle."""
        return (_context, (self.model, self.system, self.poles, self.pole_set,
                           dict(self.results)))


def _context(model, system, poles, pole_set, results) -> Context:
    return Context(model, system, poles, pole_set, MappingProxyType(results))


class PoleCheck:
    """What a stage that checks placed poles (COE for A + B K, OBS for A − L C) has besides
    its ``status`` ("ok", "warning" or "failed") and ``max_pole_error``."""

    status: str
    max_pole_error: float

    @property
    def ok(self) -> bool:
        """The check did not fail (a warning still counts as passed)."""
        return self.status != "failed"

    @property
    def digits(self) -> int:
        """Correct significant digits of the worst placed pole (16 at most)."""
        return correct_digits(self.max_pole_error)


def unmovable_unstable(stage: str, kind: str, eigenvalues) -> Finding:
    """``unmovable-unstable``: eigenvalues with Re ≥ 0 that no feedback can move — ``kind``
    "uncontrollable" (COE: the system cannot be stabilised) or "unobservable" (OBS: (A, C) is
    not detectable, the estimation error does not decay).  The one finding of both."""
    return Finding(stage, "unmovable-unstable", Severity.FAILED,
                   {"kind": kind, "eigenvalues": tuple(complex(z) for z in eigenvalues)})
