"""COE (+ EIGEN): the closed loop A + B K, its eigenvalues, and THESIS1's question
"WHICH ARE SAME AS DESIRED ONES ?" answered; the reference gain k_r."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..poles import (POLE_FAILURE, POLE_WARNING, complex_pair, complex_text, correct_digits,
                     match_poles, sort_eigenvalues)
from .base import Context, Kind, Role, Section, as_lists
from .com import ROBUST_HINT, Com
from .deig import Deig
from .gain import Gain

__all__ = ["Coe", "coe", "reference_gain"]


@dataclass(frozen=True)
class Coe:
    """COE: A + B K, its eigenvalues matched to the desired poles, the verdict, k_r."""

    name: ClassVar[str] = "COE"
    title: ClassVar[str] = "the closed loop A + B K, checked"
    A_closed: np.ndarray
    eigenvalues: np.ndarray
    desired: tuple[complex, ...]
    matched: np.ndarray
    pole_errors: np.ndarray
    max_pole_error: float
    status: str
    uncontrollable: np.ndarray
    k_r: np.ndarray | None = None
    warnings: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.status != "failed"

    @property
    def digits(self) -> int:
        """Correct significant digits of the worst placed pole (16 at most)."""
        return correct_digits(self.max_pole_error)

    @property
    def verdict(self) -> str:
        if self.status == "ok":
            return f"closed-loop eigenvalues match the desired ones ({self.digits} digits)"
        bad = [f"{complex_text(d)} landed at {complex_text(z)} (error {e:.1e})"
               for d, z, e in zip(self.desired, self.matched, self.pole_errors)
               if e > POLE_WARNING]
        head = ("closed-loop eigenvalues do NOT match the desired ones"
                if self.status == "failed" else
                f"closed-loop eigenvalues match the desired ones to only {self.digits} digits")
        return head + ": " + "; ".join(bad)

    def summary(self) -> str:
        return f"COE: {self.verdict}"

    def sections(self) -> list[Section]:
        out = [Section("CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)", self.A_closed),
               Section("EIGEN SOLUTION", self.eigenvalues, Kind.EIGENVALUES),
               Section("WHICH ARE SAME AS DESIRED ONES ?", self.verdict, Kind.TEXT,
                       Role.VERDICT, ok=self.status == "ok")]
        if len(self.uncontrollable):
            out.append(Section("UNCONTROLLABLE EIGENVALUES (UNMOVED)", self.uncontrollable,
                               Kind.EIGENVALUES))
        if self.k_r is not None:
            out.append(Section("REFERENCE GAIN k_r", self.k_r))
        return out + [Section.warning(w) for w in self.warnings]

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"A_closed": as_lists(self.A_closed),
                             "eigenvalues": [complex_pair(z) for z in self.eigenvalues],
                             "desired": [complex_pair(z) for z in self.desired],
                             "matched": [complex_pair(z) for z in self.matched],
                             "pole_errors": self.pole_errors.tolist(),
                             "max_pole_error": self.max_pole_error, "digits": self.digits,
                             "status": self.status, "verdict": self.verdict}
        if len(self.uncontrollable):
            d["uncontrollable_eigenvalues"] = [complex_pair(z) for z in self.uncontrollable]
        if self.k_r is not None:
            d["k_r"] = as_lists(self.k_r)
        return d


def reference_gain(A_closed: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray | None:
    """k_r = −(C (A + B K)⁻¹ B)⁻¹ (a pseudo-inverse when C (A + B K)⁻¹ B is not square), which
    makes y settle at the reference (the lecture's k_r, in the sign u = K x + k_r r); None when
    A + B K is singular."""
    try:
        G = C @ np.linalg.solve(A_closed, B)
        return -np.linalg.pinv(G) if G.shape[0] != G.shape[1] else -np.linalg.inv(G)
    except np.linalg.LinAlgError:
        return None


def coe(ctx: Context) -> Coe:
    """COE: A + B K and its eigenvalues, compared with the desired poles.

    THESIS1 printed the eigenvalues and asked "WHICH ARE SAME AS DESIRED ONES?"; thesis1
    answers: the largest relative error, a warning above 1e-6, a failed run above 10 %.
    With an output matrix C, also the reference gain k_r (:func:`reference_gain`).
    """
    system, g = ctx.system, ctx.get(Gain)
    Acl = system.A + system.B @ g.K
    eig = sort_eigenvalues(np.linalg.eigvals(Acl))
    desired = ctx.get(Deig).poles
    matched, errors = match_poles(eig, desired)
    worst = float(errors.max()) if len(errors) else 0.0
    status = "ok" if worst <= POLE_WARNING else ("warning" if worst <= POLE_FAILURE else "failed")
    k_r = reference_gain(Acl, system.B, system.C) if system.C is not None else None
    warnings: tuple[str, ...] = ()
    if not worst <= POLE_WARNING and g.method != "robust":
        warnings = (f"COE: largest relative pole error {worst:.1e} > {POLE_WARNING:g}; "
                    f"{ROBUST_HINT}",)
    return Coe(A_closed=Acl, eigenvalues=eig, desired=tuple(desired), matched=matched,
               pole_errors=errors, max_pole_error=worst, status=status,
               uncontrollable=ctx.get(Com).uncontrollable_eigenvalues, k_r=k_r,
               warnings=warnings)
