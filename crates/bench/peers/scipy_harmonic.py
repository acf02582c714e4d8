#!/usr/bin/env python3
"""SciPy peer of the harmonic-level test: how close a reference DOP853 gets to the
analytic crossing times at the test's tolerance.

The problem of ``crates/integrator/tests/harmonic_level.rs`` (``HarmonicLevel``):

    x' = y,  y' = -omega^2 x,  x(0) = 1,  y(0) = 0.5,  event x - 0.3 (either direction),

whose crossings are ``omega t - p = +-acos(0.3 / A) + 2 pi k`` with
``A = hypot(1, 0.5 / omega)`` and ``p = atan2(0.5 / omega, 1)``. It is solved with
``scipy.integrate.solve_ivp`` (DOP853 and RK45, ``rtol = atol = 1e-10``, events located
by SciPy's Brent search to ``4 eps``) through the first 1000 crossings, at
``omega = 1`` (``t`` up to about 3140) and ``omega = 1000`` (``t`` up to about 3.14).

Printed per method and ``omega``: the worst ``|t - t_exact|``, the worst
``|t - t_exact| / max(1, t)`` and the right-hand-side evaluations. The test prints the
same two figures for the workbench's solvers (``cargo test --release -p integrator
--test harmonic_level -- --nocapture``).

    python3 scipy_harmonic.py
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

LEVEL = 0.3
X0 = (1.0, 0.5)
N_CROSSINGS = 1000
TOL = 1e-10


def crossing_times(omega, n):
    """The first ``n`` positive times where ``x(t) = LEVEL``, in increasing order."""
    amp = math.hypot(X0[0], X0[1] / omega)
    phase = math.atan2(X0[1] / omega, X0[0])
    half = math.acos(LEVEL / amp)
    times = []
    k = 0
    while len(times) < n + 2:
        for s in (-half, half):
            t = (s + phase + 2.0 * math.pi * k) / omega
            if t > 0.0:
                times.append(t)
        k += 1
    return np.sort(np.array(times))[:n]


def main():
    print(f"harmonic level, {N_CROSSINGS} crossings, rtol = atol = {TOL:g}")
    print(f"{'method':>8} {'omega':>7} {'worst |dt|':>12} {'worst |dt|/max(1,t)':>20} {'nfev':>8}")
    for omega in (1.0, 1000.0):
        exact = crossing_times(omega, N_CROSSINGS)
        t_end = exact[-1] + 0.25 * math.pi / omega

        def rhs(_t, x, w2=omega * omega):
            return [x[1], -w2 * x[0]]

        def event(_t, x):
            return x[0] - LEVEL

        for method in ("DOP853", "RK45"):
            sol = solve_ivp(rhs, (0.0, t_end), X0, method=method, rtol=TOL, atol=TOL, events=event)
            found = sol.t_events[0]
            if len(found) < N_CROSSINGS:
                print(f"{method:>8} {omega:>7g}  only {len(found)} crossings found")
                continue
            err = np.abs(found[:N_CROSSINGS] - exact)
            scaled = err / np.maximum(1.0, exact)
            print(f"{method:>8} {omega:>7g} {err.max():>12.3e} {scaled.max():>20.3e} {sol.nfev:>8d}")


if __name__ == "__main__":
    main()
