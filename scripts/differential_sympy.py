#!/usr/bin/env python3
"""Differential test of omni's exact algebra against SymPy (issue 8).

Generates random polynomials and rational functions in 3–5 symbols with sin/cos atoms, square
roots and negative powers of nonzero symbols, deterministically from a seed; asks omni for
normal forms, products, gcds, derivatives, resultants and characteristic polynomials of 4×4
symbolic matrices (through `examples/algebra_oracle.rs`, one JSON line per query); parses omni's
ASCII answers with SymPy and checks them exactly. Not part of `cargo test`.

    python3 scripts/differential_sympy.py              # 1200 cases, seed 8
    python3 scripts/differential_sympy.py --cases 5000 --seed 1

How answers are compared (all exact, no floating point, no random evaluation points):

- Every expression lives in SymPy's rational function field QQ(gens), where gens are the
  symbols, one indeterminate S_q, C_q per atom sin q, cos q and one R_p per atom √p. Two
  expressions are equal in omni's ring iff the numerator of their difference, n1·d2 − n2·d1,
  lies in the ideal I = (S_q² + C_q² − 1, R_p² − p): the quotient ring is an integral domain
  and the denominators are nonzero there. Membership is decided by reducing S_q² → 1 − C_q²
  and R_p² → p (a Gröbner basis: the leading monomials are coprime), then testing for zero.
- normal, mul, diff, charpoly: omni's answer equals the reference computed by SymPy from the
  generated inputs (the derivative d/dq acts as ∂_q + C_q ∂_{S_q} − S_q ∂_{C_q}; the
  characteristic polynomial is det(μI − M), by DomainMatrix.charpoly on D·M with D the lcm of
  the denominators, rescaled). omni's answer is also checked to be canonical: the denominator
  has no sin or √ atom and integer coprime coefficients, and numerator and denominator are
  coprime (SymPy gcd in the free ring, after a unit monomial shift).
- gcd: omni's `gcd` is the gcd of the free polynomial ring (atoms as indeterminates), as its
  documentation says; it is compared with SymPy's gcd of the same normal forms (omni echoes
  its normal form of each argument) up to a nonzero rational constant, and checked to have
  coprime integer coefficients.
- resultant: Res_x(f, g) = det of the Sylvester matrix with f's rows first, which is SymPy's
  convention too; compared exactly (no sign or constant freedom) on omni's normal forms of
  f and g.
- For every query, omni's normal form of each argument is checked equal to the generated one.
"""

import argparse
import json
import math
import os
import random
import select
import subprocess
import sys
import time
from collections import defaultdict
from fractions import Fraction


def import_sympy():
    try:
        import sympy  # noqa: F401
    except ImportError:
        print("installing sympy for this script (pip install sympy)", file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "pip", "install", "--quiet", "sympy"])
    import sympy

    return sympy


sympy = import_sympy()
from sympy import QQ, Symbol, factorint  # noqa: E402
from sympy.parsing.sympy_parser import (  # noqa: E402
    convert_xor,
    parse_expr,
    standard_transformations,
)
from sympy.polys.fields import field  # noqa: E402
from sympy.polys.matrices import DomainMatrix  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
POOL = ["x", "y", "z", "a", "b", "c", "r", "th", "ph", "psi"]
RADICANDS = [Fraction(2), Fraction(3), Fraction(5), Fraction(6), Fraction(8), Fraction(12),
             Fraction(1, 2), Fraction(3, 4), Fraction(10), Fraction(7, 3)]
PRIMES = [2, 3, 5, 7]
OPS = ["normal", "mul", "gcd", "diff", "resultant", "charpoly"]
SHARE = {"normal": 0.15, "mul": 0.2, "gcd": 0.17, "diff": 0.2, "resultant": 0.14, "charpoly": 0.14}

