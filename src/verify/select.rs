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

use super::claims::{split_top, Shape};
use super::facts::{self, Fact};
use crate::Equations;
use omni_core::algebra::{Matrix, Poly, RatFunc, Sign, SymbolKind, Symbols, Var, Q};
use omni_core::analysis::steady::{steady, Family, SteadyMotions};
use omni_core::analysis::{conditions_at_infinity, linearize, Linearization};
use omni_core::front::{parse_str, Scope};
use omni_core::mechanics::IntegralKind;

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
enum Node<'a> {
    Value(Shape<RatFunc>),
    Lin(Box<Linearization>),
    Steady(Box<SteadyMotions>),
    Family(Box<SteadyMotions>, &'a str, usize),
}

/// Evaluates `selector` on the model. `base` is the model's table extended with the claim's
/// own symbols (for selectors that parse expressions).
pub fn select(eq: &Equations, base: &Symbols, selector: &str) -> Result<Selected, String> {
    let segs = segments(selector)?;
    let spec = eq.spec();
    let m = spec.m();
    let nu: Vec<RatFunc> = (0..m).map(|a| RatFunc::var(spec.nu(a))).collect();
    let mut symbols = base.clone();
    let mut motions = None;
    let mut fact: Option<Fact> = None;
    let mut how: Vec<String> = Vec::new();
    let first = &segs[0];
    let mut node: Node = match first.name.as_str() {
        "linearization" => {
            let at = first
                .args
                .as_deref()
                .ok_or("linearization(point) needs the point")?;
            let lin = linearize(eq, at).map_err(|e| e.to_string())?;
            Node::Lin(Box::new(lin))
        }
        "steady" => {
            let args = first.args.as_deref().unwrap_or("");
            let (unknowns, given) = args.split_once(';').unwrap_or((args, ""));
            let st = steady(eq, unknowns.trim(), given.trim()).map_err(|e| e.to_string())?;
            Node::Steady(Box::new(st))
        }
        name => {
            let v = match name {
                "mass_matrix" => matrix_shape(eq.mass_matrix()),
                "rhs" => Shape::Vector(eq.rhs().to_vec()),
                "acceleration" => Shape::Vector(acceleration(eq)?.to_vec()),
                "p_functions" => Shape::Vector(eq.p_functions().to_vec()),
                "momenta" => Shape::Vector(eq.momenta().to_vec()),
                "lagrangian_brackets" => Shape::Vector(eq.lagrangian_brackets().to_vec()),
                "lagrangian" => Shape::Scalar(eq.lagrangian().clone()),
                "brackets" => matrix_shape(eq.brackets()),
                "brackets_star" => matrix_shape(eq.brackets_star()),
                "dt_momenta" => Shape::Vector(
                    (0..m)
                        .map(|a| {
                            eq.time_derivative(&eq.lagrangian().diff_var(spec.nu(a)))
                                .ok_or_else(|| no_acceleration(eq))
                        })
                        .collect::<Result<_, _>>()?,
                ),
                "integrals" => {
                    // The energy first, then the linear integrals, as a paper lists them.
                    let mut v: Vec<RatFunc> = Vec::new();
                    for kind in [IntegralKind::Energy, IntegralKind::Linear] {
                        v.extend(
                            eq.first_integrals()
                                .iter()
                                .filter(|i| i.kind == kind)
                                .map(|i| i.expr.clone()),
                        );
                    }
                    Shape::Vector(v)
                }
                "measure" => {
                    let mu = eq
                        .invariant_measure()
                        .ok_or("the derivation found no invariant measure")?;
                    let mut density = RatFunc::one();
                    for (a, e) in mu.exponents.iter().enumerate() {
                        let k = e
                            .as_constant()
                            .filter(|q| q.is_integer())
                            .and_then(|q| i32::try_from(q.numer()).ok())
                            .ok_or("the measure's exponents are not small integers")?;
                        let p = nu[a].pow(k).ok_or("the measure's density is singular")?;
                        density = &density * &p;
                    }
                    Shape::Scalar(density)
                }
                "xi" => Shape::Matrix(
                    spec.constraint_rows
                        .iter()
                        .map(|&i| spec.map.row(i).to_vec())
                        .collect(),
                ),
                "xi_nu" => Shape::Vector(
                    spec.constraint_rows
                        .iter()
                        .map(|&i| {
                            spec.map
                                .row(i)
                                .iter()
                                .zip(&nu)
                                .fold(RatFunc::zero(), |s, (x, n)| &s + &(x * n))
                        })
                        .collect(),
                ),
                "integrable" => {
                    let c = eq
                        .constraints()
                        .integrable
                        .first()
                        .ok_or("no integrable combination of the constraints")?;
                    Shape::Vector(c.coefficients.clone())
                }
                "nonholonomic" => Shape::Scalar(RatFunc::int(eq.constraints().nonholonomic as i64)),
                "inverse_kinematics" => {
                    // ν from the rows of q̇ = V(q)ν that are not constraints.
                    let free: Vec<usize> = (0..spec.n())
                        .filter(|i| !spec.constraint_rows.contains(i))
                        .collect();
                    if free.len() != m {
                        return Err("the kinematic rows are not square".into());
                    }
                    let v =
                        Matrix::from_rows(free.iter().map(|&i| spec.map.row(i).to_vec()).collect());
                    let inv = v.inverse().ok_or("the kinematic rows are singular")?;
                    let qdot: Vec<RatFunc> =
                        free.iter().map(|&i| RatFunc::var(spec.qdot(i))).collect();
                    Shape::Vector(inv.mul_vec(&qdot))
                }
                "rhs_in_inputs" => {
                    let c = &spec.combinations;
                    let sub = |v: Var| {
                        c.iter()
                            .find(|(i, _)| Some(*i) == v.symbol())
                            .map(|(_, e)| e.clone())
                    };
                    Shape::Vector(
                        eq.rhs()
                            .iter()
                            .map(|e| e.subs(&sub).ok_or("a combination is singular"))
                            .collect::<Result<_, _>>()?,
                    )
                }
                "rhs_at" => {
                    let args = first
                        .args
                        .as_deref()
                        .ok_or("rhs_at(point) needs the point")?;
                    let sub = assignments_in(&symbols, args)?;
                    Shape::Vector(
                        eq.rhs()
                            .iter()
                            .map(|e| substitute(e, &sub))
                            .collect::<Result<_, _>>()?,
                    )
                }
                "level" => {
                    let args = first
                        .args
                        .as_deref()
                        .ok_or("level(kind = value; nu) needs arguments")?;
                    let (lhs, var) = args.split_once(';').ok_or("level(kind = value; nu)")?;
                    let (kind, value) = lhs.split_once('=').ok_or("level(kind = value; nu)")?;
                    let kind = match kind.trim() {
                        "energy" => IntegralKind::Energy,
                        "linear" => IntegralKind::Linear,
                        k => return Err(format!("`{k}` is not an integral kind (energy, linear)")),
                    };
                    let integral = eq
                        .first_integrals()
                        .iter()
                        .find(|i| i.kind == kind)
                        .ok_or("the derivation found no such integral")?;
                    let level = parse_in(&symbols, value.trim())?;
                    let x = var_in(&symbols, var)?;
                    // I = a·x + b with a, b free of x: x = (level − b)/a.
                    let zero = |v: Var| (v == x).then(RatFunc::zero);
                    let b = integral
                        .expr
                        .subs(&zero)
                        .ok_or("the integral is singular")?;
                    let a = integral.expr.diff_var(x);
                    if a.is_zero()
                        || a.contains(x)
                        || !(&(&a * &RatFunc::var(x)) + &b).eq(&integral.expr)
                    {
                        return Err("the integral is not linear in the eliminated velocity".into());
                    }
                    let value = (&level - &b).checked_div(&a).ok_or("division by zero")?;
                    let on = |v: Var| (v == x).then(|| value.clone());
                    let mut acc = Vec::new();
                    for a in 0..m {
                        if spec.nu(a) == x {
                            continue;
                        }
                        let e = acceleration(eq)?[a]
                            .subs(&on)
                            .ok_or("singular on the level")?;
                        acc.push((spec.nudot(a), e));
                    }
                    motions = Some(Motions {
                        accelerations: acc.clone(),
                        eliminated: (x, value),
                    });
                    Shape::Vector(acc.into_iter().map(|(_, e)| e).collect())
                }
                "point_velocity" => {
                    let args = first
                        .args
                        .as_deref()
                        .ok_or("point_velocity(xi, eta) needs the point")?;
                    let p = exprs(&symbols, args, 2)?;
                    Shape::Vector(facts::point_velocity(eq, &symbols, &p[0], &p[1])?.to_vec())
                }
                "wheel_rows" => {
                    let args = first
                        .args
                        .as_deref()
                        .ok_or("wheel_rows(xi, eta, e_xi, e_eta; ...) needs the wheels")?;
                    let rows = split_top(args, ';')
                        .ok_or("the parentheses do not balance")?
                        .iter()
                        .map(|w| {
                            let p = exprs(&symbols, w, 4)?;
                            let w = [p[0].clone(), p[1].clone(), p[2].clone(), p[3].clone()];
                            facts::wheel_row(eq, &symbols, &w)
                        })
                        .collect::<Result<Vec<_>, String>>()?;
                    Shape::Matrix(rows)
                }
                "energy_on_level" => {
                    let args = first
                        .args
                        .as_deref()
                        .ok_or("energy_on_level(linear = value; nu) needs arguments")?;
                    let (lhs, var) = args
                        .split_once(';')
                        .ok_or("energy_on_level(linear = value; nu)")?;
                    let (kind, value) = lhs
                        .split_once('=')
                        .ok_or("energy_on_level(linear = value; nu)")?;
                    if kind.trim() != "linear" {
                        return Err(
                            "energy_on_level eliminates a velocity by the linear integral".into(),
                        );
                    }
                    let level = parse_in(&symbols, value.trim())?;
                    let x = var_in(&symbols, var)?;
                    Shape::Scalar(facts::energy_on_level(eq, &level, x)?)
                }
                "lyapunov_scaling" => {
                    let p = var_in(&symbols, first.args.as_deref().unwrap_or(""))?;
                    let (factor, ev) = facts::lyapunov_scaling(eq, p)?;
                    how.push(ev);
                    Shape::Scalar(factor)
                }
                other => return Err(format!("unknown quantity `{other}`")),
            };
            if !matches!(
                name,
                "rhs_at"
                    | "level"
                    | "point_velocity"
                    | "wheel_rows"
                    | "energy_on_level"
                    | "lyapunov_scaling"
            ) {
                no_args(first)?;
            }
            Node::Value(v)
        }
    };
    for s in &segs[1..] {
        node = match node {
            Node::Lin(lin) => {
                let v = match s.name.as_str() {
                    "B" => matrix_shape(&lin.jacobian),
                    "charpoly" => Shape::Scalar(RatFunc::from(lin.charpoly.clone())),
                    "reduced" => Shape::Scalar(RatFunc::from(lin.reduced.clone())),
                    "conditions" => Shape::Vector(lin.conditions.clone()),
                    "zero_roots" => Shape::Scalar(RatFunc::int(lin.zero_roots as i64)),
                    // The stability class as four counts, read by `compare: asymptotically
                    // stable`: the zero roots, dim ker B, whether a condition is violated
                    // (0 or 1), and the conditions left that the sign machinery did not decide.
                    "stability" => Shape::Vector(
                        [
                            lin.zero_roots,
                            lin.kernel_dimension,
                            usize::from(lin.violated),
                            lin.conditions.len(),
                        ]
                        .map(|k| RatFunc::int(i64::try_from(k).unwrap_or(i64::MAX)))
                        .to_vec(),
                    ),
                    "hurwitz" => {
                        let k = single_index(s.args.as_deref().unwrap_or(""), lin.hurwitz.len())?;
                        Shape::Scalar(lin.hurwitz[k].clone())
                    }
                    "conditions_at_infinity" => {
                        let x = var_in(&lin.symbols, s.args.as_deref().unwrap_or(""))?;
                        Shape::Vector(conditions_at_infinity(&lin.conditions, x, &lin.symbols))
                    }
                    "coefficient" => {
                        let k: i32 = s
                            .args
                            .as_deref()
                            .unwrap_or("")
                            .trim()
                            .parse()
                            .map_err(|_| "coefficient(k) needs a power of mu")?;
                        Shape::Scalar(RatFunc::from(lin.charpoly.coefficient(lin.mu, k)))
                    }
                    other => return Err(format!("a linearization has no `{other}`")),
                };
                symbols = extend(&lin.symbols, base);
                Node::Value(v)
            }
            Node::Steady(st) => match s.name.as_str() {
                "family" => {
                    let k = single_index(s.args.as_deref().unwrap_or(""), st.families.len())?;
                    Node::Family(st, "", k)
                }
                other => return Err(format!("steady motions have no `{other}` (family(n))")),
            },
            Node::Family(st, path, k) => {
                let fam: &Family = &st.families[k];
                symbols = extend(&st.symbols, base);
                match (path, s.name.as_str()) {
                    ("", "linearization") => {
                        let lin = st.linearize(eq, fam).map_err(|e| e.to_string())?;
                        Node::Lin(Box::new(lin))
                    }
                    ("", "equation") => {
                        let e = fam.equations.first().ok_or("the family has no equation")?;
                        Node::Value(Shape::Scalar(RatFunc::from(e.clone())))
                    }
                    ("", "solved") => Node::Value(Shape::Vector(
                        fam.solved.iter().map(|(_, e)| e.clone()).collect(),
                    )),
                    ("", "curve") => Node::Family(st, "curve", k),
                    ("", "lyapunov_sampling") => {
                        // `n; lambda, rho, sigma; Lambda = 1`
                        let args = s.args.as_deref().unwrap_or("");
                        let parts = split_top(args, ';').ok_or("unbalanced")?;
                        let [n, vars, fixed] = parts.as_slice() else {
                            return Err("lyapunov_sampling(n; x, y, z; p = value, ...)".into());
                        };
                        let n = sample_count(n)?;
                        let vars = three_vars(&symbols, vars)?;
                        let fixed = rationals(&symbols, fixed)?;
                        let smp = facts::cached_sampling(eq, &st, k, vars, &fixed, n)?;
                        let counts = [smp.points, smp.inside, smp.positive]
                            .map(|c| RatFunc::int(i64::try_from(c).unwrap_or(i64::MAX)));
                        fact = Some(Fact::Sampling(smp));
                        Node::Value(Shape::Vector(counts.to_vec()))
                    }
                    ("", "domains") => {
                        // `n; lambda, rho, sigma; Lambda = 1`: the sampling of l₁ as above.
                        let args = s.args.as_deref().unwrap_or("");
                        let parts = split_top(args, ';').ok_or("unbalanced")?;
                        let [n, vars, fixed] = parts.as_slice() else {
                            return Err("domains(n; x, y, z; p = value, ...)".into());
                        };
                        let n = sample_count(n)?;
                        let vars = three_vars(&symbols, vars)?;
                        let fixed = rationals(&symbols, fixed)?;
                        let d = facts::domains(eq, &st, k, vars, &fixed, n)?;
                        let value = Shape::Vector(vec![d.f.clone(), d.g.clone()]);
                        fact = Some(Fact::Domains(d));
                        Node::Value(value)
                    }
                    ("", "hurwitz_pattern") => {
                        let c = fam.curve.as_ref().ok_or("the family is not a curve")?;
                        let vertex = c.folds.first().ok_or("the curve has no vertex")?;
                        let lin = st.linearize(eq, fam).map_err(|e| e.to_string())?;
                        let deg = lin.reduced.degree(lin.mu).unwrap_or(0);
                        if deg < 2 {
                            return Err("no Hurwitz determinant Δₙ₋₁".into());
                        }
                        let r = lin.hurwitz[deg as usize - 2].clone();
                        let witness = rational_values(&symbols, s.args.as_deref().unwrap_or(""))?;
                        let p = facts::hurwitz_pattern(
                            &r,
                            &symbols,
                            c.parameter,
                            [&vertex.parameter, &RatFunc::zero()],
                            &witness,
                        )?;
                        fact = Some(Fact::Pattern(p));
                        Node::Value(Shape::Scalar(r))
                    }
                    ("", "vertex") => Node::Family(st, "vertex", k),
                    ("curve", "solved") => {
                        let c = fam.curve.as_ref().ok_or("the family is not a curve")?;
                        Node::Value(Shape::Vector(
                            c.solved.iter().map(|(_, e)| e.clone()).collect(),
                        ))
                    }
                    ("curve", "input") => {
                        let c = fam.curve.as_ref().ok_or("the family is not a curve")?;
                        Node::Value(Shape::Scalar(c.input_value.clone()))
                    }
                    ("vertex", w) => {
                        let c = fam.curve.as_ref().ok_or("the family is not a curve")?;
                        let f = c.folds.first().ok_or("the curve has no vertex")?;
                        Node::Value(Shape::Scalar(match w {
                            "parameter" => f.parameter.clone(),
                            "input" => f.input.clone(),
                            "curvature" => f.curvature.clone(),
                            _ => return Err(format!("a vertex has no `{w}`")),
                        }))
                    }
                    (_, other) => return Err(format!("a family has no `{other}`")),
                }
            }
            Node::Value(v) => match s.name.as_str() {
                "upper" => match v {
                    Shape::Matrix(rows) => {
                        let mut out = Vec::new();
                        for i in 0..rows.len() {
                            for j in i + 1..rows.len() {
                                out.push(rows[i][j].clone());
                            }
                        }
                        Node::Value(Shape::Vector(out))
                    }
                    _ => return Err("`upper` needs a matrix".into()),
                },
                "at" => {
                    let sub = assignments_in(&symbols, s.args.as_deref().unwrap_or(""))?;
                    Node::Value(v.try_map(|e| substitute(e, &sub))?)
                }
                "times" => {
                    let k = parse_in(&symbols, s.args.as_deref().unwrap_or(""))?;
                    Node::Value(v.try_map(|e| Ok::<_, String>(e * &k))?)
                }
                "supremum_where_negative" => {
                    let vars = three_vars(&symbols, s.args.as_deref().unwrap_or(""))?;
                    let Shape::Scalar(e) = v else {
                        return Err("`supremum_where_negative` needs one expression".into());
                    };
                    let sup = facts::supremum_where_negative(&e, &symbols, vars)?;
                    let l = match symbols.var_named("L") {
                        Some(l) => l,
                        None => {
                            let i = symbols.add("L", SymbolKind::Other, Sign::Positive);
                            symbols.var(i)
                        }
                    };
                    let value = sup
                        .polynomial
                        .as_ref()
                        .map(|p| RatFunc::from(p.to_poly(l).primitive_integer().1))
                        .unwrap_or_else(RatFunc::zero);
                    fact = Some(Fact::Supremum(sup));
                    Node::Value(Shape::Scalar(value))
                }
                "entries" => {
                    let flat: Vec<RatFunc> = v.entries().into_iter().cloned().collect();
                    let k = index_list(s.args.as_deref().unwrap_or(""), flat.len())?;
                    Node::Value(Shape::Vector(k.iter().map(|&i| flat[i].clone()).collect()))
                }
                "minor" => match v {
                    Shape::Matrix(rows) => {
                        // A minor of a square block: rows and columns from 1 to the smaller.
                        let width = rows.first().map_or(0, Vec::len);
                        let k = index_list(s.args.as_deref().unwrap_or(""), rows.len().min(width))?;
                        let sub = Matrix::from_rows(
                            k.iter()
                                .map(|&i| k.iter().map(|&j| rows[i][j].clone()).collect())
                                .collect(),
                        );
                        Node::Value(Shape::Scalar(sub.determinant()))
                    }
                    _ => return Err("`minor` needs a matrix".into()),
                },
                "coefficient" => {
                    let args = s.args.as_deref().unwrap_or("");
                    let (x, k) = args.split_once(',').ok_or("coefficient(x, k)")?;
                    let x = var_in(&symbols, x)?;
                    let k: i32 = k
                        .trim()
                        .parse()
                        .map_err(|_| "coefficient(x, k): k is a power")?;
                    match v {
                        Shape::Scalar(e) if !e.denom().contains(x) => {
                            let c = RatFunc::from(e.numer().coefficient(x, k));
                            Node::Value(Shape::Scalar(
                                c.checked_div(&RatFunc::from(e.denom().clone()))
                                    .ok_or("zero denominator")?,
                            ))
                        }
                        _ => return Err("`coefficient` needs an expression polynomial in x".into()),
                    }
                }
                other => return Err(format!("`{other}` does not apply here")),
            },
        };
    }
    match node {
        Node::Value(value) => Ok(Selected {
            symbols,
            value,
            motions,
            note: selector.to_string(),
            fact,
            how,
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
