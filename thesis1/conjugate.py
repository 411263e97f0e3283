"""The conjugate check of every pole list (files, the app, the placement methods): plain
Python, so that reading and checking a models file needs no numpy.  :mod:`thesis1.poles`
re-exports it with the other pole utilities."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["CONJUGATE_TOL", "missing_conjugate"]

#: Relative distance within which two poles count as a conjugate pair (and Im as zero).
CONJUGATE_TOL = 1e-9


def missing_conjugate(poles: Sequence[complex], tol: float = CONJUGATE_TOL) -> complex | None:
    """The first pole (in list order) whose conjugate is missing, counted with multiplicity,
    or None.

    A pole with |Im| ≤ tol·max(1, |p|) counts as real.  Each pole of Im > 0 takes a partner
    of Im < 0: its exact conjugate when there is one (a count), else the nearest unmatched one
    within tol·max(1, |p|), looked up by bisection in the partners sorted by real part — so a
    list of N poles takes O(N log N), not N² (32,000 poles took most of a minute).
    """
    import bisect
    from collections import defaultdict, deque

    ps = [complex(p) for p in poles]
    upper: list[int] = []
    lower: list[int] = []
    for i, p in enumerate(ps):
        if abs(p.imag) > tol * max(1.0, abs(p)):
            (upper if p.imag > 0 else lower).append(i)
    exact: dict[complex, deque[int]] = defaultdict(deque)
    for i in lower:
        exact[ps[i].conjugate()].append(i)
    taken: set[int] = set()
    loose: list[int] = []
    for i in upper:
        partners = exact.get(ps[i])
        if partners:
            taken.add(partners.popleft())
        else:
            loose.append(i)
    unmatched: list[int] = []
    if loose:
        rest = sorted((i for i in lower if i not in taken), key=lambda i: ps[i].real)
        reals = [ps[i].real for i in rest]
        skip = list(range(len(rest) + 1))          # the next untaken place at or after k

        def untaken(k: int) -> int:
            root = k
            while skip[root] != root:
                root = skip[root]
            while skip[k] != root:
                skip[k], k = root, skip[k]
            return root

        for i in loose:
            p = ps[i]
            reach = tol * max(1.0, abs(p))
            target = p.conjugate()
            best, best_d = None, reach
            k = untaken(bisect.bisect_left(reals, p.real - reach))
            while k < len(rest) and reals[k] <= p.real + reach:
                d = abs(ps[rest[k]] - target)
                if d <= best_d:
                    best, best_d = k, d
                k = untaken(k + 1)
            if best is None:
                unmatched.append(i)
            else:
                taken.add(rest[best])
                skip[best] = best + 1
    unmatched.extend(i for i in lower if i not in taken)
    return ps[min(unmatched)] if unmatched else None
