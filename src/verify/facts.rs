//! Derived facts for claims that are not one formula: the velocity of a body point, the
//! constraint rows of wheels placed in the body, the projected integral curves, a supremum over
//! a semi-algebraic set as a real algebraic number, the scaling of the first Lyapunov
//! coefficient in a parameter, a certified sampling of its sign, and the stability pattern of a
//! family along its parameter. Every fact is computed from the derived model when a claim is
//! checked; `compare.rs` decides the claims from them.

use super::compare::{counterexample, Search};
use crate::numeric::family::PreparedFamily;
use crate::Equations;
use num_traits::{ToPrimitive, Zero};
use omni_core::algebra::sign::provably_positive;
use omni_core::algebra::univariate::{RealAlgebraic, UPoly};
use omni_core::algebra::{
    Format, Monomial, Poly, Printer, RatFunc, Sign, SymbolKind, Symbols, Var, Q,
};
use omni_core::analysis::steady::SteadyMotions;
use omni_core::analysis::taylor::TaylorData;

/// A fact a formula cannot carry, for the comparison to read.
#[derive(Clone, Debug)]
pub enum Fact {
    /// The supremum of a variable over a semi-algebraic set.
    Supremum(Supremum),
    /// Certified signs at sample points of a domain.
    Sampling(Sampling),
    /// The sign pattern of a polynomial in the family's parameter at a witness point, and
    /// its sign on an interval over every parameter value.
    Pattern(Pattern),
    /// The two domains of a family's parameter space: with and without critical points.
    Domains(Domains),
}

/// The domains f ≥ 0 (I) and f < 0 (II) of R = f·x² + g on a family.
#[derive(Clone, Debug)]
pub struct Domains {
    /// f.
    pub f: RatFunc,
    /// g.
    pub g: RatFunc,
    /// Whether every step of the classification was proved (and the sampling of l₁ found
    /// only certified positive signs).
    pub holds: bool,
    /// The classification, in words.
    pub how: String,
}

/// sup of a variable (as a real algebraic number, `None` for +∞).
#[derive(Clone, Debug)]
pub struct Supremum {
    /// The value.
    pub value: Option<RealAlgebraic>,
    /// Its defining polynomial (square-free; `minimal` says whether proved irreducible).
    pub polynomial: Option<UPoly>,
    /// Whether the polynomial is proved irreducible over ℚ (degree ≤ 3, no rational root).
    pub minimal: bool,
    /// The variable's name in the report (`L = λ²`).
    pub variable: String,
    /// How it was found, in words.
    pub how: String,
}

/// A sampling of a sign over a domain.
#[derive(Clone, Debug)]
pub struct Sampling {
    /// Points drawn.
    pub points: usize,
    /// Points inside the domain.
    pub inside: usize,
    /// Signs certified positive (at every Hopf point of a point inside).
    pub positive: usize,
    /// Points where a sign was not certified positive (as text).
    pub failures: Vec<String>,
    /// The method, in words.
    pub how: String,
}

/// The sign pattern of a family's Hurwitz polynomial: at a witness point and over an interval.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// What was found at the witness point, in words.
    pub witness: String,
    /// Whether the witness shows the printed pattern.
    pub witness_holds: bool,
    /// The sign on the interval over all parameters: `Some(true)` proved positive,
    /// `Some(false)` refuted at an exact point, `None` undecided.
    pub universal: Option<bool>,
    /// What was found for every parameter value, in words.
    pub general: String,
}

fn q(n: i64, d: i64) -> Q {
    Q::from_i128(i128::from(n), i128::from(d))
}

/// The planar frame of a vehicle model: the coordinates x, y, θ of the point S and the unit
/// of length R (the names the built-in vehicles use).
fn planar_rows(eq: &Equations) -> Result<[Vec<RatFunc>; 3], String> {
    let spec = eq.spec();
    let row = |name: &str| -> Result<Vec<RatFunc>, String> {
        let k = spec
            .coordinates
            .iter()
            .position(|&i| spec.symbols.get(i).name == name)
            .ok_or_else(|| {
                format!("the model has no coordinate `{name}` (a planar body x, y, theta)")
            })?;
        Ok(spec.map.row(k).to_vec())
    };
    Ok([row("x")?, row("y")?, row("theta")?])
}

/// The velocity of the body point at (ξ, η) (body axes, relative to S, in units of R), in body
/// axes and units of R, as linear forms in ν: (v_ξ/R, v_η/R) = ((ẋ cos θ + ẏ sin θ)/R − θ̇η,
/// (−ẋ sin θ + ẏ cos θ)/R + θ̇ξ), from the model's kinematics q̇ = V(q)ν.
pub fn point_velocity(
    eq: &Equations,
    symbols: &Symbols,
    xi: &RatFunc,
    eta: &RatFunc,
) -> Result<[RatFunc; 2], String> {
    let spec = eq.spec();
    let [vx, vy, vt] = planar_rows(eq)?;
    let nu: Vec<RatFunc> = (0..spec.m()).map(|a| RatFunc::var(spec.nu(a))).collect();
    let dot = |r: &[RatFunc]| {
        r.iter()
            .zip(&nu)
            .fold(RatFunc::zero(), |s, (c, n)| &s + &(c * n))
    };
    let (xd, yd, td) = (dot(&vx), dot(&vy), dot(&vt));
    let parse = |t: &str| {
        omni_core::front::parse_str(t, &omni_core::front::Scope::everything(symbols))
            .map_err(|e| format!("`{t}`: {e}"))
    };
    let (c, s, r) = (parse("cos(theta)")?, parse("sin(theta)")?, parse("R")?);
    let along = (&(&xd * &c) + &(&yd * &s))
        .checked_div(&r)
        .ok_or("R is zero")?;
    let across = (&(&yd * &c) - &(&xd * &s))
        .checked_div(&r)
        .ok_or("R is zero")?;
    let v_xi = &along - &(&td * eta);
    let v_eta = &across + &(&td * xi);
    Ok([v_xi, v_eta])
}

