#!/usr/bin/env python3
"""Peer benchmark: the section-1 derivation of the omniwheel vehicle in SymPy.

This script repeats, with SymPy only, the exact derivation that omni performs
for section 1 of the reference paper ("Free and Controlled Motions of an
Omniwheel Vehicle"): constrained Lagrangian L*, mass matrix A, Poisson
brackets of the quasi-momenta P_alpha and their starred values, the brackets
{P_alpha, L*}, the right-hand side F and the acceleration nu_dot = A^{-1} F.
Nothing is hard-coded: the expected A and F are only used afterwards, to check
the derived result.

It is a peer comparison only; it is never part of omni's build or tests.

Usage:
    python3 benches/peer/sympy_section1.py            # human-readable report
    python3 benches/peer/sympy_section1.py --json     # one JSON object
    python3 benches/peer/sympy_section1.py --runs 3   # fewer timed runs

Exit code 0 when the derived A and F match the paper, 1 otherwise.
"""

import argparse
import json
import platform
import statistics
import sys
import time

import sympy as sp
from sympy.core.cache import clear_cache


def reduce_trig(expr):
    """Expand, then reduce with sin^2 + cos^2 = 1 (SymPy's trigsimp)."""
    return sp.trigsimp(sp.expand(expr))


def derive():
    """The whole derivation, from symbols to simplified A, brackets, F, A^{-1}F."""
    # Parameters.
    lam, Lam, M, R = sp.symbols("lambda Lambda M R", positive=True)
    rho, sigma = sp.symbols("rho sigma", real=True)

    # Coordinates q, velocities qdot, pseudovelocities nu, formal momenta p.
    x, y, theta, chi1, chi2, chi3 = q = sp.symbols("x y theta chi1 chi2 chi3")
    qd = sp.symbols("xdot ydot thetadot chi1dot chi2dot chi3dot")
    nu = sp.symbols("nu1 nu2 nu3")
    p = sp.symbols("p_x p_y p_theta p1 p2 p3")
    n_q, n_nu = len(q), len(nu)

    # Pseudovelocity map qdot = V(q) nu: eq. (2) stacked on the constraints (1).
    Xi = sp.Matrix([[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]])
    V = sp.Matrix.vstack(
        sp.Matrix([
            [R * sp.cos(theta), -R * sp.sin(theta), 0],
            [R * sp.sin(theta), R * sp.cos(theta), 0],
            [0, 0, 1 / Lam],
        ]),
        Xi,
    )
    nu_vec = sp.Matrix(nu)
    qdot_of_nu = V * nu_vec
    on_constraints = dict(zip(qd, qdot_of_nu))

    # Kinetic energy 2T = M(xdot^2+ydot^2) + I_S thetadot^2 + J sum chidot^2.
    I_S = Lam**2 * M * R**2
    J = lam**2 * M * R**2
    T = sp.Rational(1, 2) * (
        M * (qd[0] ** 2 + qd[1] ** 2)
        + I_S * qd[2] ** 2
        + J * (qd[3] ** 2 + qd[4] ** 2 + qd[5] ** 2)
    )

    # Constrained Lagrangian L*(q, nu) = T(q, V nu), trig-reduced.
    L_star = reduce_trig(T.subs(on_constraints, simultaneous=True))

    # Mass matrix A = Hess_nu(L*) / (M R^2).
    A = sp.hessian(L_star, nu).applyfunc(lambda e: sp.simplify(e / (M * R**2)))

    # Quasi-momenta P_alpha = sum_i p_i V_{i alpha}(q).
    P = [sp.expand(sum(p[i] * V[i, a] for i in range(n_q))) for a in range(n_nu)]

    def poisson(F, G):
        return sum(
            sp.diff(F, q[i]) * sp.diff(G, p[i]) - sp.diff(F, p[i]) * sp.diff(G, q[i])
            for i in range(n_q)
        )

    # Brackets {P_a, P_b} for a < b (antisymmetric matrix).
    B = sp.zeros(n_nu, n_nu)
    for a in range(n_nu):
        for b in range(a + 1, n_nu):
            B[a, b] = sp.expand(poisson(P[a], P[b]))
            B[b, a] = -B[a, b]

    # Starred brackets: p = dT/dqdot evaluated at qdot = V nu.
    p_star = {
        p[i]: sp.diff(T, qd[i]).subs(on_constraints, simultaneous=True)
        for i in range(n_q)
    }
    B_star = sp.zeros(n_nu, n_nu)
    for a in range(n_nu):
        for b in range(a + 1, n_nu):
            B_star[a, b] = reduce_trig(B[a, b].subs(p_star, simultaneous=True))
            B_star[b, a] = -B_star[a, b]

    # {P_a, L*} = -sum_i V_{i a} dL*/dq_i.
    dL_dq = [sp.diff(L_star, qi) for qi in q]
    PL = [sp.simplify(-sum(V[i, a] * dL_dq[i] for i in range(n_q))) for a in range(n_nu)]

    # Right-hand side F_a, divided by M R^2.
    F = sp.zeros(n_nu, 1)
    for a in range(n_nu):
        dL_dnu_a = sp.diff(L_star, nu[a])
        transport = -sum(qdot_of_nu[i] * sp.diff(dL_dnu_a, q[i]) for i in range(n_q))
        brackets = sum(nu[b] * B_star[a, b] for b in range(n_nu))
        F[a] = sp.simplify(reduce_trig(transport - PL[a] + brackets) / (M * R**2))

    # Acceleration nu_dot = A^{-1} F, and the energy T* = L*.
    nu_dot = (A.inv() * F).applyfunc(sp.cancel)
    T_star = L_star

    return {
        "symbols": {"lambda": lam, "Lambda": Lam, "rho": rho, "sigma": sigma,
                    "M": M, "R": R, "nu": nu},
        "L_star": L_star,
        "A": A,
        "P": P,
        "brackets": B,
        "brackets_star": B_star,
        "P_L_star": PL,
        "F": F,
        "nu_dot": nu_dot,
        "T_star": T_star,
    }