# ---------------------------------------------------------------------------------------------
# Expressions as term lists: each term is (coefficient, factors), a factor ("v", name, e),
# ("sin", name, e), ("cos", name, e) or ("sqrt", radicand, 1). One structure renders both the
# ASCII text omni parses and the SymPy element the reference is computed from.
# ---------------------------------------------------------------------------------------------


def frac_text(c):
    return str(c.numerator) if c.denominator == 1 else f"{c.numerator}/{c.denominator}"


def term_text(t):
    c, fs = t
    parts = []
    if c != 1 or not fs:
        parts.append(f"({frac_text(c)})" if c < 0 or c.denominator != 1 else frac_text(c))
    for kind, what, e in fs:
        if kind == "sqrt":
            parts.append(f"sqrt({frac_text(what)})")
            continue
        base = what if kind == "v" else f"{kind}({what})"
        parts.append(base if e == 1 else (f"{base}^{e}" if e > 0 else f"{base}^({e})"))
    return "*".join(parts)


def poly_text(terms):
    return " + ".join(term_text(t) for t in terms) if terms else "0"


def expr_text(num, den):
    if den is None:
        return poly_text(num)
    return f"({poly_text(num)})/({poly_text(den)})"


def mul_terms(a, b):
    return [(ca * cb, fa + fb) for ca, fa in a for cb, fb in b]


