"""DEIG: the desired matrix A* — THESIS1's one companion matrix (eq. 2.71) or one companion block
per controllability index — and its rows k_i."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .. import canonical
from ..model.schema import rise_time_factor
from ..numbers import pole_text
from ..poles import Requested, complex_pair, split_requested
from .base import Context, Kind, Section, StageError, as_lists
from .com import Com
from .seig import Seig

__all__ = ["Deig", "deig", "specs_formulas"]


@dataclass(frozen=True)
class Deig:
    """DEIG: the poles to place, A* and its rows k_i, the form and the partition."""

    name: ClassVar[str] = "DEIG"
    title: ClassVar[str] = "the desired companion matrix"
    poles: tuple[complex, ...]
    coefficients: np.ndarray
    desired: np.ndarray
    desired_rows: np.ndarray
    form: str = "companion"
    sizes: tuple[int, ...] = ()
    partition: tuple[tuple[complex, ...], ...] = ()
    requested: Requested | None = None
    note: str = ""
    specs_text: str = ""

    @property
    def unreachable(self) -> tuple[complex, ...]:
        """Requested poles no feedback can reach (partially controllable system)."""
        return self.requested.unreachable if self.requested else ()

    def form_text(self) -> str:
        if self.form == "companion":
            return (f"desired form: companion — one companion matrix of degree "
                    f"{len(self.poles)} (eq. 2.71)")
        blocks = " | ".join(pole_text(b) for b in self.partition)
        return (f"desired form: blocks {self.sizes} — one companion block per controllability "
                f"index, poles dealt out by modulus: {blocks}"
                + (f" ({self.note})" if self.note else ""))

    def summary(self) -> str:
        tail = "" if self.form == "companion" else f" in blocks {self.sizes}"
        return f"DEIG: desired poles {pole_text(self.poles)}{tail}"

    def sections(self) -> list[Section]:
        out = [Section("DESIRED MATRIX", self.desired),
               Section("COEFFICIENT OF DESIRED MATRIX", self.desired_rows),
               Section("DESIRED FORM", self.form_text(), Kind.TEXT)]
        if self.specs_text:
            out.append(Section("POLES FROM SPECIFICATIONS", self.specs_text, Kind.TEXT))
        r = self.requested
        if r is not None and (r.met or r.unreachable):
            if r.met:
                out.append(Section.note(f"met by the uncontrollable eigenvalues: "
                                        f"{pole_text(r.met)}"))
            if r.unreachable:
                out.append(Section.warning(f"DEIG: cannot be reached by any feedback (no "
                                           f"uncontrollable eigenvalue is there): "
                                           f"{pole_text(r.unreachable)}"))
        return out

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"poles": [complex_pair(p) for p in self.poles],
                             "coefficients": np.asarray(self.coefficients, dtype=float).tolist(),
                             "desired": as_lists(self.desired),
                             "desired_rows": as_lists(self.desired_rows), "form": self.form,
                             "sizes": list(self.sizes),
                             "partition": [[complex_pair(p) for p in b] for b in self.partition]}
        if self.unreachable:
            d["unreachable"] = [complex_pair(p) for p in self.unreachable]
        if self.specs_text:
            d["specs_formulas"] = self.specs_text
        return d


def specs_formulas(specs: Any, poles) -> str:
    """How ``specs`` (a :class:`thesis1.model.schema.Specs`) gave ``poles``: the lecture's
    second-order formulas with the numbers (ζ from the overshoot, ωn from the 2 % settling or
    the rise time, the dominant pair, the other poles ``far`` times farther left)."""
    zeta, wn = specs.damping, specs.natural_frequency
    lines = []
    if specs.zeta is not None:
        lines.append(f"ζ = {zeta:.6g} (given)")
    else:
        lines.append(f"ζ = −ln OS / √(π² + ln² OS) = −ln {specs.overshoot:g} / "
                     f"√(π² + ln² {specs.overshoot:g}) = {zeta:.6g}   (overshoot OS)")
    if specs.wn is not None:
        lines.append(f"ωn = {wn:.6g} rad/s (given)")
    elif specs.settling_time is not None:
        lines.append(f"ωn = 4 / (ζ t_s) = 4 / ({zeta:.6g} × {specs.settling_time:g} s) = "
                     f"{wn:.6g} rad/s   (2 % settling time t_s)")
    else:
        lines.append(f"ωn = τ_r(ζ) / t_r = {rise_time_factor(zeta):.6g} / "
                     f"{specs.rise_time:g} s = {wn:.6g} rad/s   (10–90 % rise time t_r; "
                     f"τ_r = ωn t_r of ωn²/(s² + 2ζωn s + ωn²), solved exactly)")
    sigma, wd = zeta * wn, wn * (1.0 - zeta * zeta) ** 0.5
    lines.append(f"dominant pair −ζωn ± jωn√(1 − ζ²) = {-sigma:.6g} ± {wd:.6g}j   "
                 f"(roots of λ² + 2ζωn λ + ωn²)")
    rest = list(poles)[2:]
    if rest:
        lines.append(f"the other {len(rest)}: far · (−ζωn) · (1, 1.1, …) with far = "
                     f"{specs.far:g}: {pole_text(rest)}")
    return "\n".join(lines)


def deig(ctx: Context) -> Deig:
    """DEIG: A* for the n̄ poles to place (degree n̄ for THESIS1's companion form, eq. 2.71;
    degree p_i per block for ``desired_form = "blocks"``) and its rows k_i (eq. 2.73).

    For a partially controllable system given n poles, the poles that equal an uncontrollable
    eigenvalue are met by it and the rest are placed (:func:`thesis1.poles.split_requested`);
    one that no feedback can reach is named here and judged in COE.
    """
    c = ctx.get(Com)
    try:
        requested = split_requested(ctx.poles, c.rank, c.uncontrollable_eigenvalues)
    except ValueError as e:
        raise StageError(str(e)) from None
    poles = requested.placed
    form = canonical.desired_form(poles, c.indices, ctx.model.desired_form)
    rows = ctx.get(Seig).rows
    AD = form.matrix
    specs = ctx.model.specs
    text = specs_formulas(specs, ctx.poles) if specs is not None else ""
    return Deig(poles=poles, coefficients=canonical.characteristic_coefficients(poles),
                desired=AD, desired_rows=AD[[k - 1 for k in rows], :], form=form.form,
                sizes=form.sizes, partition=form.partition, requested=requested,
                note=form.note, specs_text=text)