def check(result):
    """Compare the derived A and F with the forms printed in the paper."""
    s = result["symbols"]
    lam, Lam, rho, sigma = s["lambda"], s["Lambda"], s["rho"], s["sigma"]
    nu1, nu2, nu3 = s["nu"]
    A_expected = sp.Matrix([
        [1 + lam**2, 0, -rho * lam**2],
        [0, 1 + 2 * lam**2, 0],
        [-rho * lam**2, 0, 1 + (2 * sigma**2 + rho**2) * lam**2],
    ])
    F_expected = sp.Matrix([nu2 * nu3 / Lam, -nu1 * nu3 / Lam, 0])
    ok_A = (result["A"] - A_expected).applyfunc(sp.simplify).is_zero_matrix
    ok_F = (result["F"] - F_expected).applyfunc(sp.simplify).is_zero_matrix
    # Consistency of the acceleration: A * nu_dot must give back F.
    ok_acc = (result["A"] * result["nu_dot"] - result["F"]).applyfunc(sp.simplify).is_zero_matrix
    return bool(ok_A), bool(ok_F), bool(ok_acc)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true",
                        help='print {"median_s":..., "min_s":..., "sympy":...} only')
    parser.add_argument("--runs", type=int, default=7, help="timed runs (default 7)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")

    times = []
    result = None
    for _ in range(args.runs):
        clear_cache()
        t0 = time.perf_counter()
        result = derive()
        times.append(time.perf_counter() - t0)

    ok_A, ok_F, ok_acc = check(result)
    ok = ok_A and ok_F and ok_acc
    median_s = statistics.median(times)
    min_s = min(times)

    if args.json:
        print(json.dumps({
            "median_s": median_s,
            "min_s": min_s,
            "sympy": sp.__version__,
            "python": platform.python_version(),
            "runs": args.runs,
            "check": "OK" if ok else "FAIL",
        }))
    else:
        print("omni peer benchmark: section 1 (omniwheel vehicle) in SymPy")
        print(f"python {platform.python_version()}, sympy {sp.__version__}")
        print(f"runs: {args.runs}  (caches cleared before each run)")
        print("times [s]: " + ", ".join(f"{t:.4f}" for t in times))
        print(f"median: {median_s:.4f} s   min: {min_s:.4f} s")
        print()
        print("L* =", result["L_star"])
        print("A  =", result["A"].tolist())
        print("{P_a,P_b}  =", result["brackets"].tolist())
        print("{P_a,P_b}* =", result["brackets_star"].tolist())
        print("{P_a,L*}   =", result["P_L_star"])
        print("F  =", list(result["F"]))
        print("nu_dot = A^-1 F =", list(result["nu_dot"]))
        print()
        print(f"check A: {'OK' if ok_A else 'FAIL'}")
        print(f"check F: {'OK' if ok_F else 'FAIL'}")
        print(f"check A*nu_dot == F: {'OK' if ok_acc else 'FAIL'}")
        print(f"check: {'OK' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
