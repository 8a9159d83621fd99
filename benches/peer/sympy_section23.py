#!/usr/bin/env python3
"""Peer benchmark: the section-2 and section-3 analyses of the omniwheel vehicle in SymPy.

This script repeats, with SymPy only, the analyses that omni performs for sections 2 and 3 of
the reference paper ("Free and Controlled Motions of an Omniwheel Vehicle"), starting from the
equations of motion A nu' = F (so it measures the analysis, not the derivation):

  section 2 (viscous friction): the steady point nu = (0, v, 0), B = dF/dnu there,
      det(mu A - B), its zero roots and its content in mu, the Hurwitz determinants of the
      reduced polynomial, the Lienard-Chipart conditions (simplified, positive factors and
      implied conditions removed) and their leading coefficients as c -> oo;
  section 3 (constant control, u3 = -rho u1): the steady families of F = 0 in
      (p, r, omega), nu = (p, r, Lambda omega); the rotary family's quadratic, u2 as a function
      of omega, its vertex; the linearization at each family (charpoly, M0..M3, Hurwitz
      determinants, Lienard-Chipart conditions) and R = M1 M2 - M0 M3 at u1 = 0 collected in
      omega.

Each step follows omni's procedure (omni-core/src/analysis.rs): the Lienard-Chipart conditions
of c0 mu^n + ... + cn are all coefficients and Delta_{n-1}, Delta_{n-3}, ..., each freed of
provably positive factors; provably true ones, repeats and those implied by another (solve
the other for a symbol it is linear in as "other = t", t > 0, and test positivity) are left
out. "Provably positive" is SymPy's assumption system (expr.is_positive) here.

It is a peer comparison only; it is never part of omni's build or tests.

Usage:
    python3 benches/peer/sympy_section23.py            # results, checks, timings
    python3 benches/peer/sympy_section23.py --json     # one JSON object
    python3 benches/peer/sympy_section23.py --runs 3   # fewer timed runs (default 5)

Exit code 0 when every result matches omni's, 1 otherwise.
"""

import argparse
import json
import platform
import statistics
import sys
import time

import sympy as sp
from sympy.core.cache import clear_cache


# ---------------------------------------------------------------------------------------------
# Shared pieces of the analysis (the same steps as omni's `linearize_point`).
# ---------------------------------------------------------------------------------------------

def symbols():
    lam, Lam, rho, Delta, c = sp.symbols("lambda Lambda rho Delta c", positive=True)
    sigma = sp.symbols("sigma", real=True)
    nu = sp.symbols("nu1 nu2 nu3", real=True)
    mu = sp.Symbol("mu")
    return lam, Lam, rho, sigma, Delta, c, nu, mu


def mass_matrix(lam, rho, sigma):
    return sp.Matrix([
        [1 + lam**2, 0, -rho * lam**2],
        [0, 1 + 2 * lam**2, 0],
        [-rho * lam**2, 0, 1 + (2 * sigma**2 + rho**2) * lam**2],
    ])


def without_positive_factors(e):
    """e up to provably positive factors (and its numeric content), keeping the sign."""
    num, den = sp.fraction(sp.factor(e))
    if den.is_positive is not True:
        num = num * den                      # same sign as e
    coeff, factors = sp.factor_list(num)
    out = sp.Integer(1) if coeff > 0 else sp.Integer(-1)
    for f, k in factors:
        if f.is_positive:
            continue
        out *= f**k
    return sp.expand(out)


def provably_positive(e):
    return sp.expand(e).is_positive is True or sp.factor(e).is_positive is True


def implied_by(cond, by):
    """cond > 0 follows from by > 0: by = a*x + b with a of known sign, x = (t - b)/a, t > 0."""
    num, den = sp.fraction(sp.together(by))
    if den.is_positive is not True:
        return False
    t = sp.Symbol("t_slack", positive=True)
    for x in sorted(num.free_symbols, key=str):
        px = sp.Poly(num, x)
        if px.degree() != 1:
            continue
        a = px.coeff_monomial(x)
        if not (a.is_positive or (-a).is_positive):
            continue
        b = px.coeff_monomial(1)
        at = cond.subs(x, (t - b) / a)
        if provably_positive(sp.together(at)):
            return True
    return False