/// The constraint row of a wheel with centre (ξ, η) relative to S and rolling direction
/// (e_ξ, e_η) in the body: the coefficients in ν of e·v/R at the centre (the wheel turns by
/// χ̇ = e·v/R when its contact point slides only across its plane).
pub fn wheel_row(
    eq: &Equations,
    symbols: &Symbols,
    wheel: &[RatFunc; 4],
) -> Result<Vec<RatFunc>, String> {
    let [xi, eta, ex, ey] = wheel;
    let [v1, v2] = point_velocity(eq, symbols, xi, eta)?;
    let rolling = &(ex * &v1) + &(ey * &v2);
    Ok((0..eq.spec().m())
        .map(|a| rolling.diff_var(eq.spec().nu(a)))
        .collect())
}

/// The energy integral on a level of a linear integral, the velocity `x` eliminated.
pub fn energy_on_level(eq: &Equations, level: &RatFunc, x: Var) -> Result<RatFunc, String> {
    use omni_core::mechanics::IntegralKind;
    let find = |k: IntegralKind| {
        eq.first_integrals()
            .iter()
            .find(|i| i.kind == k)
            .map(|i| i.expr.clone())
            .ok_or("the derivation found no such integral")
    };
    let (energy, linear) = (find(IntegralKind::Energy)?, find(IntegralKind::Linear)?);
    let b = linear
        .subs(&|v| (v == x).then(RatFunc::zero))
        .ok_or("the integral is singular")?;
    let a = linear.diff_var(x);
    if a.is_zero() || a.contains(x) {
        return Err("the linear integral is not linear in the eliminated velocity".into());
    }
    let value = (level - &b).checked_div(&a).ok_or("division by zero")?;
    energy
        .subs(&|v| (v == x).then(|| value.clone()))
        .ok_or_else(|| "the energy is singular on the level".to_string())
}

/// The product of two univariate polynomials.
fn umul(a: &UPoly, b: &UPoly) -> UPoly {
    if a.is_zero() || b.is_zero() {
        return UPoly::default();
    }
    let (a, b) = (a.coefficients(), b.coefficients());
    let mut c = vec![Q::from_i128(0, 1); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] = &c[i + j] + &(x * y);
        }
    }
    UPoly::new(c)
}

/// A polynomial in even powers of `vars` rewritten in their squares `new` (λ² ↦ L), or `None`
/// when an odd power occurs or another variable does.
fn halved(p: &Poly, vars: &[Var], new: &[Var]) -> Option<Poly> {
    let mut terms = Vec::new();
    for (m, c) in p.terms() {
        let mut f = Vec::new();
        for &(v, e) in m.factors() {
            let k = vars.iter().position(|&w| w == v)?;
            if e % 2 != 0 {
                return None;
            }
            f.push((new[k], e / 2));
        }
        terms.push((Monomial::from_factors(f), c.clone()));
    }
    Some(Poly::from_terms(terms))
}

/// The positive part of the real line where `holds` is true at the samples between the
/// positive roots of `polys`: (the roots, sorted; for each open interval between them and
/// beyond the last, its sample and whether `holds` there).
type Cells = (Vec<RealAlgebraic>, Vec<(Q, bool)>);

fn cells(polys: &[UPoly], holds: &dyn Fn(&Q) -> bool) -> Cells {
    let mut product = UPoly::new(vec![q(1, 1)]);
    for p in polys.iter().filter(|p| !p.is_zero()) {
        product = umul(&product, p);
    }
    let mut roots: Vec<RealAlgebraic> = if product.degree().unwrap_or(0) == 0 {
        Vec::new()
    } else {
        product.square_free_part().real_roots()
    };
    let zero = q(0, 1);
    for r in roots.iter_mut() {
        r.refine(&Q::from_i128(1, 1 << 50));
        // An interval that straddles 0 around a root that is not 0 is refined off it.
        while r.lo < zero && r.hi > zero && !r.poly.eval(&zero).is_zero() {
            let w = (&r.hi - &r.lo) * q(1, 2);
            r.refine(&w);
        }
    }
    // The positive roots (a root 0 straddled by its interval is 0 itself: dropped).
    roots.retain(|r| r.lo >= zero && r.hi > zero);
    roots.sort_by(|a, b| a.hi.cmp(&b.hi));
    let mut out = Vec::new();
    let mut from = q(0, 1);
    for k in 0..=roots.len() {
        let sample = match roots.get(k) {
            Some(r) => (&from + &r.lo) * q(1, 2),
            None => &from + &q(1, 1),
        };
        if roots.get(k).is_none_or(|r| r.lo > from) {
            out.push((sample.clone(), holds(&sample)));
        }
        if let Some(r) = roots.get(k) {
            from = r.hi.clone();
        }
    }
    (roots, out)
}

/// The least real algebraic number among `roots` that ends the last cell where the condition
/// holds (`None`: it holds beyond every root, the supremum is +∞; `Some(None)`: it holds
/// nowhere).
fn last_end(c: &Cells) -> Option<Option<RealAlgebraic>> {
    let (roots, samples) = c;
    let last = samples.iter().rposition(|(_, h)| *h);
    match last {
        None => Some(None),
        Some(k) if k == samples.len() - 1 => None,
        Some(k) => {
            // The cell k ends at the first root above its sample.
            let s = &samples[k].0;
            roots.iter().find(|r| r.lo >= *s).cloned().map(Some)
        }
    }
}

/// The larger of two real algebraic numbers (refining until their intervals separate; equal
/// numbers keep meeting and either is returned).
fn larger(a: RealAlgebraic, b: RealAlgebraic) -> RealAlgebraic {
    let (mut a, mut b) = (a, b);
    for _ in 0..200 {
        if a.lo >= b.hi {
            return a;
        }
        if b.lo >= a.hi {
            return b;
        }
        let wa = &a.hi - &a.lo;
        let wb = &b.hi - &b.lo;
        a.refine(&(wa * q(1, 2)));
        b.refine(&(wb * q(1, 2)));
    }
    a
}

