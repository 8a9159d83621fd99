//! Selectors: which derived quantity a claim is about, evaluated on the derived model.
//!
//! A selector is a path of segments separated by `.`, each a name with optional arguments in
//! parentheses: `mass_matrix`, `rhs`, `linearization(nu1 = 0, nu2 = v, nu3 = 0).B`,
//! `steady(nu1 = p, nu2 = r, nu3 = Lambda*omega; u3 = -rho*u1).family(2).vertex.input`.
//!
//! Beyond the derived formulas ([`super::facts`] computes these): `point_velocity(ξ, η)` (a
//! body point's velocity from the kinematics), `wheel_rows(ξ, η, e_ξ, e_η; …)` (constraint rows
//! of wheels placed in the body), `energy_on_level(linear = k; ν)` (the energy with ν
//! eliminated by the linear integral), `lyapunov_scaling(p)` (L₁(p)/L₁(1)); on a value `.at(x =
//! e, …)`, `.times(e)`, `.supremum_where_negative(x, y, z)`; on a family
//! `.hurwitz_pattern(witness)`, `.lyapunov_sampling(n; x, y, z; p = q)`, `.domains(…)`,
//! `.curve.input`.

//!
//! Each kind of segment is a table of functions, one file per group: the first segment (a
//! quantity of the model or an analysis, [`heads`]), the parts of a linearization
//! ([`linearization`]), of steady motions and a steady family ([`family`]), and the
//! operations on a value ([`value`]).

mod family;
mod heads;
mod linearization;
mod value;

use super::claims::{split_top, Shape};
use super::facts::Fact;
use crate::Equations;
use omni_core::algebra::{Matrix, Poly, RatFunc, Sign, Symbols, Var, Q};
use omni_core::analysis::steady::SteadyMotions;
use omni_core::analysis::Linearization;
use omni_core::front::{parse_str, Scope};

/// A derived quantity and the symbol table its expressions live in.
#[derive(Clone, Debug)]
pub struct Selected {
    /// The symbols (the model's, extended by an analysis with its new names).
    pub symbols: Symbols,
    /// The value.
    pub value: Shape<RatFunc>,
    /// For motions on a level set: each pseudoacceleration variable's value and the
    /// eliminated pseudovelocity's value (what a printed equation is checked against).
    pub motions: Option<Motions>,
    /// Where it came from, in words (for the evidence).
    pub note: String,
    /// A derived fact that is not a formula (a supremum, a sampling, a sign pattern).
    pub fact: Option<Fact>,
    /// How the quantity was derived, in words, when the evidence should say it.
    pub how: Vec<String>,
}

/// The equations of motion solved for ν̇ on a level of a first integral.
#[derive(Clone, Debug)]
pub struct Motions {
    /// ν̇_α ↦ its value.
    pub accelerations: Vec<(Var, RatFunc)>,
    /// The eliminated ν and its value from the integral.
    pub eliminated: (Var, RatFunc),
}

/// A segment of a selector: a name and its raw arguments.
#[derive(Clone, Debug, PartialEq)]
struct Segment {
    name: String,
    args: Option<String>,
}

fn segments(text: &str) -> Result<Vec<Segment>, String> {
    let parts = split_top(text, '.').ok_or("the parentheses of the selector do not balance")?;
    parts
        .iter()
        .map(|p| {
            let p = p.trim();
            match p.find('(') {
                Some(k) if p.ends_with(')') => Ok(Segment {
                    name: p[..k].trim().to_string(),
                    args: Some(p[k + 1..p.len() - 1].trim().to_string()),
                }),
                Some(_) => Err(format!("`{p}`: text after the closing parenthesis")),
                None if p.is_empty() => Err("an empty segment in the selector".into()),
                None => Ok(Segment {
                    name: p.to_string(),
                    args: None,
                }),
            }
        })
        .collect()
}

fn parse_in(symbols: &Symbols, text: &str) -> Result<RatFunc, String> {
    parse_str(text, &Scope::everything(symbols)).map_err(|e| format!("`{text}`: {e}"))
}