def without_implied(conds):
    size = lambda e: len(sp.Add.make_args(sp.expand(e)))
    order = sorted(range(len(conds)), key=lambda i: -size(conds[i]))
    kept = [True] * len(conds)
    for i in order:
        if any(j != i and kept[j] and implied_by(conds[i], conds[j]) for j in range(len(conds))):
            kept[i] = False
    return [c for c, k in zip(conds, kept) if k]


def hurwitz_determinants(coeffs):
    """coeffs = [c0, ..., cn] of c0 mu^n + ... + cn; leading minors of H_ij = c_{2j-i}."""
    n = len(coeffs) - 1
    c = lambda k: coeffs[k] if 0 <= k <= n else 0
    H = sp.Matrix(n, n, lambda i, j: c(2 * (j + 1) - (i + 1)))
    return [sp.expand(H[:k, :k].det()) for k in range(1, n + 1)]


def lienard_chipart(coeffs, hurwitz):
    n = len(coeffs) - 1
    flip = (-coeffs[0]).is_positive is True
    # As omni: the coefficients of mu^0 .. mu^n, then Delta_{n-1}, Delta_{n-3}, ...
    raw = list(coeffs[::-1]) + [hurwitz[k - 1] for k in range(n - 1, 0, -2)]
    out = []
    for e in raw:
        s = without_positive_factors(-e if flip else e)
        if provably_positive(s):
            continue
        if s not in out:
            out.append(s)
    return without_implied(out)


def linearize(A, F, nu, mu, point, given=None):
    """B, det(mu A - B) and its analysis at the steady point nu = point (after `given`)."""
    given = given or {}
    at = dict(zip(nu, point))
    at_point = lambda e: e.subs(given).subs(at)
    residual = [sp.simplify(at_point(f)) for f in F]
    steady = all(r == 0 for r in residual)
    B = sp.Matrix(F).jacobian(nu).applyfunc(lambda e: sp.cancel(at_point(e)))
    det = sp.expand((mu * A - B).det())
    num, den = sp.fraction(sp.cancel(sp.together(det)))   # den is free of mu
    pol = sp.Poly(num, mu)
    zero_roots = min(m[0] for m in pol.monoms())
    shifted = sp.Poly(sp.expand(num / mu**zero_roots), mu)
    content = sp.gcd_list(shifted.all_coeffs())
    if content.is_number or not content.is_positive:
        content = sp.Integer(1)
    reduced = [sp.expand(sp.cancel(k / content / den)) for k in shifted.all_coeffs()]
    charpoly = [sp.expand(k / den) for k in pol.all_coeffs()]   # highest power first
    hurwitz = hurwitz_determinants(reduced)
    conditions = lienard_chipart(reduced, hurwitz)
    return {
        "residual": residual, "steady": steady, "B": B, "charpoly": det,
        "M": charpoly[::-1], "zero_roots": zero_roots, "positive_factor": sp.factor(content),
        "reduced": reduced, "hurwitz": hurwitz, "conditions": conditions,
    }


def conditions_at_infinity(conds, x):
    out = []
    for e in conds:
        num, den = sp.fraction(sp.together(e))
        lead = sp.Poly(num, x).LC() / sp.Poly(den, x).LC()
        s = without_positive_factors(lead)
        if provably_positive(s) or s in out:
            continue
        out.append(s)
    return without_implied(out)


# ---------------------------------------------------------------------------------------------
# Section 2: viscous friction, the rectilinear motion nu = (0, v, 0).
# ---------------------------------------------------------------------------------------------

def analysis2():
    lam, Lam, rho, sigma, Delta, c, nu, mu = symbols()
    nu1, nu2, nu3 = nu
    v = sp.Symbol("v", real=True)
    A = mass_matrix(lam, rho, sigma)
    F = [
        nu2 * nu3 / Lam - c * (nu1 + Delta / Lam * nu3),
        -nu1 * nu3 / Lam,
        -c * Delta / Lam * (nu1 + Delta / Lam * nu3),
    ]
    lin = linearize(A, F, nu, mu, (0, v, 0))
    lin["at_infinity"] = conditions_at_infinity(lin["conditions"], c)
    lin["symbols"] = dict(lam=lam, Lam=Lam, rho=rho, sigma=sigma, Delta=Delta, c=c, v=v,
                          mu=mu, nu=nu)
    return lin


