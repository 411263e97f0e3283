"""File names of the output set: one stem per run, unique within the set, cut in linear time.

A stem keeps the model name's letters and digits of any script (``Ротор``), ``_``, ``.`` and
``-``; every other run of characters becomes ``-``.  When two runs would share a file (``a/b``
and ``a b``, ``III`` and ``III `` — compared as a case-insensitive file system would), the names
the slug changed get a short hash of the name, ``a-b-5f3a1c``, and any stem still shared gets
``-2``, ``-3`` in file order.  The manifest and the JSON of a set name each stem's model and
pole set (:func:`stem_table`), so a hashed stem leads back to its model.
"""

from __future__ import annotations

import hashlib
import re
import unicodedata
from typing import Any, Sequence

__all__ = ["MAX_STEM_BYTES", "slug", "run_stems", "stem_table"]

#: Longest stem, in UTF-8 bytes (a file name may have 255; the suffixes need ~20).
MAX_STEM_BYTES = 120
_NOT_KEPT = re.compile(r"[^\w.-]+")


def slug(text: str) -> str:
    """A file-name stem from ``text``: letters and digits of any script, ``_``, ``.`` and ``-``
    kept, every other run of characters ``-``; no leading or trailing ``-`` or ``.``; at most
    :data:`MAX_STEM_BYTES` bytes (cut once, at a character boundary: linear in the name);
    ``model`` when nothing is left."""
    s = _NOT_KEPT.sub("-", unicodedata.normalize("NFC", text)).strip("-.")
    b = s.encode("utf-8", "surrogatepass")
    if len(b) > MAX_STEM_BYTES:        # a cut inside a character drops that character
        s = b[:MAX_STEM_BYTES].decode("utf-8", "ignore")
    return s.rstrip("-.") or "model"


def _key(stem: str) -> str:
    """Two stems that name one file on a case-insensitive, normalising file system."""
    return unicodedata.normalize("NFC", stem).casefold()


def _short_hash(text: str) -> str:
    return hashlib.sha1(text.encode("utf-8", "surrogatepass")).hexdigest()[:6]


def run_stems(runs: Sequence[Any]) -> list[str]:
    """The file stem of each run, unique within the set (see the module's docstring).

    ``runs``: anything with ``.model`` and ``.pole_set`` — the runs, or the plan of runs before
    any has run (the stems depend only on the models and the pole sets).  ``x`` with two pole
    sets gives ``x-set1`` and ``x-set2``; a model named ``x-set1`` beside it then gets
    ``x-set1-2``.  Linear in the number of runs.
    """
    by_model: dict[int, list[Any]] = {}          # each model's runs, models in file order
    for r in runs:
        by_model.setdefault(id(r.model), []).append(r)
    models = [mine[0].model for mine in by_model.values()]
    stem = {id(m): slug(m.name) for m in models}

    def run_stem(r: Any) -> str:
        s = stem[id(r.model)]
        return s + (f"-set{r.pole_set}" if len(r.model.pole_sets) > 1 else "")

    owner: dict[str, Any] = {}
    bad: dict[int, Any] = {}
    for r in runs:
        other = owner.setdefault(_key(run_stem(r)), r.model)
        if other is not r.model:
            bad.setdefault(id(other), other)
            bad.setdefault(id(r.model), r.model)
    for m in bad.values():                        # a name the slug changed: its own hash
        if stem[id(m)] != m.name:
            stem[id(m)] = f"{stem[id(m)]}-{_short_hash(m.name)}"
    taken: set[str] = set()
    for m in models:                              # still shared: a counter, in file order
        mine = by_model[id(m)]
        base, k = stem[id(m)], 1
        while any(_key(run_stem(r)) in taken for r in mine):
            k += 1
            stem[id(m)] = f"{base}-{k}"
        taken.update(_key(run_stem(r)) for r in mine)
    return [run_stem(r) for r in runs]


def stem_table(runs: Sequence[Any], stems: Sequence[str]) -> list[dict[str, Any]]:
    """``[{"stem": ..., "model": ..., "pole_set": ...}, ...]``: each stem's model and pole
    set, in run order (what the manifest lists)."""
    return [{"stem": s, "model": r.model.name, "pole_set": r.pole_set}
            for r, s in zip(runs, stems)]
