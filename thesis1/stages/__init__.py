"""THESIS1's stages, in its order: ABMAT, EIGEN, RUN1, COM, TMAT, ATRA, SEIG, DEIG, GAIN, COE, RUN2;
and OBS (the estimator of §2.1, after GAIN) when the model asks for an observer.

Each stage is a pure function named after its Fortran subroutine, in a module of the same name
(``thesis1/stages/gain.py`` holds GAIN's result class and function).  It takes the immutable
:class:`Context` (the model, its :class:`~thesis1.system.System`, the desired poles and the
results of the stages before it) and returns a frozen result holding its named matrices,
numbers and notes (warnings, notes, verdicts) — data only.  The presenters turn each result
type into sections under the Fortran's own headings, a one-line summary and JSON through one
dispatch, :mod:`thesis1.present.results`.

>>> from thesis1 import load_models, run
>>> from thesis1.model import bundled_models_path
>>> model = load_models(bundled_models_path())[2]       # Model III
>>> result = run(model)                                  # the first pole set
>>> K = result["GAIN"].K                                 # u = K x + v (eq. 2.69)
>>> K.shape
(2, 4)
>>> [round(float(k)) for k in K[0]]      # [k_s, c_xx, M, c_xy]: spring, x damping, mass
[500000, 6, 25, 3]
>>> result["COE"].status
'ok'

Sign convention (the thesis's): u = K x + v, closed loop A + B K.

A stage that does not apply to a model (OBS without ``observer_poles`` / ``observer``) is not
run: :func:`stage_names` lists the stages that apply, :attr:`Run.skipped` those left out, and the
presenters (text report, JSON, app) show only the former.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..findings import Finding, Severity, Stopped
from ..stage_order import APPLIES, STAGE_NAMES, stage_names
from ..step_info import SignalMeasures
from ..system import System
from .abmat import Abmat, abmat
from .atra import Atra, atra
from .base import Context, StageError
from .coe import Coe, coe
from .com import Com, com
from .deig import Deig, deig
from .eigen import Eigen, Mode, eigen, modes
from .freq import Freq, freq
from .gain import Gain, gain
from .margins import Margins, margins
from .obs import Obs, obs
from .run1 import Response, run1
from .run2 import ClosedLoopResponse, Measures, SpecRow, run2
from .seig import Seig, seig
from .tmat import Tmat, tmat

__all__ = ["Context", "StageError", "Run", "STAGE_NAMES", "PIPELINE",
           "run", "run_all", "abmat", "eigen", "run1", "com", "tmat", "atra", "seig", "deig",
           "gain", "coe", "run2", "modes", "Abmat", "Eigen", "Mode", "Response", "Com", "Tmat",
           "Atra", "Seig", "Deig", "Gain", "Coe", "obs", "Obs", "stage_names", "APPLIES",
           "ClosedLoopResponse", "Measures", "SignalMeasures", "SpecRow", "freq", "Freq",
           "margins", "Margins", "pole_check_finding"]

StageFunction = Callable[[Context], Any]

#: THESIS1's stages in its order (the main program of Appendix III): each name of
#: :data:`~thesis1.stage_order.STAGE_NAMES` with its function.
PIPELINE: tuple[tuple[str, StageFunction], ...] = tuple(zip(STAGE_NAMES, (
    abmat, eigen, run1, com, tmat, atra, seig, deig, gain, obs, coe, run2, freq, margins),
    strict=True))


@dataclass(frozen=True)
class Run:
    """One model and one pole set through the pipeline."""

    model: Any
    pole_set: int
    poles: tuple[complex, ...]
    context: Context
    #: why the run stopped (the stage, a code and its figures), None when every stage ran
    error: Stopped | None = None
    skipped: tuple[str, ...] = ()

    def __getitem__(self, stage: str) -> Any:
        return self.context[stage]

    def __contains__(self, stage: str) -> bool:
        return stage in self.context

    @property
    def system(self) -> System:
        return self.context.system

    @property
    def stages(self) -> Mapping[str, Any]:
        return self.context.results

    @property
    def stage_names(self) -> tuple[str, ...]:
        """The stages that apply to this run's model, in order (the skipped left out)."""
        return tuple(name for name in STAGE_NAMES if name not in self.skipped)

    @property
    def ok(self) -> bool:
        """True when every stage ran and COE's check (and OBS's, with an observer) passed."""
        return (self.error is None and "COE" in self.context and self.context["COE"].ok
                and ("OBS" not in self.context or self.context["OBS"].ok))

    @property
    def warnings(self) -> list[Finding]:
        """Every stage's warnings, in stage order, as :class:`~thesis1.findings.Finding`s; a
        COE check that did not pass and said nothing itself adds its ``pole-check`` finding
        (once: COE's own warning has the figure)."""
        out: list[Finding] = []
        for name, result in self.context.results.items():
            out += getattr(result, "warnings", ())
        coe_result = self.context.results.get("COE")
        if coe_result is not None and coe_result.status != "ok" and not coe_result.warnings:
            out.append(pole_check_finding("COE", coe_result))
        return out

    @property
    def notes(self) -> list[Finding]:
        """Every stage's notes, in stage order, as :class:`~thesis1.findings.Finding`s."""
        out: list[Finding] = []
        for name, result in self.context.results.items():
            out += getattr(result, "notes", ())
        return out

    @property
    def label(self) -> str:
        return self.model.name if len(self.model.pole_sets) == 1 else \
            f"{self.model.name} (pole set {self.pole_set})"