# ---------------------------------------------------------------------------------------------
# Section 3: constant control, u3 = -rho u1; steady families and their linearizations.
# ---------------------------------------------------------------------------------------------

def analysis3():
    lam, Lam, rho, sigma, _, _, nu, mu = symbols()
    nu1, nu2, nu3 = nu
    u1, u2, u3 = sp.symbols("u1 u2 u3", real=True)
    p, r, omega = sp.symbols("p r omega", real=True)
    A = mass_matrix(lam, rho, sigma)
    F = [
        nu2 * nu3 / Lam + u1 - nu1 + rho * nu3,
        -nu1 * nu3 / Lam + u2 - 2 * nu2,
        u3 + rho * nu1 - (rho**2 + 2 * sigma**2) * nu3,
    ]
    given = {u3: -rho * u1}
    unknowns = {nu1: p, nu2: r, nu3: Lam * omega}
    G = [sp.expand(f.subs(given).subs(unknowns)) for f in F]

    # Steady families, solved for (p, r, omega): omega = 0 and two radical roots.
    families = sp.solve(G, [p, r, omega], dict=True)
    rect = next(s for s in families if s[omega] == 0)
    radical = [s for s in families if s is not rect]

    # The rotary family in omni's form: solve for (p, r, u2) with omega free, which gives the
    # curve u2 = g(omega); the quadratic is the numerator of g(omega) - u2.
    curve = sp.solve(G, [p, r, u2], dict=True)
    assert len(curve) == 1
    curve = curve[0]
    quadratic = sp.expand(sp.fraction(sp.together(curve[u2] - u2))[0])
    # u2 as a function of omega from the quadratic, the vertex and the opening side.
    g = sp.solve(quadratic, u2)
    assert len(g) == 1
    g = sp.expand(g[0])
    omega0 = sp.solve(sp.diff(g, omega), omega)
    assert len(omega0) == 1
    omega0 = sp.factor(omega0[0])
    u2_0 = sp.factor(g.subs(omega, omega0))
    lead = sp.Poly(g, omega).LC()
    opens = "larger u2" if lead.is_positive else ("smaller u2" if (-lead).is_positive
                                                 else "undecided")

    # Linearizations.
    lin_rect = linearize(A, F, nu, mu,
                         (rect[p], rect[r], Lam * rect[omega]), given)
    lin_rot = linearize(A, F, nu, mu,
                        (curve[p], curve[r], Lam * omega), {**given, u2: g})

    # R = M1 M2 - M0 M3 at u1 = 0, collected in omega.
    M = lin_rot["M"]
    R = sp.expand((M[1] * M[2] - M[0] * M[3]).subs(u1, 0))
    R_poly = sp.Poly(R, omega)
    R_collected = sp.collect(R, omega, evaluate=True)

    return {
        "symbols": dict(lam=lam, Lam=Lam, rho=rho, sigma=sigma, u1=u1, u2=u2, p=p, r=r,
                        omega=omega, mu=mu),
        "A": A, "G": G, "families": families, "rect": rect, "radical": radical,
        "curve": curve, "quadratic": quadratic, "g": g, "omega0": omega0, "u2_0": u2_0,
        "opens": opens, "lin_rect": lin_rect, "lin_rot": lin_rot,
        "R": R_collected, "R_degrees": sorted(m[0] for m in R_poly.monoms()),
        "f": sp.expand(R_poly.coeff_monomial(omega**2)),
        "g0": sp.expand(R_poly.coeff_monomial(1)),
    }


# ---------------------------------------------------------------------------------------------
# Checks against omni's results (tests/section2.rs, tests/section3.rs and their snapshots).
# ---------------------------------------------------------------------------------------------

def same(a, b):
    return sp.simplify(sp.together(a - b)) == 0


def same_up_to_positive(a, b):
    return provably_positive(sp.cancel(sp.together(a / b)))