/// The defining polynomial of `r` among `polys`: a square-free factor with exactly one root in
/// r's (refined) isolating interval, its rational roots divided out; and whether it is proved
/// irreducible (degree ≤ 3 without rational roots).
fn defining(r: &RealAlgebraic, polys: &[UPoly]) -> (UPoly, bool) {
    let mut r = r.clone();
    r.refine(&Q::from_i128(1, 1 << 100));
    for p in polys.iter().filter(|p| p.degree().unwrap_or(0) > 0) {
        for (f, _) in p.square_free() {
            if f.degree().unwrap_or(0) > 0
                && (f.count_roots(&r.lo, &r.hi) == 1 || f.eval(&r.hi).is_zero())
            {
                let mut f = f.monic();
                // Divide out rational roots other than r.
                for root in f.real_roots() {
                    if let Some(x) = root.as_rational() {
                        if f.degree().unwrap_or(0) > 1 && !(x > r.lo && x <= r.hi) {
                            f = f.div_rem(&UPoly::new(vec![-x, q(1, 1)])).0;
                        }
                    }
                }
                let d = f.degree().unwrap_or(0);
                let rational = f.real_roots().iter().any(|x| x.as_rational().is_some());
                return (f, d == 1 || (d <= 3 && !rational));
            }
        }
    }
    (r.poly.clone(), false)
}

/// The polynomial in the variable `x`, for the report: as it is, or (`primitive`) up to a
/// constant factor with coprime integer coefficients (a defining polynomial).
pub fn upoly_text(p: &UPoly, x: &str, primitive: bool) -> String {
    let mut t = Symbols::new();
    let i = t.add(x, SymbolKind::Other, Sign::Real);
    let v = t.var(i);
    let poly = if primitive {
        p.to_poly(v).primitive_integer().1
    } else {
        p.to_poly(v)
    };
    Printer::new(&t).print(&RatFunc::from(poly), Format::Ascii)
}

/// A polynomial f in even powers of three variables, rewritten in their squares L, s, t, with
/// the quadratic part in (s, t) proved positive and the Hessian determinant in (s, t) proved
/// negative: what [`supremum_where_negative`] decides on.
struct InSquares {
    /// The table of L, s, t (each positive).
    t: Symbols,
    /// L.
    l: Var,
    /// s.
    s: Var,
    /// t.
    tt: Var,
    /// f in L, s, t.
    h: Poly,
    /// The Hessian determinant of f in (s, t).
    hess: Poly,
}

impl InSquares {
    /// f in the squares of `vars`, with the conditions proved (or why not).
    fn new(f: &RatFunc, vars: &[Var; 3]) -> Result<Self, String> {
        if !f.denom().is_constant() {
            return Err("f is not a polynomial".into());
        }
        let mut t = Symbols::new();
        let li = t.add("L", SymbolKind::Other, Sign::Positive);
        let si = t.add("s", SymbolKind::Other, Sign::Positive);
        let ti = t.add("t", SymbolKind::Other, Sign::Positive);
        let (l, s, tt) = (t.var(li), t.var(si), t.var(ti));
        let h = halved(f.numer(), vars, &[l, s, tt])
            .ok_or("f is not a polynomial in the squares of the three variables")?;
        let coef = |i: i32, j: i32| h.coefficient(s, i).coefficient(tt, j);
        for (i, j) in [(3, 0), (0, 3), (2, 1), (1, 2), (2, 2)] {
            if h.degree(s).unwrap_or(0) > 2
                || h.degree(tt).unwrap_or(0) > 2
                || !coef(i, j).is_zero()
            {
                return Err("f is not quadratic in the squares of the last two variables".into());
            }
        }
        let pos = |p: &Poly| provably_positive(&RatFunc::from(p.clone()), &t);
        if !(pos(&coef(2, 0)) && pos(&coef(1, 1)) && pos(&coef(0, 2))) {
            return Err("the quadratic part of f is not proved positive on the quadrant".into());
        }
        let hess = &(&coef(2, 0).scale(&q(4, 1)) * &coef(0, 2)) - &(&coef(1, 1) * &coef(1, 1));
        if !pos(&-&hess) {
            return Err("the Hessian determinant of f in (s, t) is not proved negative".into());
        }
        Ok(InSquares {
            t,
            l,
            s,
            tt,
            h,
            hess,
        })
    }

    /// The coefficient of sⁱtʲ, a polynomial in L.
    fn coef(&self, i: i32, j: i32) -> Poly {
        self.h.coefficient(self.s, i).coefficient(self.tt, j)
    }
}

/// What the two edges s = 0, t = 0 of the quadrant say of the supremum.
struct Edges {
    /// The largest end of a last cell where f < 0 on an edge.
    best: Option<RealAlgebraic>,
    /// Whether f < 0 on an edge beyond every root (the supremum is +∞).
    unbounded: bool,
    /// The polynomials in L whose roots bound the cells: e, d and d² − 4ae of each edge.
    polys: Vec<UPoly>,
    /// Each edge's quadratic, in words.
    text: Vec<String>,
}

/// On each edge f = a x² + d x + e (a > 0) is negative for some x ≥ 0 iff e < 0, or d < 0 and
/// d² − 4ae > 0: decided between the real roots of e, d and d² − 4ae.
fn edges(f: &InSquares) -> Result<Edges, String> {
    let in_l = |p: &Poly| UPoly::from_poly(p, f.l).ok_or("a coefficient depends on more than L");
    let mut out = Edges {
        best: None,
        unbounded: false,
        polys: Vec::new(),
        text: Vec::new(),
    };
    for (edge, a, d, e) in [
        ("t = 0", f.coef(2, 0), f.coef(1, 0), f.coef(0, 0)),
        ("s = 0", f.coef(0, 2), f.coef(0, 1), f.coef(0, 0)),
    ] {
        let (a, d, e) = (in_l(&a)?, in_l(&d)?, in_l(&e)?);
        let disc = &umul(&d, &d) - &umul(&umul(&a, &e), &UPoly::new(vec![q(4, 1)]));
        let cond = |x: &Q| {
            let (dv, ev, dis) = (d.eval(x), e.eval(x), disc.eval(x));
            ev.is_negative() || (dv.is_negative() && dis.is_positive())
        };
        let c = cells(&[e.clone(), d.clone(), disc.clone()], &cond);
        match last_end(&c) {
            None => out.unbounded = true,
            Some(None) => {}
            Some(Some(r)) => {
                out.best = Some(match out.best {
                    None => r,
                    Some(b) => larger(b, r),
                })
            }
        }
        out.text.push(format!(
            "on {edge} f = a·x² + d·x + e with d² − 4ae = {}",
            upoly_text(&disc, "L", false)
        ));
        out.polys.extend([e, d, disc]);
    }
    Ok(out)
}

