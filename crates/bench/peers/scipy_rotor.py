#!/usr/bin/env python3
"""SciPy peer of the integrator bench: the rotor of MODEL.md as a naive user writes it.

The same equations as the workbench (MODEL.md §2, pins and ring of §3), with Coulomb
friction written as ``sgn(vt)`` inside the right-hand side: no stick mode, no events,
no mode switching. The right-hand side is compiled with numba (``@njit``) and handed to
``scipy.integrate.solve_ivp(method="DOP853")``.

    python3 scipy_rotor.py --r 5 --t-end 150            # timed run, JSON on stdout
    python3 scipy_rotor.py --check                       # RHS cross-check, exit 1 on mismatch

The timed run warms up first (numba compilation and one short solve), then times
``--repeat`` calls of ``solve_ivp`` over [0, t_end] from rest and prints one JSON object
on stdout: the median wall time in seconds (compilation excluded), nfev, accepted steps,
status and the time reached.

Without a stick mode, ``sgn(vt)`` chatters once a contact should stick: the first stick
phase of the baseline at r = 5 starts at tau = 101.22 (pin 2, in the event-driven run),
and from about tau = 101.3 on SciPy's step size collapses (tau = 101.25 takes 0.3 s,
tau = 101.5 does not finish in 60 s, tau = 150 not in 11 minutes).

``--check`` evaluates the RHS at fixed states and compares with values computed by the
workbench's ``Rotor::field`` (baseline parameters, r = 14.45, closed contacts slipping in
the direction of sgn(vt)); they were printed by
``cargo run --release -p bench --bin bench_integrator -- --emit-check``.
"""

import argparse
import json
import math
import os
import sys
import threading
import time

import numpy as np

try:
    from numba import njit
    from scipy.integrate import solve_ivp
except ImportError as exc:  # reported to the bench, which skips this peer
    print(json.dumps({"error": f"missing module: {exc.name}"}))
    sys.exit(2)


def baseline(r):
    """Baseline parameters of MODEL.md §4 with torque ratio r."""
    kappa = 0.035
    ta = 1.3 * kappa ** (4.0 / 3.0)
    rho = math.sqrt(2.0) / kappa
    r0, lp, kp, mu = 4.47, 1.56, 1000.0, 0.1
    n_pins = 4
    radius = rho + (r0 - lp)
    tips = np.array(
        [
            [radius * math.cos(2 * math.pi * i / n_pins), radius * math.sin(2 * math.pi * i / n_pins)]
            for i in range(n_pins)
        ]
    )
    return dict(
        k=kappa * kappa,
        zeta=0.01,
        t0=r * ta,
        cq=2.5 * ta,
        rho=rho,
        r0=r0,
        kp=kp,
        mu=mu,
        kw=10.0 * kp,
        mu_w=mu,
        tips=tips,
    )


@njit(cache=False)
def add_reaction(fx, fy, tc, nx, ny, h, lever, du, dv, dphi, stiffness, mu):
    """(fx, fy, tc) plus the force and torque of one closed contact: gap h < 0 along the
    normal (nx, ny), tangent (-ny, nx), lever arm of the friction force about the shaft,
    friction mu sgn(vt) against the slip velocity vt = B'.t + phi' lever."""
    tx = -ny
    ty = nx
    vt = du * tx + dv * ty + dphi * lever
    fn = -stiffness * h
    lam = -mu * fn * np.sign(vt)
    return fx + (-fn * nx + lam * tx), fy + (-fn * ny + lam * ty), tc + lam * lever


def make_rhs(p):
    """The right-hand side f(t, s), s = (u, u', v, v', phi, phi'), compiled by numba."""
    k, z2, t0, cq = p["k"], 2.0 * p["zeta"], p["t0"], p["cq"]
    rho, r0, kp, mu, kw, mu_w = p["rho"], p["r0"], p["kp"], p["mu"], p["kw"], p["mu_w"]
    tips = p["tips"]
    n_pins = tips.shape[0]

    @njit(cache=False)
    def rhs(t, s):
        u, du, v, dv, phi, dphi = s[0], s[1], s[2], s[3], s[4], s[5]
        fx = 0.0
        fy = 0.0
        tc = 0.0
        # Pins: d = P - B, gap |d| - rho, normal d/|d|, lever |d|.
        for i in range(n_pins):
            dx = tips[i, 0] - u
            dy = tips[i, 1] - v
            dist = math.sqrt(dx * dx + dy * dy)
            h = dist - rho
            if h < 0.0:
                fx, fy, tc = add_reaction(fx, fy, tc, dx / dist, dy / dist, h, dist, du, dv, dphi, kp, mu)
        # Ring: gap R0 - |B|, normal B/|B|, lever rho.
        rb = math.sqrt(u * u + v * v)
        hw = r0 - rb
        if hw < 0.0:
            fx, fy, tc = add_reaction(fx, fy, tc, u / rb, v / rb, hw, rho, du, dv, dphi, kw, mu_w)
        sn = math.sin(phi)
        cs = math.cos(phi)
        phidd = (
            t0
            - cq * dphi * abs(dphi)
            + k * tc
            + k * (cs * (v + z2 * dv - fy) - sn * (u + z2 * du - fx))
        )
        out = np.empty(6)
        out[0] = du
        out[1] = phidd * sn + dphi * dphi * cs - z2 * du - u + fx
        out[2] = dv
        out[3] = -phidd * cs + dphi * dphi * sn - z2 * dv - v + fy
        out[4] = dphi
        out[5] = phidd
        return out

    return rhs