def check2(res):
    s = res["symbols"]
    lam, Lam, rho, sigma, Delta, c, v = (s[k] for k in ("lam", "Lam", "rho", "sigma", "Delta",
                                                         "c", "v"))
    a1, a3, ka3 = 1 + lam**2, 1 + (2 * sigma**2 + rho**2) * lam**2, rho * lam**2
    B = sp.Matrix([[-c, 0, v / Lam - c * Delta / Lam],
                   [0, 0, 0],
                   [-c * Delta / Lam, 0, -c * Delta**2 / Lam**2]])
    mu_coeff = c * (Delta**2 / Lam**2 * a1 + a3 + 2 * Delta / Lam * ka3) - ka3 * v / Lam
    reduced = [a1 * a3 - ka3**2, mu_coeff, c * Delta / Lam**2 * v]
    checks = {
        "F = 0 at (0, v, 0)": res["steady"],
        "B": (res["B"] - B).applyfunc(sp.simplify).is_zero_matrix,
        "one zero root": res["zero_roots"] == 1,
        "positive factor 1 + 2 lambda^2": same(res["positive_factor"], 1 + 2 * lam**2),
        "reduced quadratic": all(same(x, y) for x, y in zip(res["reduced"], reduced)),
        "Hurwitz": same(res["hurwitz"][0], mu_coeff)
        and same(res["hurwitz"][1], mu_coeff * c * Delta / Lam**2 * v),
        "conditions [v, mu coefficient]": len(res["conditions"]) == 2
        and same(res["conditions"][0], v)
        and same_up_to_positive(res["conditions"][1], mu_coeff),
        "c -> oo: [v]": len(res["at_infinity"]) == 1 and same(res["at_infinity"][0], v),
    }
    # The same leading coefficients by sympy.limit (not timed).
    lim = [sp.limit(cnd / c**sp.degree(sp.fraction(sp.together(cnd))[0], c), c, sp.oo)
           for cnd in res["conditions"]]
    checks["sympy.limit agrees with Poly LC"] = all(
        same(l, sp.Poly(sp.fraction(sp.together(cnd))[0], c).LC()
             / sp.fraction(sp.together(cnd))[1])
        for l, cnd in zip(lim, res["conditions"]))
    res["limits"] = lim
    return checks


OMNI_M = {  # snapshots/section3-rotary-charpoly.snap, in ASCII
    3: "1+3*lambda**2+lambda**2*rho**2+2*lambda**2*sigma**2+2*lambda**4+2*lambda**4*rho**2"
       "+6*lambda**4*sigma**2+4*lambda**6*sigma**2",
    2: "3+4*lambda**2+rho**2+2*sigma**2+4*lambda**2*rho**2+10*lambda**2*sigma**2"
       "+8*lambda**4*sigma**2",
    1: "2+2*rho**2+4*sigma**2+omega**2+lambda**2*rho*u1*omega/Lambda+4*lambda**2*sigma**2"
       "+2*lambda**2*rho**2*omega**2+4*lambda**2*sigma**2*omega**2",
    0: "rho*u1*omega/Lambda+2*rho**2*omega**2+4*sigma**2*omega**2",
}
OMNI_F = ("3+4*lambda**2-rho**2-2*sigma**2+4*lambda**2*rho**2+10*lambda**2*sigma**2"
          "+4*lambda**4*rho**2+16*lambda**4*sigma**2+16*lambda**4*rho**2*sigma**2"
          "+4*lambda**4*rho**4+16*lambda**4*sigma**4+8*lambda**6*rho**2*sigma**2"
          "+16*lambda**6*sigma**4")
OMNI_G = ("6+8*lambda**2+8*rho**2+16*sigma**2+16*lambda**2*rho**2+48*lambda**2*sigma**2"
          "+8*rho**2*sigma**2+2*rho**4+8*sigma**4+40*lambda**2*rho**2*sigma**2"
          "+8*lambda**2*rho**4+48*lambda**2*sigma**4+32*lambda**4*sigma**2"
          "+32*lambda**4*rho**2*sigma**2+72*lambda**4*sigma**4+32*lambda**6*sigma**4")
OMNI_ROT_CONDITIONS = [  # snapshots/section3-steady.snap, family 2
    "rho*u1*omega+2*Lambda*rho**2*omega**2+4*Lambda*sigma**2*omega**2",
    "2*Lambda+2*Lambda*rho**2+4*Lambda*sigma**2+Lambda*omega**2+4*lambda**2*Lambda*sigma**2"
    "+lambda**2*rho*u1*omega+2*lambda**2*Lambda*rho**2*omega**2"
    "+4*lambda**2*Lambda*sigma**2*omega**2",
    "Lambda*(M1*M2 - M0*M3)",
]


