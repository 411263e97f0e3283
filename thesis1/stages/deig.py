"""DEIG: the desired matrix A* — THESIS1's one companion matrix (eq. 2.71) or one companion block
per controllability index — and its rows k_i."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .. import canonical
from ..findings import Finding, Severity
from ..poles import PoleSplitError, Requested, split_requested
from .base import Context, StageError
from .com import Com
from .seig import Seig

__all__ = ["Deig", "deig"]


@dataclass(frozen=True)
class Deig:
    """DEIG: the poles to place, A* and its rows k_i, the form and the partition."""

    name: ClassVar[str] = "DEIG"
    poles: tuple[complex, ...]
    coefficients: np.ndarray
    desired: np.ndarray
    desired_rows: np.ndarray
    form: str = "companion"
    sizes: tuple[int, ...] = ()
    partition: tuple[tuple[complex, ...], ...] = ()
    requested: Requested | None = None
    #: desired_form = "blocks": the blocks p_i asked for when two neighbouring odd ones were
    #: merged so that every complex pair stays in one block (``sizes`` are the merged ones);
    #: empty when nothing was merged
    merged_from: tuple[int, ...] = ()
    #: the model's specifications (a :class:`thesis1.model.schema.Specs`) when the poles came
    #: from them, else None; ``asked`` the poles of the run (all of them, placed or not)
    specs: Any = None
    asked: tuple[complex, ...] = ()

    @property
    def warnings(self) -> tuple[Finding, ...]:
        """``unreachable-poles``: requested poles no feedback can reach (COE judges them)."""
        if not self.unreachable:
            return ()
        return (Finding("DEIG", "unreachable-poles", Severity.WARNING,
                        {"poles": tuple(self.unreachable)}),)

    @property
    def merged(self) -> bool:
        """Whether two neighbouring odd blocks were merged (:attr:`merged_from`)."""
        return bool(self.merged_from)

    @property
    def notes(self) -> tuple[Finding, ...]:
        """``blocks-merged``: the blocks p_i asked for (``indices``) and the ``sizes`` used;
        ``met-by-uncontrollable``: requested poles an uncontrollable eigenvalue already has."""
        out: tuple[Finding, ...] = ()
        if self.merged_from:
            out += (Finding("DEIG", "blocks-merged", Severity.NOTE,
                            {"indices": self.merged_from, "sizes": self.sizes}),)
        q = self.requested
        if q is not None and q.met:
            out += (Finding("DEIG", "met-by-uncontrollable", Severity.NOTE,
                            {"poles": tuple(q.met)}),)
        return out

    @property
    def unreachable(self) -> tuple[complex, ...]:
        """Requested poles no feedback can reach (partially controllable system)."""
        return self.requested.unreachable if self.requested else ()


def deig(ctx: Context) -> Deig:
    """DEIG: A* for the n̄ poles to place (degree n̄ for THESIS1's companion form, eq. 2.71;
    degree p_i per block for ``desired_form = "blocks"``) and its rows k_i (eq. 2.73).

    For a partially controllable system given n poles, the poles that equal an uncontrollable
    eigenvalue are met by it and the rest are placed (:func:`thesis1.poles.split_requested`);
    one that no feedback can reach is named here and judged in COE.
    """
    c = ctx.get(Com)
    if ctx.model.method == "output":     # u = K₀ y places p = rank C poles (§2.2): no A*
        poles = tuple(ctx.poles)
        AD = canonical.companion_matrix(poles)
        return Deig(poles=poles, coefficients=canonical.characteristic_coefficients(poles),
                    desired=AD, desired_rows=np.zeros((0, len(poles))), form="companion",
                    sizes=(len(poles),), partition=(poles,), requested=None)
    try:
        requested = split_requested(ctx.poles, c.rank, c.uncontrollable_eigenvalues)
    except PoleSplitError as e:
        raise StageError("DEIG", e.code, **e.values) from None
    poles = requested.placed
    form = canonical.desired_form(poles, c.indices, ctx.model.desired_form)
    rows = ctx.get(Seig).rows
    AD = form.matrix
    return Deig(poles=poles, coefficients=canonical.characteristic_coefficients(poles),
                desired=AD, desired_rows=AD[[k - 1 for k in rows], :], form=form.form,
                sizes=form.sizes, partition=form.partition, requested=requested,
                merged_from=form.merged_from, specs=ctx.model.specs,
                asked=tuple(ctx.poles))