# States and Rotor::field values at r = 14.45 (bench_integrator --emit-check).
# (label, state, field)
CHECK_R = 14.45
CHECK = [
    ("rest", [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, -0.21506443222912439, 0.0, 0.21506443222912439]),  # modes [Open, Open, Open, Open, Open]
    ("free whirl", [1.3, -0.4, -0.7, 2.1, 0.9, 1.7], [-0.4, 0.5873220555175647, 2.1, 2.856053782574861, 1.7, 0.10579139589977021]),  # modes [Open, Open, Open, Open, Open]
    ("pin 0, vt > 0", [2.95, 0.8, 0.3, 1.5, 2.0, 1.2], [0.8, -42.55054230727805, 1.5, -2.6531046614441443, 1.2, -0.0794541827850924]),  # modes [Slip(Positive), Open, Open, Open, Open]
    ("pin 1, vt < 0", [0.2, 1.1, 2.98, -0.5, -1.0, -0.05], [1.1, -7.34270540756156, -0.5, -72.84142237594988, -0.05, 0.6136225260323473]),  # modes [Open, Slip(Negative), Open, Open, Open]
    ("pins 0 and 1", [3.1, -0.3, 3.1, 0.6, 0.4, 0.6], [-0.3, -61.48395847289353, 0.6, -74.12492008882957, 0.6, -0.4421285195034223]),  # modes [Slip(Positive), Slip(Positive), Open, Open, Open]
    ("pins 0, 3 and ring", [3.3, 0.9, -3.2, 1.4, 3.0, 2.2], [0.9, -1269.2979860756245, 1.4, 896.0086836054472, 2.2, -7.413425996929116]),  # modes [Slip(Positive), Open, Open, Slip(Positive), Slip(Positive)]
]


def check():
    rhs = make_rhs(baseline(CHECK_R))
    worst = 0.0
    for label, s, expected in CHECK:
        got = rhs(0.0, np.array(s))
        err = max(abs(g - e) / max(1.0, abs(e)) for g, e in zip(got, expected))
        worst = max(worst, err)
        print(f"{label:>20}: max rel. difference {err:.2e}")
    ok = worst < 1e-12
    print(f"RHS check against Rotor::field: {'ok' if ok else 'MISMATCH'} (worst {worst:.2e})")
    return 0 if ok else 1


def timed_run(r, t_end, rtol, atol, repeat):
    rhs = make_rhs(baseline(r))
    y0 = np.zeros(6)
    rhs(0.0, y0)  # numba compilation
    solve_ivp(rhs, (0.0, 1.0), y0, method="DOP853", rtol=rtol, atol=atol)  # warm-up
    walls = []
    for _ in range(repeat):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=atol)
        walls.append(time.perf_counter() - start)
    wall = float(np.median(walls))
    return {
        "peer": "scipy solve_ivp DOP853, numba rhs, sgn(vt) friction, no events",
        "scipy": __import__("scipy").__version__,
        "numba": __import__("numba").__version__,
        "r": r,
        "t_end": t_end,
        "rtol": rtol,
        "atol": atol,
        "wall_s": wall,
        "repeat": repeat,
        "nfev": int(sol.nfev),
        "steps": int(len(sol.t) - 1),
        "status": int(sol.status),
        "t_reached": float(sol.t[-1]),
        "final_dphi": float(sol.y[5, -1]),
    }


def exit_with_parent(pid):
    """End this process once `pid` is no longer its parent: a bench killed outright
    (SIGKILL) cannot stop its peer, and a run that never finishes would go on alone."""

    def watch():
        while os.getppid() == pid:
            time.sleep(0.5)
        os._exit(3)

    threading.Thread(target=watch, daemon=True).start()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--r", type=float, default=5.0, help="torque ratio r = T0/Ta")
    ap.add_argument("--t-end", type=float, default=150.0, help="end time tau")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--repeat", type=int, default=1, help="timed runs; the median is reported")
    ap.add_argument("--check", action="store_true", help="compare the RHS with Rotor::field")
    ap.add_argument("--parent-pid", type=int, help="exit once this process is gone")
    a = ap.parse_args()
    if a.parent_pid is not None:
        exit_with_parent(a.parent_pid)
    if a.check:
        sys.exit(check())
    print(json.dumps(timed_run(a.r, a.t_end, a.rtol, a.atol, max(1, a.repeat))))


if __name__ == "__main__":
    main()
