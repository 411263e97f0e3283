"""Independent references shared by the tests: scipy's DOP853 at rtol 1e-13 for the response of
ẋ = A x + f."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def reference_solution(A, x0, t, forcing=None):
    f = np.zeros(len(x0)) if forcing is None else forcing
    sol = solve_ivp(lambda _t, x: A @ x + f, (t[0], t[-1]), x0, t_eval=t, method="DOP853",
                    rtol=1e-13, atol=1e-30)
    assert sol.success
    return sol.y.T
