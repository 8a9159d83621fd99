#!/usr/bin/env python3
"""Peer benchmark: eq. (3) of the paper integrated by SciPy's solve_ivp.

The free omniwheel vehicle, A nu' = Lambda^-1 (nu2 nu3, -nu1 nu3, 0) with
A = [[1+l^2, 0, -rho l^2], [0, 1+2 l^2, 0], [-rho l^2, 0, 1+(2 sigma^2+rho^2) l^2]],
l = 0.1, Lambda = 1.2, rho = 0.5, sigma = 0.8, nu(0) = (0.3, -0.4, 0.5),
t in [0, 1000], rtol 1e-10, atol 1e-12: the problem of benches/ode.rs
("closed form nu"). Prints, per method, steps, right-hand side evaluations,
the max relative energy drift over the steps, nu(1000) and the median wall
time of the solve over several runs. Needs numpy and scipy (see README.md);
installs nothing.
"""

import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

L, BL, RHO, SIGMA = 0.1, 1.2, 0.5, 0.8
L2 = L * L
A = np.array(
    [
        [1 + L2, 0.0, -RHO * L2],
        [0.0, 1 + 2 * L2, 0.0],
        [-RHO * L2, 0.0, 1 + (2 * SIGMA**2 + RHO**2) * L2],
    ]
)
A1, A2, A3, K = A[0, 0], A[1, 1], A[2, 2], -A[0, 2]
DET = A1 * A3 - K * K
NU0 = np.array([0.3, -0.4, 0.5])


def rhs(_t, y):
    # A^-1 written out, as the Rust closed form does: no linear solve per call.
    g1 = y[1] * y[2] / BL
    return [A3 / DET * g1, -y[0] * y[2] / BL / A2, K / DET * g1]


def energy(y):
    return 0.5 * y @ A @ y


def run(method):
    return solve_ivp(rhs, (0.0, 1000.0), NU0, method=method, rtol=1e-10, atol=1e-12)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    e0 = energy(NU0)
    for method in ("DOP853", "RK45"):
        sol = run(method)
        assert sol.success, sol.message
        drift = max(abs(energy(sol.y[:, i]) - e0) / e0 for i in range(sol.y.shape[1]))
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            run(method)
            times.append(time.perf_counter() - start)
        print(
            f"{method}: steps {sol.t.size - 1}, rhs evaluations {sol.nfev}, "
            f"max energy drift {drift:.2e}, nu(1000) = {sol.y[:, -1].tolist()}, "
            f"median {statistics.median(times) * 1e3:.1f} ms over {repeats}"
        )


if __name__ == "__main__":
    main()