/// The supremum of L over {f < 0, s ≥ 0, t ≥ 0, L > 0}, where f is written in even powers of
/// `vars` = (the sought variable, two more) and L, s, t are their squares. Decided exactly for
/// f quadratic in (s, t) with the coefficients of s², st, t² proved positive for L > 0 (so f →
/// +∞ along the quadrant) and the Hessian determinant proved negative (no interior minimum):
/// then inf f over the quadrant lies on the edges s = 0, t = 0, and on an edge
/// f = a x² + d x + e (a > 0) is negative for some x ≥ 0 iff e < 0, or d < 0 and
/// d² − 4ae > 0 — conditions on L alone, decided between the real roots of e, d and d² − 4ae
/// exactly.
pub fn supremum_where_negative(
    f: &RatFunc,
    symbols: &Symbols,
    vars: [Var; 3],
) -> Result<Supremum, String> {
    let names: Vec<String> = vars
        .iter()
        .map(|v| symbols.get_var(*v).unicode.clone())
        .collect();
    let h = InSquares::new(f, &vars)?;
    let edges = edges(&h)?;
    let how = format!(
        "with L = {n0}², s = {n1}², t = {n2}², f is quadratic in (s, t) with s², st, t² \
         coefficients proved > 0 and Hessian determinant {hess} proved < 0, so inf f over s, t \
         ≥ 0 lies on an edge; {edges}; each decided between its real roots exactly",
        n0 = names[0],
        n1 = names[1],
        n2 = names[2],
        hess = Printer::new(&h.t).print(&RatFunc::from(h.hess.clone()), Format::Unicode),
        edges = edges.text.join("; "),
    );
    if edges.unbounded {
        return Ok(Supremum {
            value: None,
            polynomial: None,
            minimal: false,
            variable: format!("{}²", names[0]),
            how,
        });
    }
    let (polynomial, minimal) = match &edges.best {
        Some(r) => {
            let (p, m) = defining(r, &edges.polys);
            (Some(p), m)
        }
        None => (None, false),
    };
    Ok(Supremum {
        value: edges.best,
        polynomial,
        minimal,
        variable: format!("{}²", names[0]),
        how,
    })
}

/// The power m of p with f(p^w ν, p^{w_u} u; p) = p^m f(ν, u; 1) for every component f of
/// the `acceleration` (w = `wnu` for the pseudovelocities, w_u = `wu` for the inputs), when
/// one m fits them all and some component does not vanish at p = 1.
fn acceleration_power(
    eq: &Equations,
    acceleration: &[RatFunc],
    p: Var,
    wnu: i32,
    wu: i32,
) -> Option<i32> {
    let spec = eq.spec();
    let pr = RatFunc::var(p);
    let scaled = |v: Var| -> Option<RatFunc> {
        let w = if spec.is_pseudovelocity_var(v) {
            wnu
        } else if spec.symbols.get_var(v).kind == SymbolKind::Input {
            wu
        } else {
            return None;
        };
        pr.pow(w).map(|k| &k * &RatFunc::var(v))
    };
    let mut m: Option<i32> = None;
    for f in acceleration {
        let lhs = f.subs(&scaled)?;
        let at_one = f.subs(&|v| (v == p).then(RatFunc::one))?;
        if at_one.is_zero() {
            if !lhs.is_zero() {
                return None;
            }
            continue;
        }
        let ratio = lhs.checked_div(&at_one)?;
        // The ratio must be a pure power of p.
        let k = ratio.numer().degree(p).unwrap_or(0) - ratio.denom().degree(p).unwrap_or(0);
        if pr.pow(k).is_none_or(|pk| pk != ratio) || m.is_some_and(|m| m != k) {
            return None;
        }
        m = Some(k);
    }
    m
}

/// The evidence of a scaling of the pseudovelocities by p^`wnu` and the inputs by p^`wu`
/// under which the acceleration scales by p^`m`.
fn scaling_evidence(pname: &str, wnu: i32, wu: i32, m: i32) -> String {
    let pw = |k: i32| match k {
        0 => "1".to_string(),
        1 => pname.to_string(),
        k => format!("{pname}^{k}"),
    };
    let time = if m == wnu {
        "the same time".to_string()
    } else {
        format!("time scaled by {}", pw(m - wnu))
    };
    format!(
        "exactly, each component of the derived acceleration satisfies f({}·ν, {}·u; \
         {pname}) = {}·f(ν, u; 1): with ν = {}·a the motion in a is the {pname} = 1 \
         motion ({time}), so the Hopf points correspond, and l₁ (⟨q, q⟩ = 1, \
         unchanged by a time scale, 1/k² under x = k·x̃) is L₁({pname}) = {}·L₁(1)",
        pw(wnu),
        pw(wu),
        pw(m),
        pw(wnu),
        pw(-2 * wnu)
    )
}

/// The scaling of the first Lyapunov coefficient in the parameter `p`: weights w of the
/// pseudovelocities (±1, ±2) and w_u of the inputs (w, 0, ±1, ±2) such that each component
/// of the acceleration satisfies f(p^w ν, p^{w_u} u; p) = p^m f(ν, u; 1) exactly. Then with
/// ν = p^w a the motion in a is the p = 1 motion with time scaled by p^{m − w}; l₁ does not
/// change with the time scale and scales as 1/k² under x = k·x̃ (⟨q, q⟩ = 1), so
/// l₁(p) = p^{−2w} l₁(1). Returns (p^{−2w}, the evidence).
pub fn lyapunov_scaling(eq: &Equations, p: Var) -> Result<(RatFunc, String), String> {
    let pname = eq.spec().symbols.get_var(p).unicode.clone();
    let acceleration = eq
        .acceleration()
        .ok_or_else(|| "the scaling needs ν̇ = A⁻¹F, which was not formed".to_string())?;
    for wnu in [1i32, -1, 2, -2] {
        for wu in [wnu, 0, 1, -1, 2, -2] {
            if let Some(m) = acceleration_power(eq, acceleration, p, wnu, wu) {
                let factor = RatFunc::var(p).pow(-2 * wnu).ok_or("p is zero")?;
                return Ok((factor, scaling_evidence(&pname, wnu, wu, m)));
            }
        }
    }
    Err(format!(
        "no scaling of the pseudovelocities and inputs by powers of {pname} leaves the equations \
         invariant"
    ))
}