fn var_in(symbols: &Symbols, name: &str) -> Result<Var, String> {
    symbols
        .var_named(name.trim())
        .ok_or_else(|| format!("no symbol `{}` here", name.trim()))
}

fn no_args(s: &Segment) -> Result<(), String> {
    match &s.args {
        None => Ok(()),
        Some(_) => Err(format!("`{}` takes no arguments", s.name)),
    }
}

/// ν̇ in closed form, or the error that it was not formed.
fn acceleration(eq: &Equations) -> Result<&[RatFunc], String> {
    eq.acceleration().ok_or_else(|| no_acceleration(eq))
}

/// Why ν̇ (and the time derivatives that need it) is not there.
fn no_acceleration(eq: &Equations) -> String {
    match eq.acceleration_omitted() {
        Some(why) => why.to_string(),
        None => "the time derivative needs ν̇, which has no witness here".into(),
    }
}

fn matrix_shape(m: &Matrix) -> Shape<RatFunc> {
    Shape::Matrix(m.to_rows())
}

/// Indices from 1 to n, each at most once (a minor of rows 1, 1 is no minor).
fn index_list(args: &str, n: usize) -> Result<Vec<usize>, String> {
    let mut out: Vec<usize> = Vec::new();
    for t in args.split(',') {
        let k = match t.trim().parse::<usize>() {
            Ok(k) if k >= 1 && k <= n => k - 1,
            _ => return Err(format!("`{}` is not an index from 1 to {n}", t.trim())),
        };
        if out.contains(&k) {
            return Err(format!("the index {} is given twice", k + 1));
        }
        out.push(k);
    }
    Ok(out)
}

/// One index from 1 to n (`family(2)`, `hurwitz(3)`).
fn single_index(args: &str, n: usize) -> Result<usize, String> {
    match index_list(args, n)?[..] {
        [k] => Ok(k),
        _ => Err(format!("`{args}`: one index from 1 to {n}")),
    }
}

/// What a path segment applies to.
enum Node {
    Value(Shape<RatFunc>),
    Lin(Box<Linearization>),
    Steady(Box<SteadyMotions>),
    /// A steady family: the motions, the path inside the family (`""`, `"curve"`,
    /// `"vertex"`) and the family's index.
    Family(Box<SteadyMotions>, &'static str, usize),
}

/// What the segments of one selector share while it is evaluated: the model, the claim's
/// symbols, the table the current value lives in, and what a segment records beside its value.
struct Ctx<'e> {
    eq: &'e Equations,
    /// The model's table extended with the claim's own symbols.
    base: &'e Symbols,
    /// The table of the current value (an analysis's, extended by `base`).
    symbols: Symbols,
    motions: Option<Motions>,
    fact: Option<Fact>,
    how: Vec<String>,
}