class Ring:
    """The field QQ(gens) of one case: symbols, trig atoms of its angles, radicals, μ."""

    def __init__(self, names, first=None):
        self.names = list(names)
        order = ([first] if first else []) + [n for n in self.names if n != first]
        gens = order + [f"_S_{n}" for n in self.names] + [f"_C_{n}" for n in self.names]
        gens += [f"_R{p}" for p in PRIMES]
        self.F, *g = field(gens, QQ)
        self.R = self.F.ring
        self.gen_names = gens
        self.g = dict(zip(gens, g))
        self.pos = {n: i for i, n in enumerate(gens)}
        self.trig = [(self.pos[f"_S_{n}"], self.pos[f"_C_{n}"]) for n in self.names]
        self.rads = [(self.pos[f"_R{p}"], p) for p in PRIMES]
        self.atom_pos = {self.pos[f"_S_{n}"] for n in self.names} | {i for i, _ in self.rads}
        self.local = {n: Pair(self.R.gens[i], self.R.one, n) for i, n in enumerate(gens)}
        self.local["sin"] = lambda q: self.local[f"_S_{q.name}"]
        self.local["cos"] = lambda q: self.local[f"_C_{q.name}"]
        self.local["sqrt"] = lambda k: Pair.lift(self.R, self.sqrt_expr(as_fraction(k)))

    def sqrt_expr(self, k):
        """√k for a positive rational k as s·√p₁⋯√p_j (a SymPy expression in the R_p)."""
        square, rest = 1, []
        for p, e in factorint(k.numerator * k.denominator).items():
            square *= p ** (e // 2)
            if e % 2:
                rest.append(p)
        out = sympy.Rational(square, k.denominator)
        for p in rest:
            out *= Symbol(f"_R{p}")
        return out

    def sqrt_elem(self, k):
        return self.F.from_expr(self.sqrt_expr(k))

    def term(self, t):
        c, fs = t
        out = self.F(QQ(c.numerator, c.denominator))
        for kind, what, e in fs:
            if kind == "sqrt":
                out *= self.sqrt_elem(what)
            else:
                key = what if kind == "v" else f"_{'S' if kind == 'sin' else 'C'}_{what}"
                out *= self.g[key] ** e
        return out

    def poly(self, terms):
        out = self.F(0)
        for t in terms:
            out += self.term(t)
        return out

    def expr(self, num, den):
        return self.poly(num) if den is None else self.poly(num) / self.poly(den)

    def parse(self, text):
        """omni's ASCII form, read by SymPy's parser (^ as **) and evaluated into a
        numerator/denominator pair of polynomials of QQ[gens] (no cancellation, so that a long
        answer reads in linear time)."""
        e = parse_expr(text, local_dict=self.local,
                       transformations=standard_transformations + (convert_xor,))
        return Pair.lift(self.R, e)

    def reduce(self, p):
        """The normal form of a polynomial modulo S² + C² − 1 and R_p² − p."""
        out = defaultdict(lambda: QQ(0))
        for monom, c in p.items():
            m = list(monom)
            for i, prime in self.rads:
                if m[i] >= 2:
                    c = c * prime ** (m[i] // 2)
                    m[i] %= 2
            partial = [(m, c)]
            for si, ci in self.trig:
                e = m[si]
                if e < 2:
                    continue
                k, nxt = e // 2, []
                for mm, cc in partial:
                    for j in range(k + 1):
                        m2 = list(mm)
                        m2[si] = e % 2
                        m2[ci] += 2 * j
                        nxt.append((m2, cc * sympy.binomial(k, j) * (-1) ** j))
                partial = nxt
            for mm, cc in partial:
                out[tuple(mm)] += cc
        return {m: c for m, c in out.items() if c != 0}

    def as_poly(self, f):
        """A field element with a constant denominator as a polynomial (SymPy keeps rational
        coefficients as an integer denominator)."""
        assert f.denom.is_ground, f"{f.as_expr()} is not a polynomial"
        return f.numer.mul_ground(QQ(1) / f.denom.LC)

    def is_zero(self, p):
        return not self.reduce(p)

    def equal(self, a, b):
        return self.is_zero(a.numer * b.denom - b.numer * a.denom)

    def has_atom(self, p):
        return any(m[i] > 0 for m in p.monoms() for i in self.atom_pos)

    def diff(self, f, name):
        """d/dq of numer/denom by the quotient rule, with d/dq = ∂_q + C_q ∂_{S_q} − S_q ∂_{C_q}
        (a derivation of the quotient ring); returns a Pair (no cancellation)."""
        x, s_, c_ = (self.R.gens[self.pos[k]] for k in (name, f"_S_{name}", f"_C_{name}"))

        def d(p):
            return p.diff(x) + c_ * p.diff(s_) - s_ * p.diff(c_)

        n, den = f.numer, f.denom
        return Pair(d(n) * den - n * d(den), den * den)


def as_fraction(k):
    if isinstance(k, Pair):
        assert k.numer.is_ground and k.denom.is_ground, "sqrt of a nonconstant"
        k = k.numer.LC / k.denom.LC
        return Fraction(int(QQ.numer(k)), int(QQ.denom(k)))
    return Fraction(int(k.p), int(k.q))


class Pair:
    """numer/denom, polynomials of one ring, with the arithmetic of fractions but without
    cancellation: what omni's answers are evaluated into."""

    __slots__ = ("numer", "denom", "name")

    def __init__(self, numer, denom, name=None):
        self.numer, self.denom, self.name = numer, denom, name

    @staticmethod
    def lift(ring, x):
        if isinstance(x, Pair):
            return x
        x = sympy.sympify(x)
        if x.is_Rational:
            return Pair(ring(QQ(int(x.p), int(x.q))), ring.one)
        return Pair(ring.from_expr(x), ring.one)  # a product of radical atoms

    def _o(self, o):
        return o if isinstance(o, Pair) else Pair.lift(self.numer.ring, o)

    def __add__(self, o):
        o = self._o(o)
        if self.denom == o.denom:
            return Pair(self.numer + o.numer, self.denom)
        return Pair(self.numer * o.denom + o.numer * self.denom, self.denom * o.denom)

    __radd__ = __add__

    def __neg__(self):
        return Pair(-self.numer, self.denom)

    def __sub__(self, o):
        return self + (-self._o(o))

    def __rsub__(self, o):
        return self._o(o) - self

    def __mul__(self, o):
        o = self._o(o)
        return Pair(self.numer * o.numer, self.denom * o.denom)

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = self._o(o)
        if o.numer.is_ground:  # a constant divisor scales the numerator
            c = o.numer.LC
            return Pair(self.numer * o.denom.mul_ground(QQ(1) / c), self.denom)
        return Pair(self.numer * o.denom, self.denom * o.numer)

    def __rtruediv__(self, o):
        return self._o(o) / self

    def __pow__(self, e):
        e = int(e)
        if e >= 0:
            return Pair(self.numer ** e, self.denom ** e)
        return Pair(self.denom ** -e, self.numer ** -e)


# ---------------------------------------------------------------------------------------------
# Random cases.
# ---------------------------------------------------------------------------------------------


class Case:
    def __init__(self, op, symbols, args, var=None):
        self.op, self.symbols, self.args, self.var = op, symbols, args, var

    def names(self):
        return [s["name"] for s in self.symbols]

    def query(self):
        q = {"op": self.op, "symbols": self.symbols,
             "args": [expr_text(n, d) for n, d in self.args]}
        if self.var:
            q["var"] = self.var
        return q

    def size(self):
        return sum(len(n) + len(d or []) for n, d in self.args)


class Gen:
    def __init__(self, rng):
        self.rng = rng

    def symbols(self, extra=None):
        r = self.rng
        names = r.sample(POOL, r.randint(3, 5))
        syms = []
        for n in names:
            if r.random() < 0.4:
                syms.append({"name": n, "kind": "coordinate", "sign": "real"})
            else:
                syms.append({"name": n, "kind": "parameter",
                             "sign": r.choice(["real", "real", "nonzero", "positive"])})
        if extra:
            syms.insert(r.randint(0, len(syms)), {"name": extra, "kind": "other", "sign": "real"})
        return syms

    def coef(self):
        r = self.rng
        return Fraction(r.choice([-1, 1]) * r.randint(1, 9), r.choice([1, 1, 1, 2, 3, 4, 7]))

    def term(self, syms, angles, maxdeg=2, neg=False, atoms=True, rad=True, exclude=()):
        r = self.rng
        fs = []
        plain = [s for s in syms if s["name"] not in exclude]
        for s in r.sample(plain, min(len(plain), r.choice([0, 1, 1, 2, 2, 3]))):
            e = r.randint(1, maxdeg)
            if neg and s["sign"] != "real" and r.random() < 0.3:
                e = -e
            fs.append(("v", s["name"], e))
        if atoms and angles and r.random() < 0.55:
            q = r.choice(angles)
            kinds = r.choice([["sin"], ["cos"], ["sin", "cos"]])
            for k in kinds:
                fs.append((k, q, r.randint(1, 3)))
        if rad and r.random() < 0.2:
            fs.append(("sqrt", r.choice(RADICANDS), 1))
        r.shuffle(fs)
        return (self.coef(), fs)

    def poly(self, syms, angles, lo=1, hi=4, **kw):
        return [self.term(syms, angles, **kw) for _ in range(self.rng.randint(lo, hi))]

    def angles(self, syms):
        return self.rng.sample([s["name"] for s in syms], self.rng.randint(1, 2))

    def rational(self, ring, syms, angles, poly_prob=0.25):
        r = self.rng
        num = self.poly(syms, angles, neg=True)
        if r.random() < poly_prob:
            return (num, None)
        while True:
            den = self.poly(syms, angles, 1, 3, neg=True, rad=r.random() < 0.5)
            if r.random() < 0.3:
                # A common factor, which the canonical form must cancel.
                common = self.poly(syms, angles, 1, 2, atoms=r.random() < 0.5, rad=False)
                num, den = mul_terms(num, common), mul_terms(den, common)
            if not ring.is_zero(ring.poly(den).numer):
                return (num, den)

    def case(self, op):
        r = self.rng
        if op == "charpoly":
            syms = self.symbols(extra="mu")
        else:
            syms = self.symbols()
        plain = [s for s in syms if s["name"] != "mu"]
        ring = Ring([s["name"] for s in syms])
        angles = self.angles(plain)
        if op == "normal":
            return Case(op, syms, [self.rational(ring, plain, angles, 0.1)])
        if op == "mul":
            return Case(op, syms, [self.rational(ring, plain, angles) for _ in range(2)])
        if op == "diff":
            var = r.choice(angles) if r.random() < 0.6 else r.choice(plain)["name"]
            return Case(op, syms, [self.rational(ring, plain, angles)], var)
        if op == "gcd":
            # A common factor g (atoms allowed) times cofactors without sin or √, so that the
            # products need no reduction and g divides both; sometimes unrelated operands.
            kw = dict(neg=False)
            g = self.poly(plain, angles, 1, 3, **kw)
            if r.random() < 0.15:
                a = self.poly(plain, angles, 1, 4, **kw)
                b = self.poly(plain, angles, 1, 4, **kw)
            else:
                cof = lambda: [  # noqa: E731
                    (c, [f for f in fs if f[0] not in ("sin", "sqrt")])
                    for c, fs in self.poly(plain, angles, 1, 3, rad=False, **kw)
                ]
                g = [(c, sin_at_most_once(fs)) for c, fs in g]
                a, b = mul_terms(g, cof()), mul_terms(g, cof())
            return Case(op, syms, [(a, None), (b, None)])
        if op == "resultant":
            var = r.choice(plain)["name"]
            args = []
            for _ in range(2):
                terms = []
                deg = r.randint(1, 3)
                for k in range(deg + 1):
                    if k < deg and r.random() < 0.3:
                        continue
                    for c, fs in self.poly(plain, angles, 1, 2, exclude=(var,),
                                           atoms=r.random() < 0.7):
                        terms.append((c, fs + ([("v", var, k)] if k else [])))
                args.append((terms, None))
            return Case(op, syms, args, var)
        if op == "charpoly":
            entries = []
            rational_left = r.choice([0, 0, 1, 2])
            for _ in range(16):
                u = r.random()
                if u < 0.2:
                    entries.append(([], None))
                elif rational_left and u < 0.35:
                    rational_left -= 1
                    entries.append(self.small_rational(ring, plain, angles))
                else:
                    entries.append((self.poly(plain, angles, 1, 2, neg=False, maxdeg=2), None))
            return Case(op, syms, entries, "mu")
        raise ValueError(op)

    def small_rational(self, ring, syms, angles):
        while True:
            num = self.poly(syms, angles, 1, 2)
            den = self.poly(syms, angles, 1, 2, atoms=self.rng.random() < 0.4,
                            rad=self.rng.random() < 0.3)
            if not ring.is_zero(ring.poly(den).numer):
                return (num, den)


def sin_at_most_once(fs):
    """A factor list with at most one sin factor, at exponent 1 (g stays free of sin²)."""
    out, seen = [], False
    for f in fs:
        if f[0] == "sin":
            if seen:
                continue
            seen = True
            f = ("sin", f[1], 1)
        out.append(f)
    return out


# ---------------------------------------------------------------------------------------------
# Checking one answer.
# ---------------------------------------------------------------------------------------------


def check(case, ans):
    """None when omni's answer agrees with SymPy, else a description of the disagreement."""
    if not ans.get("ok"):
        return f"omni error: {ans.get('error')}"
    ring = Ring(case.names(), first=case.var if case.op == "resultant" else None)
    gen = [ring.expr(n, d) for n, d in case.args]
    normal = [ring.parse(t) for t in ans["args"]]
    for i, (g, n) in enumerate(zip(gen, normal)):
        if not ring.equal(g, n):
            return f"argument {i}: omni's normal form {ans['args'][i]!r} differs from the input"
    result = ring.parse(ans["result"])
    op = case.op
    if op == "normal":
        want = gen[0]
    elif op == "mul":
        want = gen[0] * gen[1]
    elif op == "diff":
        want = ring.diff(gen[0], case.var)
    elif op == "gcd":
        a, b = ring.as_poly(normal[0]), ring.as_poly(normal[1])
        want_g = a.gcd(b)
        if result.denom != 1:
            return "gcd has a denominator"
        got = result.numer
        if got == 0 or want_g == 0:
            return None if got == want_g else f"gcd zero mismatch: SymPy {want_g.as_expr()}"
        ratio = ring.F(got) / ring.F(want_g)
        if not (ratio.numer.is_ground and ratio.denom.is_ground):
            return f"gcd differs: SymPy {want_g.as_expr()}"
        coeffs = [c for c in got.coeffs()]
        if any(QQ.denom(c) != 1 for c in coeffs) or content(coeffs) != 1:
            return "gcd not normalized to coprime integer coefficients"
        return None
    elif op == "resultant":
        f, g = ring.as_poly(normal[0]), ring.as_poly(normal[1])
        want = ring.F(f.resultant(g).set_ring(ring.R))
        # SymPy's subresultant PRS swaps f and g when deg f < deg g without the sign
        # (−1)^(deg f · deg g) (sympy/sympy#10666, open in 1.14): put it back.
        m, n = f.degree(), g.degree()
        if m < n and (m * n) % 2 == 1:
            want = -want
    elif op == "charpoly":
        want = charpoly_reference(ring, gen)
    else:
        raise ValueError(op)
    if not ring.equal(result, want):
        return f"result differs: SymPy {want.as_expr()}"
    if op in ("normal", "mul", "diff", "charpoly"):
        return canonical(ring, ans)
    return None


def content(coeffs):
    """The gcd of integer coefficients."""
    return math.gcd(*[int(c) for c in coeffs])


def charpoly_reference(ring, entries):
    n = int(round(len(entries) ** 0.5))
    # Monic lcm of the denominators (over QQ the constants are absorbed by as_poly).
    d = ring.R(1)
    for e in entries:
        d = d.lcm(e.denom)
    K = ring.R.to_domain()
    rows = [[K.convert(ring.as_poly(entries[i * n + j] * ring.F(d))) for j in range(n)]
            for i in range(n)]
    coeffs = DomainMatrix(rows, (n, n), K).charpoly()
    mu = ring.F(ring.g["mu"])
    df = ring.F(d)
    # χ_M(μ) = χ_{DM}(Dμ)/Dⁿ = Σ c_k μ^{n−k} / D^k.
    out = ring.F(0)
    for k, c in enumerate(coeffs):
        out += ring.F(c) * mu ** (n - k) / df ** k
    return out


def canonical(ring, ans):
    num = ring.parse(ans["numer"])
    den = ring.parse(ans["denom"])
    if den.denom != 1 or not den.numer.monoms() or ring.has_atom(den.numer):
        return f"denominator {ans['denom']!r} is not an atom-free polynomial"
    cs = den.numer.coeffs()
    if any(QQ.denom(c) != 1 for c in cs) or content(cs) != 1:
        return f"denominator {ans['denom']!r} lacks coprime integer coefficients"
    # num may carry negative powers of nonzero symbols: its SymPy denominator is a monomial.
    if len(num.denom.monoms()) != 1:
        return f"numerator {ans['numer']!r} is not a Laurent polynomial"
    g = num.numer.gcd(den.numer)
    if not g.is_ground:
        return f"numerator and denominator share the factor {g.as_expr()}"
    return None


# ---------------------------------------------------------------------------------------------
# Running omni.
# ---------------------------------------------------------------------------------------------


def run_oracle(cases, command, limit=20.0):
    """omni's answers, one query at a time; a query unanswered after `limit` seconds gets
    {"ok": false, "timeout": true} and the oracle is restarted for the rest."""
    answers, proc = [], None
    for case in cases:
        if proc is None:
            proc = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=subprocess.DEVNULL, text=True, cwd=ROOT)
        proc.stdin.write(json.dumps(case.query()) + "\n")
        proc.stdin.flush()
        ready, _, _ = select.select([proc.stdout], [], [], limit)
        if ready:
            line = proc.stdout.readline()
            if not line:
                sys.exit("the oracle ended without answering")
            answers.append(json.loads(line))
        else:
            proc.kill()
            proc.wait()
            proc = None
            answers.append({"ok": False, "timeout": True,
                            "error": f"no answer within {limit:g} s"})
    if proc is not None:
        proc.stdin.close()
        proc.wait()
    return answers


def safe_check(case, ans):
    try:
        return check(case, ans)
    except Exception as e:  # a failure to read omni's answer is a disagreement too
        return f"checker exception: {type(e).__name__}: {e}"


def mutate(case, ans):
    """omni's answer with one deliberate error: a gcd times a nonconstant factor, any other
    result plus a small term (the normal form of the arguments is left as omni gave it)."""
    bad = dict(ans)
    name = case.symbols[0]["name"] if case.symbols[0]["name"] != "mu" else case.symbols[1]["name"]
    if case.op == "gcd":
        bad["result"] = f"({ans['result']})*({name} + 1)"
    else:
        bad["result"] = f"({ans['result']}) + {name}/7"
    return bad


def shrink(case, command, rounds=40):
    """Greedily drops terms and entries while the case still fails."""
    for _ in range(rounds):
        cands = []
        for i, (num, den) in enumerate(case.args):
            for part in ("num", "den"):
                terms = num if part == "num" else den
                if terms is None:
                    continue
                for k in range(len(terms)):
                    t2 = terms[:k] + terms[k + 1:]
                    if part == "den" and not t2:
                        continue
                    args = list(case.args)
                    args[i] = (t2, den) if part == "num" else (num, t2)
                    cands.append(Case(case.op, case.symbols, args, case.var))
                for k, (c, fs) in enumerate(terms):
                    if c != 1 or fs:
                        t2 = terms[:k] + [(Fraction(1), fs[1:] if c == 1 else fs)] + terms[k + 1:]
                        args = list(case.args)
                        args[i] = (t2, den) if part == "num" else (num, t2)
                        cands.append(Case(case.op, case.symbols, args, case.var))
        if not cands:
            return case
        answers = run_oracle(cands, command)
        for c, a in zip(cands, answers):
            ring = Ring(c.names())
            if any(d is not None and ring.is_zero(ring.poly(d).numer) for _, d in c.args):
                continue
            if safe_check(c, a):
                case = c
                break
        else:
            return case
    return case


def build_oracle():
    """`cargo build --release --example algebra_oracle`, returning the executable's path (run
    directly, so that a query over the time limit can be stopped by ending one process)."""
    out = subprocess.run(["cargo", "build", "--release", "--example", "algebra_oracle",
                          "--message-format=json"], cwd=ROOT, check=True,
                         stdout=subprocess.PIPE, text=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and \
                msg["target"]["name"] == "algebra_oracle":
            return msg["executable"]
    sys.exit("cargo built no algebra_oracle executable")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=1200, help="number of cases (default 1200)")
    ap.add_argument("--seed", type=int, default=8, help="random seed (default 8)")
    ap.add_argument("--oracle", help="path of a built algebra_oracle (default: cargo run)")
    ap.add_argument("--limit", type=float, default=20.0,
                    help="seconds omni may take on one query (default 20)")
    ap.add_argument("--no-shrink", action="store_true", help="report failures unshrunk")
    ap.add_argument("--mutants", type=int, default=60,
                    help="answers deliberately corrupted to show the checks catch them "
                         "(default 60; 0 to skip)")
    ap.add_argument("--shard", default="0/1",
                    help="K/N: check only cases K, K+N, K+2N, … of the seed's list, so that N "
                         "processes share one run (default 0/1, all of them)")
    opts = ap.parse_args()
    shard, shards = (int(x) for x in opts.shard.split("/"))
    if not 0 <= shard < shards:
        ap.error("--shard K/N needs 0 <= K < N")
    command = [opts.oracle] if opts.oracle else [build_oracle()]
    rng = random.Random(opts.seed)
    gen = Gen(rng)
    counts = {op: max(1, round(opts.cases * SHARE[op])) for op in OPS}
    counts["mul"] += opts.cases - sum(counts.values())
    t0 = time.perf_counter()
    cases = [gen.case(op) for op in OPS for _ in range(counts[op])]
    rng.shuffle(cases)
    cases = cases[shard::shards]
    t_gen = time.perf_counter() - t0
    t1 = time.perf_counter()
    answers = run_oracle(cases, command, opts.limit)
    t_oracle = time.perf_counter() - t1
    stats = {op: {"cases": 0, "agree": 0, "disagree": 0, "timeout": 0, "omni_us": 0,
                  "check_s": 0.0} for op in OPS}
    timeouts = []
    failures = []
    for k, (case, ans) in enumerate(zip(cases, answers)):
        if k % 25 == 0:
            done = sum(v["cases"] for v in stats.values())
            bad = sum(v["disagree"] for v in stats.values())
            print(f"[{time.perf_counter() - t0:7.0f} s] checked {done} of {len(cases)}, "
                  f"{bad} disagreements", file=sys.stderr, flush=True)
        s = stats[case.op]
        t = time.perf_counter()
        s["cases"] += 1
        if ans.get("timeout"):
            s["timeout"] += 1
            timeouts.append(case)
            continue
        why = safe_check(case, ans)
        s["check_s"] += time.perf_counter() - t
        s["omni_us"] += ans.get("micros", 0)
        if why:
            s["disagree"] += 1
            failures.append((case, why))
        else:
            s["agree"] += 1
    caught = 0
    mutants = [(c, mutate(c, a)) for c, a in zip(cases, answers) if a.get("ok")][:opts.mutants]
    for case, bad in mutants:
        caught += safe_check(case, bad) is not None
    total = time.perf_counter() - t0
    print(f"SymPy {sympy.__version__}, seed {opts.seed}, shard {shard}/{shards}, "
          f"{len(cases)} cases")
    print(f"{'operation':<10} {'cases':>6} {'agree':>6} {'disagree':>8} {'timeout':>7} "
          f"{'omni ms':>9} {'SymPy s':>8}")
    for op in OPS:
        s = stats[op]
        print(f"{op:<10} {s['cases']:>6} {s['agree']:>6} {s['disagree']:>8} {s['timeout']:>7} "
              f"{s['omni_us'] / 1000:>9.1f} {s['check_s']:>8.1f}")
    print(f"generation {t_gen:.1f} s, oracle process {t_oracle:.1f} s, total {total:.1f} s")
    print(f"corrupted answers caught: {caught} of {len(mutants)}")
    if caught != len(mutants):
        print("the checks missed a corrupted answer")
        return 1
    status = 0
    if timeouts:
        status = 1
        print(f"{len(timeouts)} queries unanswered within {opts.limit:g} s (a performance "
              "finding, not a disagreement); the smallest:")
        print(json.dumps(min(timeouts, key=Case.size).query()))
    if not failures:
        print("0 disagreements")
        return status
    print(f"{len(failures)} disagreements")
    by_op = {}
    for case, why in failures:
        if case.op not in by_op or case.size() < by_op[case.op][0].size():
            by_op[case.op] = (case, why)
    for op, (case, why) in by_op.items():
        if not opts.no_shrink:
            case = shrink(case, command)
            why = safe_check(case, run_oracle([case], command)[0])
        print(f"\nminimal failing {op} case: {why}")
        print(json.dumps(case.query()))
        print(json.dumps(run_oracle([case], command)[0]))
    return 1


if __name__ == "__main__":
    sys.exit(main())