/// Halton's radical inverse of k in base b.
fn halton(mut k: u64, b: u64) -> f64 {
    let (mut x, mut w) = (0.0, 1.0);
    while k > 0 {
        w /= b as f64;
        x += w * (k % b) as f64;
        k /= b;
    }
    x
}

/// A float rounded to a multiple of 1/4096 (small denominators keep the exact arithmetic
/// small).
fn grid(x: f64) -> Q {
    Q::from_i128((x * 4096.0).round() as i128, 4096)
}

/// The Hurwitz determinant R = Δₙ₋₁ of a family of steady motions that is a curve with
/// parameter x, written R = (f_N·x² + g_N)/d with d free of x: what [`lyapunov_sampling`]
/// and [`domains`] both read.
struct HurwitzQuadratic<'a> {
    /// The family's curve (its parameter x and input u).
    curve: &'a omni_core::analysis::steady::Curve,
    /// The linearization along the family.
    lin: omni_core::analysis::Linearization,
    /// f = f_N/d, the coefficient of x².
    f: RatFunc,
    /// g = g_N/d, the coefficient of x⁰.
    g: RatFunc,
    /// Whether d is proved positive, so that {f < 0} = {f_N < 0}.
    denominator_positive: bool,
    /// f_N, the coefficient of x² in R's numerator.
    f_numerator: RatFunc,
}

fn hurwitz_quadratic<'a>(
    eq: &Equations,
    st: &'a SteadyMotions,
    index: usize,
) -> Result<HurwitzQuadratic<'a>, String> {
    let fam = &st.families[index];
    let curve = fam.curve.as_ref().ok_or("the family is not a curve")?;
    let x = curve.parameter;
    let lin = st.linearize(eq, fam).map_err(|e| e.to_string())?;
    let deg = lin.reduced.degree(lin.mu).unwrap_or(0);
    if deg < 2 {
        return Err(
            "the characteristic polynomial has degree < 2: no Hurwitz determinant Δₙ₋₁, no Hopf \
             points"
                .into(),
        );
    }
    let r = &lin.hurwitz[deg as usize - 2];
    let exps: Vec<i32> = r
        .numer()
        .coefficients_in(x)
        .iter()
        .map(|(k, _)| *k)
        .collect();
    if r.denom().contains(x) || exps != vec![0, 2] {
        return Err("the Hurwitz determinant is not (f·x² + g)/d with d free of x".into());
    }
    let den = RatFunc::from(r.denom().clone());
    let f_numerator = RatFunc::from(r.numer().coefficient(x, 2));
    let f = f_numerator.checked_div(&den).ok_or("zero denominator")?;
    let g = RatFunc::from(r.numer().coefficient(x, 0))
        .checked_div(&den)
        .ok_or("zero denominator")?;
    let denominator_positive = provably_positive(&den, &st.symbols);
    Ok(HurwitzQuadratic {
        curve,
        lin,
        f,
        g,
        denominator_positive,
        f_numerator,
    })
}

/// The domain {f < 0} of a family's parameters (λ, ρ, σ) as [`lyapunov_sampling`] covers it:
/// f along the rays of (ρ², σ²) and the supremum L* of L = λ².
struct Rays {
    /// L* (the midpoint of its isolating interval).
    l_star: f64,
    /// The terms (i, j, k, c) of f along a ray: Σ c·L^{i/2}·(r cos θ)^{j/2}·(r sin θ)^{k/2}.
    terms: Vec<(i32, i32, i32, f64)>,
}

impl Rays {
    /// The domain {f < 0} of the family `index`, f the coefficient of x² in its Hurwitz
    /// determinant, with g proved positive and the determinant's denominator too.
    fn new(
        eq: &Equations,
        st: &SteadyMotions,
        index: usize,
        vars: [Var; 3],
    ) -> Result<Self, String> {
        let hq = hurwitz_quadratic(eq, st, index)?;
        if !provably_positive(&hq.g, &st.symbols) {
            return Err("g is not proved positive".into());
        }
        // The domain {f < 0} is sampled through f's numerator: the same set when d > 0 only.
        if !hq.denominator_positive {
            return Err(
                "the Hurwitz determinant's denominator d is not proved positive: {f < 0} is not \
                 the domain of f's numerator"
                    .into(),
            );
        }
        let f = hq.f_numerator;
        let sup = supremum_where_negative(&f, &st.symbols, vars)?;
        let l_star = sup
            .value
            .as_ref()
            .ok_or("the domain is unbounded in the first variable")?;
        let l_star = (&l_star.lo + &l_star.hi) * q(1, 2);
        let l_star = l_star.to_f64().ok_or("L* is not finite")?;
        let terms: Vec<(i32, i32, i32, f64)> = f
            .numer()
            .terms()
            .iter()
            .map(|(m, c)| {
                (
                    m.exponent(vars[0]),
                    m.exponent(vars[1]),
                    m.exponent(vars[2]),
                    c.to_f64().unwrap_or(f64::NAN)
                        / f.denom()
                            .as_constant()
                            .and_then(|d| d.to_f64())
                            .unwrap_or(1.0),
                )
            })
            .collect();
        Ok(Rays { l_star, terms })
    }

