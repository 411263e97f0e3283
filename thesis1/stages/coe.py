"""COE (+ EIGEN): the closed loop A + B K, its eigenvalues, and THESIS1's question
"WHICH ARE SAME AS DESIRED ONES ?" answered; the reference gain k_r."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..numbers import pole_text
from ..poles import (POLE_WARNING, SPlane, Stability, complex_pair, correct_digits, match_poles,
                     placement_status, placement_verdict, sort_eigenvalues, stability,
                     unstabilisable)
from .base import Context, Kind, PoleCheck, Role, Section, as_lists
from .com import Com, accuracy_hint
from .deig import Deig
from .gain import Gain

__all__ = ["Coe", "coe", "reference_gain"]


@dataclass(frozen=True)
class Coe(PoleCheck):
    """COE: A + B K, its eigenvalues matched to every requested pole, the verdict, k_r."""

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
    unreachable: tuple[complex, ...] = ()
    unstabilisable: tuple[complex, ...] = ()
    closed_loop_stability: Stability | None = None
    #: EIGEN's open-loop eigenvalues, for the s-plane section (None when EIGEN did not run).
    open_loop: np.ndarray | None = None

    @property
    def stability(self) -> str:
        s = self.closed_loop_stability
        return s.verdict if s is not None else ""

    @property
    def verdict(self) -> str:
        if self.unstabilisable:
            return (f"the system cannot be stabilised: the uncontrollable eigenvalue"
                    f"{'s' if len(self.unstabilisable) > 1 else ''} "
                    f"{pole_text(self.unstabilisable)} (Re ≥ 0) cannot be moved by any feedback")
        stay = (f"; the uncontrollable eigenvalues {pole_text(self.uncontrollable)} stay"
                if len(self.uncontrollable) else "")
        return placement_verdict("closed-loop", self.max_pole_error, self.desired, self.matched,
                                 self.pole_errors, self.unreachable,
                                 "(A, B) is not controllable there") + stay

    def summary(self) -> str:
        return f"COE: {self.verdict}"

    def sections(self) -> list[Section]:
        out = [Section("CLOSED LOOP MATRIX AFTER FEEDBACK(A+BK)", self.A_closed),
               Section("EIGEN SOLUTION", self.eigenvalues, Kind.EIGENVALUES),
               Section("WHICH ARE SAME AS DESIRED ONES ?", self.verdict, Kind.TEXT,
                       Role.VERDICT, ok=self.status == "ok")]
        if self.closed_loop_stability is not None:
            out.append(Section("STABILITY", "closed loop: " + self.closed_loop_stability.text(),
                               Kind.TEXT))
        if len(self.uncontrollable):
            out.append(Section("UNCONTROLLABLE EIGENVALUES (UNMOVED)", self.uncontrollable,
                               Kind.EIGENVALUES))
        if self.k_r is not None:
            out.append(Section("REFERENCE GAIN k_r", self.k_r))
        if self.open_loop is not None:
            out.append(Section("S-PLANE", SPlane.of(self.open_loop, self.desired,
                                                    self.eigenvalues), Kind.SPLANE))
        return out + [Section.warning(w) for w in self.warnings]

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"A_closed": as_lists(self.A_closed),
                             "eigenvalues": [complex_pair(z) for z in self.eigenvalues],
                             "desired": [complex_pair(z) for z in self.desired],
                             "matched": [complex_pair(z) for z in self.matched],
                             "pole_errors": self.pole_errors.tolist(),
                             "max_pole_error": self.max_pole_error, "digits": self.digits,
                             "status": self.status, "verdict": self.verdict,
                             "stability": self.stability}
        if len(self.uncontrollable):
            d["uncontrollable_eigenvalues"] = [complex_pair(z) for z in self.uncontrollable]
        if self.unreachable:
            d["unreachable"] = [complex_pair(z) for z in self.unreachable]
        if self.unstabilisable:
            d["unstabilisable"] = [complex_pair(z) for z in self.unstabilisable]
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
    """COE: A + B K and its eigenvalues, compared with every requested pole.

    THESIS1 printed the eigenvalues and asked "WHICH ARE SAME AS DESIRED ONES?"; thesis1
    answers: each requested pole is paired with a closed-loop eigenvalue (the pairing that
    minimises the largest relative miss) and the correct digits are always given; a warning
    above a relative error of 1e-9, a failed run above 10 % — a pole that cannot be reached on a
    partially controllable system among them — or when an uncontrollable eigenvalue has
    Re ≥ 0 (the system cannot be stabilised).  With an output matrix C, also the reference
    gain k_r (:func:`reference_gain`).
    """
    system, g, c, d = ctx.system, ctx.get(Gain), ctx.get(Com), ctx.get(Deig)
    Acl = system.A + system.B @ g.K
    eig = sort_eigenvalues(np.linalg.eigvals(Acl))
    desired = tuple(ctx.poles)
    matched, errors = match_poles(eig, desired)
    worst = float(errors.max()) if len(errors) else 0.0
    unc = c.uncontrollable_eigenvalues
    unstab = unstabilisable(unc, float(np.linalg.norm(system.A)))
    status = placement_status(worst)
    if unstab:
        status = "failed"
    k_r = reference_gain(Acl, system.B, system.C) if system.C is not None else None
    warnings: list[str] = []
    if unstab:
        warnings.append(f"COE: not stabilisable: the uncontrollable eigenvalue"
                        f"{'s' if len(unstab) > 1 else ''} {pole_text(unstab)} (Re ≥ 0) "
                        f"cannot be moved by any feedback")
    if d.unreachable:
        warnings.append(f"COE: {pole_text(d.unreachable)} cannot be reached: (A, B) is only "
                        f"partially controllable ({c.rank} of {system.n} states); give the "
                        f"{c.rank} poles of the controllable part, or the uncontrollable "
                        f"eigenvalues {pole_text(unc)} among the {system.n}")
    elif not worst <= POLE_WARNING and g.method != "robust":
        warnings.append(f"COE: largest relative pole error {worst:.1e} > {POLE_WARNING:g} "
                        f"({correct_digits(worst)} correct digits); {accuracy_hint(ctx)}")
    return Coe(A_closed=Acl, eigenvalues=eig, desired=desired, matched=matched,
               pole_errors=errors, max_pole_error=worst, status=status, uncontrollable=unc,
               k_r=k_r, warnings=tuple(warnings), unreachable=d.unreachable,
               unstabilisable=unstab, closed_loop_stability=stability(Acl, eig),
               open_loop=ctx["EIGEN"].eigenvalues if "EIGEN" in ctx else None)