def pole_check_finding(stage: str, check: Any) -> Finding:
    """``closed-loop-check``: a pole check (COE's) that did not pass, with its status, its
    largest relative pole error and the correct digits."""
    return Finding(stage, "closed-loop-check",
                   Severity.FAILED if check.status == "failed" else Severity.WARNING,
                   {"status": check.status, "max_pole_error": float(check.max_pole_error),
                    "digits": check.digits})


def system_of(model) -> System:
    """The model's System: the one validation built, or (for a hand-made Model) a new one."""
    system = getattr(model, "system", None)
    return system if system is not None else System.from_model(model)


def run(model, pole_set: int = 1, poles: Sequence[complex] | None = None,
        until: str | None = None) -> Run:
    """Run THESIS1's stages on one model and one of its pole sets (1-based).

    ``poles`` overrides the model's pole set; ``until`` stops after the named stage.  A stage
    that cannot go on stops the run with :attr:`Run.error` set; nothing is raised.
    """
    if poles is None:
        if not 1 <= pole_set <= len(model.pole_sets):
            raise ValueError(f"model {model.name!r} has {len(model.pole_sets)} pole set(s), "
                             f"not {pole_set}")
        poles = model.pole_sets[pole_set - 1]
    ctx = Context(model=model, system=system_of(model),
                  poles=tuple(complex(p) for p in poles), pole_set=pole_set)
    error = None
    skipped = []
    for name, stage in PIPELINE:
        if name in APPLIES and not APPLIES[name](model):
            skipped.append(name)
            if name == until:
                break
            continue
        try:
            with np.errstate(all="ignore"):
                ctx = ctx.with_result(stage(ctx))
        except StageError as e:
            error = e.at(name)
            break
        except np.linalg.LinAlgError as e:
            error = Stopped(name, "linear-algebra", {"reason": str(e)})
            break
        if name == until:
            break
    skipped += [name for name in APPLIES if name not in skipped and not APPLIES[name](model)]
    return Run(model=model, pole_set=pole_set, poles=ctx.poles, context=ctx, error=error,
               skipped=tuple(skipped))


def run_all(models: Sequence[Any]) -> list[Run]:
    """Every model with every one of its pole sets, in file order."""
    return [run(m, i + 1) for m in models for i in range(len(m.pole_sets))]