    /// The point (λ, ρ, σ) of the Halton index k: (L, θ, τ) from bases 2, 3, 5, r between
    /// the roots of f along the ray θ; `None` when f has no negative stretch on that ray.
    fn point(&self, k: u64) -> Result<Option<[f64; 3]>, String> {
        let big_l = self.l_star * halton(k, 2);
        let theta = std::f64::consts::FRAC_PI_2 * halton(k, 3);
        let tau = halton(k, 5);
        let (c, s) = (theta.cos(), theta.sin());
        let mut a = [0.0f64; 3];
        for &(i, j, kk, coef) in &self.terms {
            let d = ((j + kk) / 2) as usize;
            if d > 2 {
                return Err("f is not quadratic along the rays".into());
            }
            a[d] += coef * big_l.powi(i / 2) * c.powi(j / 2) * s.powi(kk / 2);
        }
        let disc = a[1] * a[1] - 4.0 * a[0] * a[2];
        if !(disc > 0.0 && a[1] < 0.0 && a[2] > 0.0) {
            return Ok(None);
        }
        let (r1, r2) = (
            (-a[1] - disc.sqrt()) / (2.0 * a[2]),
            (-a[1] + disc.sqrt()) / (2.0 * a[2]),
        );
        let rr = r1 + tau * (r2 - r1);
        Ok(Some([big_l.sqrt(), (rr * c).sqrt(), (rr * s).sqrt()]))
    }
}

/// A sampled point's analysis: `None` outside (not two Hopf points), else the exact l₁ at
/// each Hopf point when certified positive.
type Outcome = Result<Option<Vec<Option<f64>>>, String>;

/// The analysis of the family at the parameter values `values`.
fn analyse(prep: &PreparedFamily, values: &[(String, Q)]) -> Outcome {
    let borrowed: Vec<(&str, Q)> = values
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect();
    let an = prep.analyse(&borrowed, true).map_err(|e| e.to_string())?;
    if an.hopf.len() != 2 {
        return Ok(None);
    }
    Ok(Some(
        an.hopf
            .iter()
            .map(|h| match &h.exact {
                Some(Ok(e)) if e.sign > 0 => Some(e.value()),
                _ => None,
            })
            .collect(),
    ))
}

/// The analyses of the candidates on the available cores (up to 8), in the candidates' order.
fn analyse_all(prep: &PreparedFamily, candidates: &[Vec<(String, Q)>]) -> Vec<Outcome> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |k| k.get())
        .clamp(1, 8);
    let chunk = candidates.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = candidates
            .chunks(chunk)
            .map(|part| {
                scope.spawn(|| {
                    part.iter()
                        .map(|values| analyse(prep, values))
                        .collect::<Vec<Outcome>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| {
                h.join()
                    .unwrap_or_else(|_| vec![Err("a sampling thread panicked".to_string())])
            })
            .collect()
    })
}

/// The outcomes counted into `out` in the points' order: the points inside, those certified
/// positive at both Hopf points and the others; returns the range of the certified l₁.
fn tally(
    out: &mut Sampling,
    candidates: &[Vec<(String, Q)>],
    outcomes: Vec<Outcome>,
) -> Result<(f64, f64), String> {
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    for (values, outcome) in candidates.iter().zip(outcomes) {
        let Some(signs) = outcome? else { continue };
        out.inside += 1;
        let mut all = true;
        for v in signs {
            match v {
                Some(v) => {
                    min = min.min(v);
                    max = max.max(v);
                }
                None => all = false,
            }
        }
        if all {
            out.positive += 1;
        } else {
            let at: Vec<String> = values.iter().map(|(n, v)| format!("{n} = {v}")).collect();
            out.failures.push(format!("({})", at.join(", ")));
        }
    }
    Ok((min, max))
}

/// The sign of l₁ at the Hopf points of the family `index` of `st` over the domain
/// {f(λ, ρ, σ) < 0} of the parameters `vars` = (λ, ρ, σ), f the coefficient of x² in the
/// Hurwitz determinant R = f·x² + g of the family (x its parameter), `fixed` the other
/// parameters (rational). The domain is covered whole by (L, θ, τ) ∈ (0, L*) × [0, π/2] ×
/// (0, 1): L = λ², (ρ², σ²) = r(cos θ, sin θ) with r between the roots of the quadratic f
/// along the ray, r = r₁ + τ(r₂ − r₁), L* the exact supremum of L over the domain. Points:
/// Halton in bases 2, 3, 5 from index 1, each (λ, ρ, σ) rounded to a multiple of 1/4096; a
/// point without two critical values counts as outside. At each point inside, the critical
/// values are found exactly and l₁'s sign at each Hopf point is certified by the exact
/// enclosure (`omni_core::analysis::lyapunov`).
pub fn lyapunov_sampling(
    eq: &Equations,
    st: &SteadyMotions,
    index: usize,
    vars: [Var; 3],
    fixed: &[(String, Q)],
    n: usize,
) -> Result<Sampling, String> {
    let rays = Rays::new(eq, st, index, vars)?;
    let taylor = TaylorData::new(eq).map_err(|e| e.to_string())?;
    let prep = PreparedFamily::new(eq, &taylor, st, index).map_err(|e| e.to_string())?;
    let mut out = Sampling {
        points: 0,
        inside: 0,
        positive: 0,
        failures: Vec::new(),
        how: String::new(),
    };
    // The points first (cheap, in order), then the exact analyses on the available cores;
    // the tally is taken in the points' order, so the result does not depend on the threads.
    let mut candidates: Vec<Vec<(String, Q)>> = Vec::new();
    for k in 1..=n as u64 {
        out.points += 1;
        let Some(point) = rays.point(k)? else {
            continue;
        };
        let mut values: Vec<(String, Q)> = fixed.to_vec();
        for (v, p) in vars.iter().zip(point) {
            values.push((st.symbols.get_var(*v).name.clone(), grid(p)));
        }
        candidates.push(values);
    }
    let outcomes = analyse_all(&prep, &candidates);
    let (min, max) = tally(&mut out, &candidates, outcomes)?;
    let fixed_text: Vec<String> = fixed.iter().map(|(n, v)| format!("{n} = {v}")).collect();
    out.how = format!(
        "{n} Halton points (bases 2, 3, 5) of a map onto the whole domain f < 0 ((L, θ, τ) ↦ \
         L = λ², (ρ², σ²) = r(cos θ, sin θ), r between the roots of f along the ray, L below the \
         exact supremum), rounded to multiples of 1/4096, at {}: {} inside, l₁ at both Hopf \
         points certified > 0 by the exact enclosure at {} (l₁ from {min:.2e} to {max:.2e}); a \
         sampling, not a proof over the continuum",
        fixed_text.join(", "),
        out.inside,
        out.positive
    );
    Ok(out)
}