/// A table of selector segments by name (one per file: [`heads`], [`linearization`],
/// [`family`], [`value`]); a new selector is one entry and its function.
type Table<F> = [(&'static str, F)];

/// The function of `name` in a table.
fn find<F: Copy>(table: &Table<F>, name: &str) -> Option<F> {
    table.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// Evaluates `selector` on the model. `base` is the model's table extended with the claim's
/// own symbols (for selectors that parse expressions).
pub fn select(eq: &Equations, base: &Symbols, selector: &str) -> Result<Selected, String> {
    let segs = segments(selector)?;
    let mut cx = Ctx {
        eq,
        base,
        symbols: base.clone(),
        motions: None,
        fact: None,
        how: Vec::new(),
    };
    let mut node = heads::head(&mut cx, &segs[0])?;
    for s in &segs[1..] {
        node = match node {
            Node::Lin(lin) => linearization::step(&mut cx, &lin, s)?,
            Node::Steady(st) => family::steady_step(st, s)?,
            Node::Family(st, path, k) => family::step(&mut cx, st, path, k, s)?,
            Node::Value(v) => value::step(&mut cx, v, s)?,
        };
    }
    match node {
        Node::Value(value) => Ok(Selected {
            symbols: cx.symbols,
            value,
            motions: cx.motions,
            note: selector.to_string(),
            fact: cx.fact,
            how: cx.how,
        }),
        _ => Err("the selector names an analysis, not a quantity (add e.g. `.B`)".into()),
    }
}

/// `n` expressions separated by commas.
fn exprs(symbols: &Symbols, text: &str, n: usize) -> Result<Vec<RatFunc>, String> {
    let parts = split_top(text, ',').ok_or("the parentheses do not balance")?;
    if parts.len() != n {
        return Err(format!("`{text}`: {n} expressions expected"));
    }
    parts.iter().map(|p| parse_in(symbols, p)).collect()
}

/// Three variable names separated by commas.
fn three_vars(symbols: &Symbols, text: &str) -> Result<[Var; 3], String> {
    let v: Vec<Var> = text
        .split(',')
        .map(|n| var_in(symbols, n))
        .collect::<Result<_, _>>()?;
    <[Var; 3]>::try_from(v).map_err(|_| format!("`{text}`: three variables expected"))
}

/// `name = rational, ...`.
fn rationals(symbols: &Symbols, text: &str) -> Result<Vec<(String, Q)>, String> {
    rational_values(symbols, text).map(|values| {
        values
            .into_iter()
            .map(|(v, q)| (symbols.get_var(v).name.clone(), q))
            .collect()
    })
}

/// `x = q, ...` with rational values, each within the declared sign of its symbol (a witness
/// or a fixed value at λ = −1 for λ > 0 is a point outside the model's domain).
fn rational_values(symbols: &Symbols, text: &str) -> Result<Vec<(Var, Q)>, String> {
    assignments_in(symbols, text)?
        .into_iter()
        .map(|(v, e)| {
            let q = e
                .as_constant()
                .ok_or_else(|| format!("`{text}`: rational values expected"))?;
            let s = symbols.get_var(v);
            let outside = match s.sign {
                Sign::Positive => !q.is_positive(),
                Sign::NonZero => num_traits::Zero::is_zero(&q),
                Sign::Real => false,
            };
            if outside {
                return Err(format!(
                    "`{} = {q}` is outside the declared sign of `{}`",
                    s.name, s.name
                ));
            }
            Ok((v, q))
        })
        .collect()
}

/// The most points a sampling selector may ask for (each is an exact analysis).
pub const MAX_SAMPLES: usize = 10_000;

/// The number of points of a sampling selector, from 1 to [`MAX_SAMPLES`].
fn sample_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_SAMPLES).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{}`: the number of points is from 1 to {MAX_SAMPLES}",
            text.trim()
        )),
    }
}

/// The analysis table with the claim's symbols added after its own (indices kept).
fn extend(analysis: &Symbols, base: &Symbols) -> Symbols {
    let mut t = analysis.clone();
    for (_, s) in base.iter() {
        if t.id(&s.name).is_none() {
            t.add_with_display(&s.name, &s.unicode, &s.latex, s.kind, s.sign);
        }
    }
    t
}

/// `x = e, ...` parsed in `symbols`.
pub fn assignments_in(symbols: &Symbols, text: &str) -> Result<Vec<(Var, RatFunc)>, String> {
    split_top(text, ',')
        .ok_or("the parentheses do not balance")?
        .iter()
        .map(|p| {
            let (n, v) = p
                .split_once('=')
                .ok_or_else(|| format!("`{p}` is not `x = e`"))?;
            Ok((var_in(symbols, n)?, parse_in(symbols, v.trim())?))
        })
        .collect()
}

/// `e` with the assignments substituted (simultaneously).
pub fn substitute(e: &RatFunc, sub: &[(Var, RatFunc)]) -> Result<RatFunc, String> {
    let f = |v: Var| sub.iter().find(|(x, _)| *x == v).map(|(_, e)| e.clone());
    e.subs(&f)
        .ok_or_else(|| "the substitution divides by zero".to_string())
}

/// A polynomial as a rational function (for the family's equations).
pub fn poly(p: &Poly) -> RatFunc {
    RatFunc::from(p.clone())
}