def check3(res):
    s = res["symbols"]
    lam, Lam, rho, sigma, u1, u2, p, r, omega = (
        s[k] for k in ("lam", "Lam", "rho", "sigma", "u1", "u2", "p", "r", "omega"))
    loc = {"lam": lam, "Lambda": Lam, "rho": rho, "sigma": sigma, "u1": u1, "omega": omega}
    # ("lambda" is a Python keyword, so it is read as "lam".)
    parse = lambda t, extra=None: sp.sympify(t.replace("lambda", "lam"),
                                             locals={**loc, **(extra or {})})
    rect, curve = res["rect"], res["curve"]
    quad = Lam * (rho**2 + 2 * sigma**2) * omega**2 + rho * u1 * omega \
        + 4 * Lam * sigma**2 - rho * u2
    lr, lo = res["lin_rect"], res["lin_rot"]
    M = lo["M"]
    checks = {
        "three solutions (omega = 0 and two radical roots)": len(res["families"]) == 3
        and len(res["radical"]) == 2,
        "rectilinear p = u1, r = u2/2, omega = 0": same(rect[p], u1) and same(rect[r], u2 / 2),
        "radical roots solve the quadratic": all(
            same(quad.subs({omega: x[omega]}), 0) and same(x[r], 2 * Lam * sigma**2 / rho)
            for x in res["radical"]),
        "quadratic Lambda(rho^2+2sigma^2)w^2 + rho u1 w + 4Lambda sigma^2 - rho u2":
            same(res["quadratic"], quad),
        "on the curve p = u1 + Lambda/rho (rho^2+2sigma^2) w, r = 2Lambda sigma^2/rho":
            same(curve[p], u1 + Lam / rho * (rho**2 + 2 * sigma**2) * omega)
            and same(curve[r], 2 * Lam * sigma**2 / rho),
        "vertex omega0 = -rho u1/(2 Lambda (rho^2+2sigma^2))":
            same(res["omega0"], -rho * u1 / (2 * Lam * (rho**2 + 2 * sigma**2))),
        "vertex u2 = 4Lambda sigma^2/rho - rho u1^2/(4Lambda(rho^2+2sigma^2))":
            same(res["u2_0"], 4 * Lam * sigma**2 / rho
                 - rho * u1**2 / (4 * Lam * (rho**2 + 2 * sigma**2))),
        "opens towards larger u2": res["opens"] == "larger u2",
        "both families steady": lr["steady"] and lo["steady"],
        "rectilinear: no zero root, conditions [4 Lambda sigma^2 - rho u2]":
            lr["zero_roots"] == 0 and len(lr["conditions"]) == 1
            and same(lr["conditions"][0], 4 * Lam * sigma**2 - rho * u2),
        "rotary M3 = det A": same(M[3], res["A"].det()),
        "rotary M0 = 2(rho^2+2sigma^2)w^2 + rho u1 w/Lambda":
            same(M[0], 2 * (rho**2 + 2 * sigma**2) * omega**2 + rho * u1 * omega / Lam),
        "rotary M0..M3 as omni's snapshot": all(same(M[k], parse(OMNI_M[k])) for k in range(4)),
        "rotary positive factor 1": lo["positive_factor"] == 1,
        "rotary conditions [M0, M1, M1 M2 - M0 M3] as omni's (up to positive factors)":
            len(lo["conditions"]) == 3 and all(
                same_up_to_positive(x, parse(t, {f"M{k}": M[k] for k in range(4)}))
                for x, t in zip(lo["conditions"], OMNI_ROT_CONDITIONS)),
        "R = f w^2 + g (degrees 0, 2 in omega)": res["R_degrees"] == [0, 2],
        "f as omni's": same(res["f"], parse(OMNI_F)),
        "g as omni's": same(res["g0"], parse(OMNI_G)),
    }
    return checks


# ---------------------------------------------------------------------------------------------

def timed(fn, runs):
    times, result = [], None
    for _ in range(runs):
        clear_cache()
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return result, times