/// The name of `v` in Unicode.
fn unicode_name(symbols: &Symbols, v: Var) -> String {
    Printer::new(symbols).print(&RatFunc::var(v), Format::Unicode)
}

/// The sign of R on the interval (a, b) = `ends` over every parameter value where the
/// pattern holds: `Some(true)` proved positive, `Some(false)` refuted at an exact point,
/// `None` undecided; with the evidence in words. When R is quadratic in x, the pattern
/// (R < 0 exactly outside [x₋, x₊]) means a negative leading coefficient, R concave: then
/// R > 0 on [a, b] iff R(a) > 0 and R(b) > 0, decided at the two ends for every parameter
/// value. Otherwise x = a + (b − a)/(1 + s), s > 0, runs over (a, b) for every parameter.
fn sign_on_interval(
    r: &RatFunc,
    symbols: &Symbols,
    x: Var,
    ends: [&RatFunc; 2],
) -> Result<(Option<bool>, String), String> {
    let end_value = |e: &RatFunc| r.subs(&|v| (v == x).then(|| e.clone()));
    let quadratic = !r.denom().contains(x) && r.numer().degree(x) == Some(2);
    match (quadratic, end_value(ends[0]), end_value(ends[1])) {
        (true, Some(ra), Some(rb))
            if provably_positive(&ra, symbols) && provably_positive(&rb, symbols) =>
        {
            Ok((
                Some(true),
                format!(
                    "for every parameter value with the pattern (R quadratic in {} with negative \
                 leading coefficient, so concave), R > 0 on the closed interval, since R at its \
                 ends (the vertex, where R = M₁M₂, and 0) is proved > 0 by the sign machinery",
                    unicode_name(symbols, x)
                ),
            ))
        }
        _ => sign_through_interval(r, symbols, x, ends),
    }
}

/// The sign of R on (a, b) = `ends` over every parameter value, through
/// x = a + (b − a)/(1 + s), s > 0: proved positive by the sign machinery, or refuted at an
/// exact point, or undecided.
fn sign_through_interval(
    r: &RatFunc,
    symbols: &Symbols,
    x: Var,
    ends: [&RatFunc; 2],
) -> Result<(Option<bool>, String), String> {
    let mut t = symbols.clone();
    let si = t.add("s_", SymbolKind::Other, Sign::Positive);
    let s = t.var(si);
    let through = &(ends[0]
        + &(ends[1] - ends[0])
            .checked_div(&(&RatFunc::one() + &RatFunc::var(s)))
            .ok_or("division by zero")?);
    let on = r
        .subs(&|v| (v == x).then(|| through.clone()))
        .ok_or("R is singular on the interval")?;
    if provably_positive(&on, &t) {
        return Ok((
            Some(true),
            format!(
                "for every parameter value R > 0 on the interval: R({} = a + (b − a)/(1 + s)) \
                 proved > 0 for s > 0 by the sign machinery",
                unicode_name(symbols, x)
            ),
        ));
    }
    Ok(match counterexample(&on, &t) {
        Search::Found(point, value) => (
            Some(false),
            format!("R ≤ 0 inside the interval: {value} at the exact point {point} (s_ ↦ x = a + (b − a)/(1 + s_))"),
        ),
        Search::None(n) => (
            None,
            format!(
                "over all parameters R > 0 on the interval is not proved by the sign \
                 machinery, and no counterexample among {n} exact points"
            ),
        ),
        Search::Unsupported(why) => (None, format!("not decided in general: {why}")),
    })
}

/// The pattern at the witness point: R, a polynomial in x there, has exactly two simple real
/// roots x₋ < x₊, is negative outside them, and the interval [a, b] = `ends` lies strictly
/// between them. Returns the finding in words and whether the pattern holds.
fn witness_pattern(
    r: &RatFunc,
    symbols: &Symbols,
    x: Var,
    ends: [&RatFunc; 2],
    witness: &[(Var, Q)],
) -> Result<(String, bool), String> {
    let at = |e: &RatFunc| -> Result<RatFunc, String> {
        e.subs(&|v| {
            witness
                .iter()
                .find(|(w, _)| *w == v)
                .map(|(_, q)| RatFunc::from(q.clone()))
        })
        .ok_or_else(|| "singular at the witness point".to_string())
    };
    let rw = at(r)?;
    let (a, b) = (at(ends[0])?, at(ends[1])?);
    let (Some(a), Some(b)) = (a.as_constant(), b.as_constant()) else {
        return Err("the witness point does not fix the interval's ends".into());
    };
    if rw.vars().iter().any(|&v| v != x) || rw.denom().contains(x) {
        return Err("the witness point does not fix every parameter of R".into());
    }
    let up = UPoly::from_poly(rw.numer(), x).ok_or("R is not a polynomial in the parameter")?;
    let up = match rw.denom().as_constant() {
        Some(d) if d.is_negative() => -&up,
        _ => up,
    };
    let sf = up.square_free_part();
    let mut roots = sf.real_roots();
    for r in roots.iter_mut() {
        r.refine(&Q::from_i128(1, 1 << 40));
    }
    let deg = up.degree().unwrap_or(0);
    let lead_negative = up.coefficients().last().is_some_and(|c| c.is_negative());
    let (lo, hi) = (a.clone().min(b.clone()), a.max(b));
    // Exactly two simple real roots, R < 0 outside them (even degree, negative leading
    // coefficient, no root of even multiplicity), and the interval strictly inside.
    let simple = up.square_free().len() == 1;
    let holds = roots.len() == 2
        && simple
        && deg % 2 == 0
        && lead_negative
        && roots[0].hi < lo
        && roots[1].lo > hi
        && sf.count_roots(&roots[0].hi, &roots[1].lo) == 0;
    let wtext: Vec<String> = witness
        .iter()
        .map(|(v, q)| format!("{} = {q}", unicode_name(symbols, *v)))
        .collect();
    let rtext: Vec<String> = roots.iter().map(|r| r.to_string()).collect();
    let text = format!(
        "at {}: R has degree {deg} in {} with leading coefficient {}, real roots {} ({} = \
         [{}, {}] between them: {})",
        wtext.join(", "),
        unicode_name(symbols, x),
        if lead_negative { "< 0" } else { "≥ 0" },
        if rtext.is_empty() {
            "none".to_string()
        } else {
            rtext.join(", ")
        },
        "the interval",
        lo,
        hi,
        if holds { "yes" } else { "no" }
    );
    Ok((text, holds))
}

