"""thesis1.poles, the bottom module: the pole pairing against brute force."""

from __future__ import annotations

from itertools import permutations

import numpy as np
import pytest

from thesis1.poles import match_poles


@pytest.mark.parametrize("seed", range(20))
def test_pairing_minimises_the_largest_relative_miss(seed):
    """Against every permutation (n ≤ 6): the worst relative error match_poles reports is the
    smallest any pairing gives, including ties forced by repeated desired poles."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    desired = -rng.uniform(0.5, 3.0, n)
    if seed % 3 == 0:
        desired[1] = desired[0]                                 # a repeated pole: ties
    actual = desired + rng.normal(scale=0.3, size=n) + 1j * rng.normal(scale=0.1, size=n)
    _, errors = match_poles(actual, desired)
    best = min(max(abs(actual[list(p)] - desired) / abs(desired))
               for p in permutations(range(n)))
    assert errors.max() == pytest.approx(best, rel=1e-12)


def test_a_miss_beyond_the_floats_is_an_infinite_error_not_a_warning():
    import warnings

    from thesis1.poles import match_poles, relative_errors

    with warnings.catch_warnings():
        warnings.simplefilter("error")                  # a RuntimeWarning would fail here
        err = relative_errors(np.array([1e300 + 0j]), np.array([1e-300 + 0j]))
        matched, errors = match_poles([1e300, -1.0], [1e-300, -1.0])
    assert np.isinf(err[0])
    assert np.isinf(errors.max()) and sorted(matched.real.tolist()) == [-1.0, 1e300]


@pytest.mark.parametrize("n, extra", [(30, 0), (60, 0), (40, 3)])
def test_pairing_at_large_n_is_the_bottleneck_then_the_least_total(n, extra):
    """n = 30–60 (issue 27 §4: the search is scipy's now): the largest relative miss is the
    bottleneck — the smallest threshold at which the cells ≤ it hold a perfect matching, found
    here by scanning every level with Hopcroft–Karp (scipy.sparse.csgraph) — and among the
    pairings within it the total is the least (the tie-break)."""
    from scipy.optimize import linear_sum_assignment
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import maximum_bipartite_matching

    rng = np.random.default_rng(n + extra)
    desired = -rng.uniform(0.5, 3, n) + 1j * rng.uniform(-2, 2, n)
    desired[1] = desired[0]                                     # a repeated pole: ties
    actual = np.concatenate([desired + 0.05 * rng.standard_normal(n) * rng.uniform(0, 5, n),
                             -rng.uniform(0.5, 3, extra)])
    matched, errors = match_poles(actual, desired)
    assert len(set(matched.tolist())) == n and set(matched.tolist()) <= set(actual.tolist())
    cost = np.abs(actual[None, :] - desired[:, None]) / np.abs(desired)[:, None]
    square = np.vstack([cost, np.zeros((extra, n + extra))])
    bound = next(t for t in np.unique(cost)
                 if np.all(maximum_bipartite_matching(csr_matrix(square <= t),
                                                      perm_type="column") >= 0))
    assert errors.max() == bound
    restricted = np.where(square <= bound, square, 1e6)
    r, c = linear_sum_assignment(restricted)
    assert errors.sum() == pytest.approx(restricted[r, c].sum(), rel=1e-12)
