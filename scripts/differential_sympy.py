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
  coprime in the free ring (after a unit monomial shift): proved by univariate images mod a
  prime (`coprime_certificate`, a proof, not a sample), or else by SymPy's gcd.
- gcd: omni's `gcd` is the gcd of the free polynomial ring (atoms as indeterminates), as its
  documentation says; it is compared with SymPy's gcd of the same normal forms (omni echoes
  its normal form of each argument) up to a nonzero rational constant, and checked to have
  coprime integer coefficients.
- resultant: Res_x(f, g) = det of the Sylvester matrix with f's rows first, computed as that
  determinant (DomainMatrix, division-free) and compared exactly (no sign or constant
  freedom) on omni's normal forms of f and g.
- For every query, omni's normal form of each argument is checked equal to the generated one.

Speed (seed 8 went from hours to minutes): each case's ring has only the atoms that occur;
omni's answers are read by a small reader, checked against SymPy's parser at the start of
each run; gmpy2 backs SymPy's integers. A check over `--check-limit` CPU seconds is reported
as not decided, and not counted as checked. `--log FILE` keeps one JSON line per case.
"""

import argparse
import json
import math
import os
import random
import re
import select
import signal
import subprocess
import sys
import time
from collections import defaultdict
from fractions import Fraction


def import_sympy():
    """SymPy, installed if missing, with gmpy2 (SymPy then takes its integers and rationals
    from GMP, several times faster than its pure-Python ones)."""
    import importlib.util

    missing = [m for m in ("sympy", "gmpy2") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"installing {' '.join(missing)} for this script (pip install sympy gmpy2)",
              file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "pip", "install", "--quiet", *missing])
    import sympy

    return sympy


sympy = import_sympy()
from sympy.external.gmpy import GROUND_TYPES  # noqa: E402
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
ATOM_RE = re.compile(r"\b(?:sin|cos)\(\s*([A-Za-z_]\w*)\s*\)")
SQRT_RE = re.compile(r"\bsqrt\(\s*([-0-9/() ]+?)\s*\)")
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

    def __init__(self, names, first=None, angles=None, primes=None):
        """`angles` (default: every name) get the atoms S_q, C_q; `primes` (default: PRIMES)
        the atoms R_p. SymPy's dense algorithms (resultant, gcd) pay for every generator, even
        an absent one, so `check` passes only those that occur (`Ring.used`)."""
        self.names = list(names)
        angles = self.names if angles is None else [n for n in self.names if n in angles]
        primes = PRIMES if primes is None else sorted(primes)
        order = ([first] if first else []) + [n for n in self.names if n != first]
        gens = order + [f"_S_{n}" for n in angles] + [f"_C_{n}" for n in angles]
        gens += [f"_R{p}" for p in primes]
        self.F, *g = field(gens, QQ)
        self.R = self.F.ring
        self.gen_names = gens
        self.g = dict(zip(gens, g))
        self.pos = {n: i for i, n in enumerate(gens)}
        self.trig = [(self.pos[f"_S_{n}"], self.pos[f"_C_{n}"]) for n in angles]
        self.rads = [(self.pos[f"_R{p}"], p) for p in primes]
        self.atom_pos = {self.pos[f"_S_{n}"] for n in angles} | {i for i, _ in self.rads}
        self.terms = {}  # the Reader's atoms
        self.local = {n: Pair(self.R.gens[i], self.R.one, n) for i, n in enumerate(gens)}
        self.local["sin"] = lambda q: self.local[f"_S_{q.name}"]
        self.local["cos"] = lambda q: self.local[f"_C_{q.name}"]
        self.local["sqrt"] = lambda k: Pair.lift(self.R, self.sqrt_expr(as_fraction(k)))

    @staticmethod
    def used(names, texts):
        """The angles q with sin q or cos q and the primes p with √p in `texts` (a superset:
        every radicand's primes of odd exponent)."""
        angles, primes = set(), set()
        for t in texts:
            angles.update(m[1] for m in ATOM_RE.finditer(t))
            for m in SQRT_RE.finditer(t):
                k = Fraction(m[1].replace(" ", "").strip("()"))
                primes.update(p for p, e in factorint(k.numerator * k.denominator).items()
                              if e % 2)
        return angles & set(names), primes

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
        """omni's ASCII form, read into a numerator/denominator pair of polynomials of
        QQ[gens] (no cancellation, so that a long answer reads in linear time). A small
        recursive-descent reader (`Reader`): SymPy's `parse_expr` spent most of a check
        tokenizing and building expression trees. `parse_sympy` is the reference it is
        compared with at the start of every run."""
        return Reader(self, text).read()

    def parse_sympy(self, text):
        """omni's ASCII form, read by SymPy's parser (^ as **) and evaluated into a Pair."""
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
                        nxt.append((m2, cc * (-math.comb(k, j) if j % 2 else math.comb(k, j))))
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
        x = self.R.gens[self.pos[name]]
        if f"_S_{name}" not in self.pos:  # no sin or cos of this symbol in the ring

            def d(p):
                return p.diff(x)
        else:
            s_, c_ = (self.R.gens[self.pos[k]] for k in (f"_S_{name}", f"_C_{name}"))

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


TOKEN_RE = re.compile(r"\s*(?:(\d+)|([A-Za-z_]\w*)|(.))")


class Reader:
    """A reader of omni's ASCII form: sums, products, quotients, integer powers, parentheses,
    integers, symbols, sin(q), cos(q) and sqrt(k) for a rational k. Products of atoms stay
    Laurent polynomials (dicts monomial → coefficient, exponents of any sign) and become a
    Pair only when divided by a sum; anything else is an error."""

    def __init__(self, ring, text):
        self.ring, self.n = ring, ring.R.ngens
        self.toks = [(m[1], m[2], m[3]) for m in TOKEN_RE.finditer(text) if m[0].strip()]
        self.i = 0

    def read(self):
        v = self.sum()
        if self.i != len(self.toks):
            raise ValueError(f"unexpected token {self.toks[self.i]}")
        return self.pair(v)

    def peek(self):
        return self.toks[self.i][2] if self.i < len(self.toks) else None

    def take(self, op):
        if self.peek() != op:
            raise ValueError(f"expected {op!r} at token {self.i}")
        self.i += 1

    # Values: dict (a Laurent polynomial) or Pair.
    def pair(self, v):
        if isinstance(v, Pair):
            return v
        R = self.ring.R
        if not v:
            return Pair(R.zero, R.one)
        low = [min(0, *(m[k] for m in v)) for k in range(self.n)]
        numer = R.from_dict({tuple(e - l for e, l in zip(m, low)): c for m, c in v.items()})
        return Pair(numer, R.from_dict({tuple(-l for l in low): QQ(1)}))

    def add(self, a, b, sign):
        if isinstance(a, dict) and isinstance(b, dict):
            out = dict(a)
            for m, c in b.items():
                c = out.get(m, 0) + (c if sign > 0 else -c)
                if c:
                    out[m] = c
                else:
                    out.pop(m, None)
            return out
        return self.pair(a) + self.pair(b) if sign > 0 else self.pair(a) - self.pair(b)

    def mul(self, a, b):
        if isinstance(a, dict) and isinstance(b, dict):
            if len(a) == 1 and len(b) == 1:
                (ma, ca), = a.items()
                (mb, cb), = b.items()
                return {tuple(map(int.__add__, ma, mb)): ca * cb}
            out = {}
            for ma, ca in a.items():
                for mb, cb in b.items():
                    m = tuple(x + y for x, y in zip(ma, mb))
                    c = out.get(m, 0) + ca * cb
                    if c:
                        out[m] = c
                    else:
                        out.pop(m, None)
            return out
        return self.pair(a) * self.pair(b)

    def div(self, a, b):
        if isinstance(b, dict) and len(b) == 1:
            (mb, cb), = b.items()
            inv = {tuple(-x for x in mb): 1 / cb}
            return self.mul(a, inv)
        return self.pair(a) / self.pair(b)

    def power(self, a, e):
        if isinstance(a, dict) and len(a) == 1:
            (m, c), = a.items()
            return {tuple(e * x for x in m): c ** e}
        if isinstance(a, dict) and e >= 0:
            if e < 0:
                a, e = self.div({(0,) * self.n: QQ(1)}, a), -e
            out = {(0,) * self.n: QQ(1)}
            for _ in range(e):
                out = self.mul(out, a)
            return out
        return self.pair(a) ** e

    def sum(self):
        v = self.product()
        while self.peek() in ("+", "-"):
            sign = 1 if self.peek() == "+" else -1
            self.i += 1
            v = self.add(v, self.product(), sign)
        return v

    def product(self):
        v = self.unary()
        while self.peek() in ("*", "/"):
            op = self.peek()
            self.i += 1
            w = self.unary()
            v = self.mul(v, w) if op == "*" else self.div(v, w)
        return v

    def unary(self):
        if self.peek() == "-":
            self.i += 1
            return self.mul({(0,) * self.n: QQ(-1)}, self.unary())
        if self.peek() == "+":
            self.i += 1
            return self.unary()
        v = self.atom()
        if self.peek() == "^":
            self.i += 1
            v = self.power(v, self.exponent())
        return v

    def exponent(self):
        if self.peek() == "(":
            self.i += 1
            e = self.exponent()
            self.take(")")
            return e
        if self.peek() == "-":
            self.i += 1
            return -self.exponent()
        num, _, _ = self.toks[self.i]
        if num is None:
            raise ValueError("an exponent that is not an integer")
        self.i += 1
        return int(num)

    def atom(self):
        if self.i >= len(self.toks):
            raise ValueError("unexpected end")
        num, name, op = self.toks[self.i]
        self.i += 1
        zero = (0,) * self.n
        if num is not None:
            return {zero: QQ(int(num))}
        if op == "(":
            v = self.sum()
            self.take(")")
            return v
        if op is not None:
            raise ValueError(f"unexpected {op!r}")
        pos = self.ring.pos
        if name in ("sin", "cos", "sqrt"):
            self.take("(")
            if name == "sqrt":
                k = self.pair(self.sum())
                self.take(")")
                if not (k.numer.is_ground and k.denom.is_ground):
                    raise ValueError("sqrt of a nonconstant")
                return self.gen_term(self.ring.sqrt_expr(as_fraction(k)))
            q = self.toks[self.i][1]
            self.i += 1
            self.take(")")
            return self.gen_term(Symbol(f"_{'S' if name == 'sin' else 'C'}_{q}"))
        if name not in pos or name.startswith("_"):
            raise ValueError(f"unknown symbol {name}")
        return self.gen_term(Symbol(name))

    def gen_term(self, e):
        """A product of generators times a rational (a SymPy expression) as one term."""
        cache = self.ring.terms
        if e not in cache:
            cache[e] = self.term_of(e)
        return dict(cache[e])

    def term_of(self, e):
        c, m = QQ(1), [0] * self.n
        for f in sympy.Mul.make_args(e):
            if f.is_Rational:
                c *= QQ(int(f.p), int(f.q))
            else:
                m[self.ring.pos[f.name]] += 1  # KeyError: an atom the ring lacks
        return {tuple(m): c}


class Pair:
    """numer/denom, polynomials of one ring, with the arithmetic of fractions but without
    cancellation: what omni's answers are evaluated into."""

    __slots__ = ("numer", "denom", "name")

    def __init__(self, numer, denom, name=None):
        self.numer, self.denom, self.name = numer, denom, name

    def as_expr(self):
        return self.numer.as_expr() / self.denom.as_expr()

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


def check(case, ans, full=False):
    """None when omni's answer agrees with SymPy, else a description of the disagreement.
    The ring has the atoms that occur in the inputs or in omni's answer (all of them with
    `full`)."""
    if not ans.get("ok"):
        return f"omni error: {ans.get('error')}"
    first = case.var if case.op == "resultant" else None
    if full:
        ring = Ring(case.names(), first=first)
    else:
        texts = case.query()["args"] + list(ans.get("args", []))
        texts += [ans.get(k, "") for k in ("result", "numer", "denom")]
        angles, primes = Ring.used(case.names(), texts)
        ring = Ring(case.names(), first=first, angles=angles, primes=primes)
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
        want = Pair(sylvester_resultant(ring, f, g), ring.R.one)
    elif op == "charpoly":
        want = charpoly_reference(ring, gen)
    else:
        raise ValueError(op)
    if not ring.equal(result, want):
        return f"result differs: SymPy {want.as_expr()}"
    if op in ("normal", "mul", "diff", "charpoly"):
        return canonical(ring, ans)
    return None


def sylvester_resultant(ring, f, g):
    """Res_x(f, g) = det of the Sylvester matrix, f's rows first, x the ring's first generator:
    the definition itself. The determinant is the constant coefficient of SymPy's
    division-free characteristic polynomial over QQ[other gens] (times (−1)^size).
    SymPy's own `resultant` (a dense subresultant PRS in every generator) took minutes on
    cubics in 7 generators, and it drops the sign (−1)^(deg f·deg g) when deg f < deg g and
    both degrees are odd (sympy/sympy#10666, open in 1.14)."""
    R = ring.R
    if f == 0 or g == 0:
        return R.zero

    def coeffs(p):  # highest degree first, each a polynomial free of x
        out = [R.zero] * (p.degree(0) + 1)
        for mon, c in p.items():
            out[mon[0]] += R({(0,) + mon[1:]: c})
        return out[::-1]

    cf, cg = coeffs(f), coeffs(g)
    m, n = len(cf) - 1, len(cg) - 1
    size = m + n
    if size == 0:
        return R.one
    rows = [[R.zero] * i + cf + [R.zero] * (size - m - 1 - i) for i in range(n)]
    rows += [[R.zero] * i + cg + [R.zero] * (size - n - 1 - i) for i in range(m)]
    K = R.to_domain()
    chi = DomainMatrix(rows, (size, size), K).charpoly()
    return R(chi[-1]) * (-1) ** size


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
    mu = ring.R.gens[ring.pos["mu"]]
    # χ_M(μ) = χ_{DM}(Dμ)/Dⁿ = Σ c_k μ^{n−k} D^{n−k} / Dⁿ, kept as a Pair: summing in the
    # field cancels at every step (a gcd of large polynomials, minutes for one 4×4 case).
    out = ring.R.zero
    for k, c in enumerate(coeffs):
        out += ring.R(c) * mu ** (n - k) * d ** (n - k)
    return Pair(out, d ** n)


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
    if coprime_certificate(num.numer, den.numer):
        return None
    g = num.numer.gcd(den.numer)  # no certificate: SymPy's gcd decides (slow in many gens)
    if not g.is_ground:
        return f"numerator and denominator share the factor {g.as_expr()}"
    return None


CERT_PRIME = 2 ** 61 - 1


def coprime_certificate(a, b, tries=3):
    """True only if a and b (polynomials of QQ[gens]) are proven coprime; False means "not
    proven" (the caller then computes the gcd).

    The proof: let g = gcd(a, b) and x a generator. For a ring map φ: Z[gens] → F_p[x] (the
    coefficients mod p, every other generator at a residue) that keeps deg_x a (φ(lc_x a) ≠ 0),
    φ(g) keeps deg_x g too (lc_x a = lc_x g · lc_x(a/g)) and divides φ(a) and φ(b), so
    deg_x gcd(φ(a), φ(b)) ≥ deg_x g. If that gcd is constant for every generator x of b, g has
    degree 0 in every generator: a constant. The residues only choose which map is tried; an
    unlucky choice can only make the proof fail, never succeed wrongly. A few gcds of
    univariate images replace a multivariate gcd that SymPy takes minutes for."""
    if a == 0 or b == 0:
        return (a + b).is_ground and a + b != 0
    if a.is_ground or b.is_ground:
        return True
    p = CERT_PRIME
    ia, ib = integer_terms(a, p), integer_terms(b, p)
    n = a.ring.ngens
    xs = [i for i in range(n) if b.degree(i) > 0]
    rng = random.Random(len(ia) * 7919 + len(ib))  # deterministic
    for _ in range(tries):
        pt = [rng.randrange(1, p) for _ in range(n)]
        if all(univariate_coprime(ia, ib, x, pt, p) for x in xs):
            return True
    return False


def integer_terms(f, p):
    """f's terms with its coefficients scaled to integers (a unit of QQ[gens], so the gcd is
    unchanged) and taken mod p."""
    den = 1
    for c in f.coeffs():
        den = den * int(QQ.denom(c)) // math.gcd(den, int(QQ.denom(c)))
    return [(m, int(QQ.numer(c)) * (den // int(QQ.denom(c))) % p) for m, c in f.items()]


def univariate_coprime(ia, ib, x, pt, p):
    """The certificate's step for one generator x: φ keeps deg_x of a or of b, and
    gcd(φ(a), φ(b)) in F_p[x] is a constant."""
    fa, da = univariate_image(ia, x, pt, p)
    fb, db = univariate_image(ib, x, pt, p)
    if len(fa) - 1 != da and len(fb) - 1 != db:
        return False
    return len(gf_gcd(fa, fb, p)) == 1


def univariate_image(terms, x, pt, p):
    """φ(f) as a coefficient list (index = degree in x, no trailing zeros) and deg_x f."""
    deg = max(m[x] for m, _ in terms)
    out = [0] * (deg + 1)
    for m, c in terms:
        v = c
        for i, e in enumerate(m):
            if e and i != x:
                v = v * pow(pt[i], e, p) % p
        out[m[x]] = (out[m[x]] + v) % p
    while out and out[-1] == 0:
        out.pop()
    return out, deg


def gf_gcd(f, g, p):
    """A gcd in F_p[x] of coefficient lists (low degree first); [] is the zero polynomial."""
    while g:
        f = gf_rem(f, g, p)
        f, g = g, f
    return f


def gf_rem(f, g, p):
    f = list(f)
    inv = pow(g[-1], p - 2, p)
    while len(f) >= len(g):
        q = f[-1] * inv % p
        shift = len(f) - len(g)
        for i, c in enumerate(g):
            f[shift + i] = (f[shift + i] - q * c) % p
        while f and f[-1] == 0:
            f.pop()
    return f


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


class CheckTimeout(BaseException):
    """The check of one answer ran past its CPU time limit (a BaseException, so that
    `safe_check` does not count it as a checker error)."""


def _on_limit(signum, frame):
    raise CheckTimeout()


def timed_check(case, ans, limit):
    """safe_check within `limit` CPU seconds of this process (SIGPROF counts CPU time, not
    the wall clock, so that a loaded machine does not turn slow checks into undecided ones)."""
    old = signal.signal(signal.SIGPROF, _on_limit)
    signal.setitimer(signal.ITIMER_PROF, limit)
    try:
        return safe_check(case, ans)
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)


def parser_self_test(cases, answers, count=40):
    """The fast reader against SymPy's parser on every text of the first answers: the same
    element of QQ(gens), exactly, or the run stops."""
    for case, ans in list(zip(cases, answers))[:count]:
        if not ans.get("ok"):
            continue
        ring = Ring(case.names())
        for t in ans["args"] + [ans["result"], ans["numer"], ans["denom"]]:
            x, y = ring.parse(t), ring.parse_sympy(t)
            if x.numer * y.denom != y.numer * x.denom:
                sys.exit(f"the reader and SymPy's parser read {t!r} differently")


def safe_check(case, ans):
    try:
        return check(case, ans)
    except Exception:  # perhaps an atom the scan missed: again with every atom
        pass
    try:
        return check(case, ans, full=True)
    except Exception as e:  # a failure to read omni's answer is a disagreement too
        return f"checker exception: {type(e).__name__}: {e}"


def mutate(case, ans, k):
    """omni's answer with one deliberate error: a gcd times a nonconstant factor, any other
    result plus a small term; every second answer with a canonical form instead keeps its
    value but has numerator and denominator times a common factor, which the coprimality
    check must find (the normal form of the arguments is left as omni gave it)."""
    bad = dict(ans)
    name = case.symbols[0]["name"] if case.symbols[0]["name"] != "mu" else case.symbols[1]["name"]
    if k % 2 and case.op in ("normal", "mul", "diff", "charpoly"):
        bad["numer"] = f"({ans['numer']})*({name} + 1)"
        bad["denom"] = f"({ans['denom']})*({name} + 1)"
        bad["result"] = f"({bad['numer']})/({bad['denom']})"
    elif case.op == "gcd":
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
    ap.add_argument("--check-limit", type=float, default=300.0,
                    help="CPU seconds SymPy may take to check one answer; an answer past it "
                         "is reported as not decided (default 300)")
    ap.add_argument("--log", help="append one JSON line per case (verdict, times) to this file")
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
    parser_self_test(cases, answers)
    stats = {op: {"cases": 0, "agree": 0, "disagree": 0, "timeout": 0, "undecided": 0,
                  "omni_us": 0, "omni_max_us": 0, "check_cpu": 0.0, "check_max": 0.0}
             for op in OPS}
    timeouts, undecided, failures = [], [], []
    log = open(opts.log, "a") if opts.log else None
    for k, (case, ans) in enumerate(zip(cases, answers)):
        if k % 25 == 0:
            done = sum(v["cases"] for v in stats.values())
            bad = sum(v["disagree"] for v in stats.values())
            und = sum(v["undecided"] for v in stats.values())
            print(f"[{time.perf_counter() - t0:7.0f} s] checked {done} of {len(cases)}, "
                  f"{bad} disagreements, {und} not decided", file=sys.stderr, flush=True)
        s = stats[case.op]
        s["cases"] += 1
        index = k * shards + shard  # the case's number in the seed's list
        if ans.get("timeout"):
            s["timeout"] += 1
            timeouts.append(case)
            verdict, why, cpu = "unanswered", None, 0.0
        else:
            s["omni_us"] += ans.get("micros", 0)
            s["omni_max_us"] = max(s["omni_max_us"], ans.get("micros", 0))
            c0 = time.process_time()
            try:
                why = timed_check(case, ans, opts.check_limit)
                verdict = "disagree" if why else "agree"
            except CheckTimeout:
                why, verdict = None, "undecided"
            cpu = time.process_time() - c0
            s["check_cpu"] += cpu
            s["check_max"] = max(s["check_max"], cpu)
            s[verdict] += 1
            if verdict == "disagree":
                failures.append((case, why))
            elif verdict == "undecided":
                undecided.append(case)
        if log:
            log.write(json.dumps({"seed": opts.seed, "case": index, "op": case.op,
                                  "verdict": verdict, "why": why,
                                  "omni_us": ans.get("micros"), "check_cpu_s": round(cpu, 3)})
                      + "\n")
            log.flush()
    caught = 0
    answered = [(c, a) for c, a in zip(cases, answers) if a.get("ok")]
    mutants = [(c, mutate(c, a, k)) for k, (c, a) in enumerate(answered[:opts.mutants])]
    for case, bad in mutants:
        try:
            caught += timed_check(case, bad, opts.check_limit) is not None
        except CheckTimeout:
            pass
    total = time.perf_counter() - t0
    print(f"SymPy {sympy.__version__} (ground types {GROUND_TYPES}), seed {opts.seed}, "
          f"shard {shard}/{shards}, {len(cases)} cases")
    print(f"{'operation':<10} {'cases':>5} {'agree':>5} {'disagree':>8} {'unanswered':>10} "
          f"{'undecided':>9} {'omni ms mean':>12} {'omni ms max':>11} {'check s mean':>12} "
          f"{'check s max':>11}")
    for op in OPS:
        s = stats[op]
        answered_n = max(1, s["cases"] - s["timeout"])
        print(f"{op:<10} {s['cases']:>5} {s['agree']:>5} {s['disagree']:>8} {s['timeout']:>10} "
              f"{s['undecided']:>9} {s['omni_us'] / 1000 / answered_n:>12.2f} "
              f"{s['omni_max_us'] / 1000:>11.1f} {s['check_cpu'] / answered_n:>12.3f} "
              f"{s['check_max']:>11.2f}")
    decided = sum(s["agree"] + s["disagree"] for s in stats.values())
    print(f"decided {decided} of {len(cases)}; generation {t_gen:.1f} s, oracle process "
          f"{t_oracle:.1f} s wall, total {total:.1f} s wall, {time.process_time():.1f} s CPU "
          f"(this process)")
    slow = sorted(((a.get("micros", 0), k * shards + shard, c.op)
                   for k, (c, a) in enumerate(zip(cases, answers)) if a.get("ok")),
                  reverse=True)[:5]
    print("omni's slowest answers: " + ", ".join(f"case {i} ({op}) {us / 1000:.0f} ms"
                                                 for us, i, op in slow))
    print(f"corrupted answers caught: {caught} of {len(mutants)}")
    if caught != len(mutants):
        print("the checks missed a corrupted answer")
        return 1
    if undecided:
        print(f"{len(undecided)} answers not decided within {opts.check_limit:g} CPU s of "
              "checking (they do not count as checked); the smallest:")
        print(json.dumps(min(undecided, key=Case.size).query()))
    status = 1 if undecided else 0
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