/// The sign pattern of the family's Hurwitz determinant R in its parameter x: at the witness
/// point, the real roots of R and whether R < 0 exactly outside [x₋, x₊] with
/// x₋ < a < b < x₊ (a, b the interval's ends there); over all parameters, the sign of R on
/// (a, b) by the sign machinery on R(a + (b − a)/(1 + s)), s > 0, or a counterexample at an
/// exact point.
pub fn hurwitz_pattern(
    r: &RatFunc,
    symbols: &Symbols,
    x: Var,
    ends: [&RatFunc; 2],
    witness: &[(Var, Q)],
) -> Result<Pattern, String> {
    // Over all parameters where the pattern holds, then at the witness.
    let (universal, general) = sign_on_interval(r, symbols, x, ends)?;
    let (witness, witness_holds) = witness_pattern(r, symbols, x, ends, witness)?;
    Ok(Pattern {
        witness,
        witness_holds,
        universal,
        general,
    })
}

/// Samplings already computed in this process, by their arguments (a claims file may ask for
/// the same sampling twice: S3.L1-positive and S3.domains).
type SamplingCache = std::sync::Mutex<Vec<(String, Sampling)>>;

fn sampling_cache() -> &'static SamplingCache {
    static CACHE: std::sync::OnceLock<SamplingCache> = std::sync::OnceLock::new();
    CACHE.get_or_init(|| std::sync::Mutex::new(Vec::new()))
}

/// [`lyapunov_sampling`], computed once per process for the same model, family and arguments.
pub fn cached_sampling(
    eq: &Equations,
    st: &SteadyMotions,
    index: usize,
    vars: [Var; 3],
    fixed: &[(String, Q)],
    n: usize,
) -> Result<Sampling, String> {
    let key = format!(
        "{}|{:?}|{:?}|{index}|{vars:?}|{fixed:?}|{n}",
        eq.spec().name,
        st.given,
        st.families[index].equations
    );
    if let Ok(c) = sampling_cache().lock() {
        if let Some((_, s)) = c.iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
    }
    let s = lyapunov_sampling(eq, st, index, vars, fixed, n)?;
    if let Ok(mut c) = sampling_cache().lock() {
        c.push((key, s.clone()));
    }
    Ok(s)
}

/// The classification of the parameters (λ, ρ, σ) = `vars` of the family `index` by its
/// Hurwitz determinant R = f·x² + g (x the family's parameter): domain I = {f ≥ 0}, domain
/// II = {f < 0}. Proved: g > 0; every other Liénard–Chipart condition holds on the family;
/// the curve's input is u = a + b·x² with b > 0. Sampled: l₁ > 0 at the Hopf points of II
/// ([`cached_sampling`]).
pub fn domains(
    eq: &Equations,
    st: &SteadyMotions,
    index: usize,
    vars: [Var; 3],
    fixed: &[(String, Q)],
    n: usize,
) -> Result<Domains, String> {
    let HurwitzQuadratic {
        curve, lin, f, g, ..
    } = hurwitz_quadratic(eq, st, index)?;
    let x = curve.parameter;
    let r = &lin.hurwitz[lin.reduced.degree(lin.mu).unwrap_or(0) as usize - 2];
    let symbols = &st.symbols;
    let pos = |e: &RatFunc| provably_positive(e, symbols);
    let g_pos = pos(&g);
    // The other conditions: each is R up to a positive factor, or positive for x ≠ 0 once
    // x² is divided out.
    let x2 = RatFunc::var(x).pow(2).ok_or("x is zero")?;
    let others_hold = lin.conditions.iter().all(|c| {
        c.checked_div(r).is_some_and(|k| pos(&k))
            || pos(c)
            || c.checked_div(&x2).is_some_and(|k| pos(&k))
    });
    // u = a + b x² with b > 0: u increases with |x|.
    let u = &curve.input_value;
    let u_exps: Vec<i32> = u
        .numer()
        .coefficients_in(x)
        .iter()
        .map(|(k, _)| *k)
        .collect();
    let b = RatFunc::from(u.numer().coefficient(x, 2))
        .checked_div(&RatFunc::from(u.denom().clone()))
        .ok_or("zero denominator")?;
    let u_increasing =
        !u.denom().contains(x) && u_exps.iter().all(|k| *k == 0 || *k == 2) && pos(&b);
    let smp = cached_sampling(eq, st, index, vars, fixed, n)?;
    let sampled = smp.inside > 0 && smp.failures.is_empty();
    let p = Printer::new(symbols);
    let xn = p.print(&RatFunc::var(x), Format::Unicode);
    let un = p.print(&RatFunc::var(curve.input), Format::Unicode);
    let yes = |b: bool| if b { "proved" } else { "NOT proved" };
    let how = format!(
        "R = f·{xn}² + g with g > 0 {} and the other Liénard–Chipart conditions {} on the \
         family: domain I = {{f ≥ 0}}: R ≥ g > 0, every rotary motion asymptotically stable, no \
         critical point; domain II = {{f < 0}}: R = 0 at {xn}± = ±√(−g/f), stable for |{xn}| < \
         {xn}₊, unstable beyond; {un} = a + b·{xn}² with b > 0 {} (the stable side is {un} < \
         {un}(±)); l₁ > 0 at {} of {} sampled points of II (S3.L1-positive's sampling): \
         subcritical Hopf points, so the unstable cycles live at {un} below {un}(±) with \
         amplitude √(−β/(ω₀l₁)) → 0 as {un} increases to it",
        yes(g_pos),
        yes(others_hold),
        yes(u_increasing),
        smp.positive,
        smp.inside
    );
    Ok(Domains {
        f,
        g,
        holds: g_pos && others_hold && u_increasing && sampled,
        how,
    })
}