def report2(res):
    s = res["symbols"]
    print("section 2 (friction), nu = (0, v, 0):")
    print("  residual F =", res["residual"])
    print("  B =", res["B"].tolist())
    print("  zero roots:", res["zero_roots"], "  positive factor (content in mu):",
          res["positive_factor"])
    print("  reduced (collected in mu):",
          sp.collect(sum(k * s["mu"]**i for i, k in enumerate(res["reduced"][::-1])), s["mu"]))
    for i, h in enumerate(res["hurwitz"], 1):
        print(f"  Delta{i} =", sp.factor(h))
    for cnd in res["conditions"]:
        print("  condition:", sp.factor(cnd), "> 0")
    print("  leading coefficients as c -> oo (after removing positive ones):",
          [str(x) for x in res["at_infinity"]])
    print("  sympy.limit(condition/c**deg, c, oo):", [str(sp.factor(x)) for x in res["limits"]])


def report3(res):
    s = res["symbols"]
    omega = s["omega"]
    print("section 3 (controlled), u3 = -rho*u1, nu = (p, r, Lambda*omega):")
    print("  sympy.solve(F, [p, r, omega]) gives", len(res["families"]), "solutions:")
    for x in res["families"]:
        kind = "rectilinear" if x is res["rect"] else "rotary (radical in omega)"
        print(f"    [{kind}]", {str(k): str(v) for k, v in x.items()})
    print("  sympy.solve(F, [p, r, u2]) (used for the rotary family):",
          {str(k): str(v) for k, v in res["curve"].items()})
    print("  quadratic:", sp.collect(res["quadratic"], omega), "= 0")
    print("  u2 = g(omega) =", sp.collect(res["g"], omega))
    print("  vertex: omega0 =", res["omega0"], ", u2 =", res["u2_0"],
          "; opens towards", res["opens"])
    lr, lo = res["lin_rect"], res["lin_rot"]
    print("  rectilinear family:")
    for k in range(3, -1, -1):
        print(f"    M{k} =", sp.factor(lr["M"][k]))
    print("    conditions:", [f"{x} > 0" for x in lr["conditions"]])
    print("  rotary family (on the curve u2 = g(omega)):")
    for k in range(3, -1, -1):
        print(f"    M{k} =", sp.factor(lo["M"][k]))
    print("    Hurwitz Delta1..Delta3: lengths",
          [len(sp.Add.make_args(h)) for h in lo["hurwitz"]], "terms")
    print("    conditions:", [f"{sp.factor(x)} > 0" for x in lo["conditions"]])
    print("  R = M1*M2 - M0*M3 at u1 = 0, collected in omega:")
    print("    f (omega^2) =", sp.factor(res["f"]))
    print("    g (omega^0) =", sp.factor(res["g0"]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object only")
    parser.add_argument("--runs", type=int, default=5, help="timed runs each (default 5)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")

    res2, t2 = timed(analysis2, args.runs)
    res3, t3 = timed(analysis3, args.runs)
    checks = {**{"s2: " + k: v for k, v in check2(res2).items()},
              **{"s3: " + k: v for k, v in check3(res3).items()}}
    ok = all(bool(v) for v in checks.values())
    m2, m3 = statistics.median(t2), statistics.median(t3)

    if args.json:
        print(json.dumps({
            "section2_median_s": m2, "section2_min_s": min(t2),
            "section3_median_s": m3, "section3_min_s": min(t3),
            "sympy": sp.__version__, "python": platform.python_version(),
            "runs": args.runs, "check": "OK" if ok else "FAIL",
            "failed": [k for k, v in checks.items() if not v],
        }))
        return 0 if ok else 1

    print("omni peer benchmark: sections 2 and 3 (omniwheel vehicle) in SymPy")
    print(f"python {platform.python_version()}, sympy {sp.__version__}")
    print()
    report2(res2)
    print()
    report3(res3)
    print()
    for k, v in checks.items():
        print(f"check {k}: {'OK' if v else 'FAIL'}")
    print(f"check: {'OK' if ok else 'FAIL'}")
    print()
    print(f"runs: {args.runs} each (caches cleared before each run)")
    print("section 2 times [s]: " + ", ".join(f"{t:.4f}" for t in t2))
    print("section 3 times [s]: " + ", ".join(f"{t:.4f}" for t in t3))
    print(f"section 2 analysis: {m2:.4f} s")
    print(f"section 3 analysis: {m3:.4f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
