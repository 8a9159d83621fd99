//! The command line's forms of a point, of a steady-motion problem and of given relations,
//! read into the analyses' typed values: `name = expression` pairs (`--at "nu1 = 0, nu2 =
//! v"`, `--unknowns`, `--given`, `--params`), angles with their multiples of π, with typed
//! errors ([`InputError`]). The analyses take what is read here ([`Point`],
//! [`SteadyProblem`]); they read no text themselves.

use crate::algebra::{Format, Printer, RatFunc, Sign, SymbolId, SymbolKind, Symbols, Var, Q};
use crate::analysis::fresh_symbol;
use crate::analysis::linearization::Point;
use crate::analysis::shape::{closed_shape, ShapeValue};
use crate::analysis::steady::{is_given_parameter, shape_unknowns, SteadyProblem};
use crate::analysis::AnalysisError;
use crate::front::{parse_str, Scope};
use crate::mechanics::Equations;
use num_integer::Integer;
use std::fmt;

/// What is wrong with a `name = value` list (a point, unknowns or given relations).
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum InputError {
    /// A part is not of the form `name = value`.
    NotAnAssignment {
        /// The part as written.
        text: String,
    },
    /// A name is given twice (instead of "the last one wins").
    Repeated {
        /// The name.
        name: String,
    },
    /// A value reads as a floating-point special (`NaN`, `inf`), which exact arithmetic has not.
    NotANumber {
        /// The identifier.
        name: String,
    },
    /// A value names π where an exact value is needed (π is not rational, nor a square root);
    /// only a shape coordinate's angle may be a rational multiple of π.
    Pi {
        /// The name whose value it is.
        name: String,
    },
    /// The name is not a pseudovelocity of the model.
    NotAPseudovelocity {
        /// The name.
        name: String,
    },
    /// The name is not a parameter or an input of the model.
    NotAParameter {
        /// The name.
        name: String,
    },
    /// A pseudovelocity has no value in the point.
    Missing {
        /// The pseudovelocity.
        name: String,
    },
    /// The value of `name` does not parse.
    Expression {
        /// The name whose value it is.
        name: String,
        /// The parser's message.
        message: String,
    },
    /// A given relation involves more than parameters and inputs.
    NotParametersOnly {
        /// The given symbol.
        name: String,
        /// Its value as written.
        value: String,
    },
    /// Substituting a value divides by zero.
    DividesByZero {
        /// Where: the point, F, or a relation as written.
        what: String,
    },
    /// A given value contradicts the declared sign of its symbol.
    ContradictsSign {
        /// The given symbol.
        name: String,
        /// Its value as written.
        value: String,
        /// Its declared sign.
        sign: Sign,
    },
    /// A given symbol appears on both sides, or in two relations.
    Circular {
        /// The given symbol.
        name: String,
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::NotAnAssignment { text } => write!(f, "`{text}` is not `name = value`"),
            InputError::Repeated { name } => write!(f, "`{name}` is given twice"),
            InputError::NotANumber { name } => write!(
                f,
                "`{name}` is not a value omni can use: values are exact (integers, decimals, \
                 fractions, sqrt(n)) or symbols"
            ),
            InputError::Pi { name } => write!(
                f,
                "`{name}`: π is not an exact value of omni (values are rationals, square roots \
                 and symbols); only the angle of a shape coordinate may be a rational multiple \
                 of pi with an exact sine and cosine (pi/2, 2*pi/3, pi/4, pi/6, pi/12, …)"
            ),
            InputError::NotAPseudovelocity { name } => {
                write!(f, "`{name}` is not a pseudovelocity")
            }
            InputError::NotAParameter { name } => {
                write!(f, "`{name}` is not a parameter or an input of the model")
            }
            InputError::Missing { name } => write!(f, "no value for `{name}`"),
            InputError::Expression { name, message } => write!(f, "`{name}`: {message}"),
            InputError::NotParametersOnly { name, value } => {
                write!(
                    f,
                    "`{name} = {value}` must relate parameters and inputs only"
                )
            }
            InputError::DividesByZero { what } => write!(f, "{what} divides by zero"),
            InputError::ContradictsSign { name, value, sign } => write!(
                f,
                "`{name} = {value}` contradicts the declared sign of `{name}` ({})",
                match sign {
                    Sign::Positive => "positive",
                    Sign::NonZero => "nonzero",
                    Sign::Real => "real",
                }
            ),
            InputError::Circular { name } => write!(f, "`{name}` appears on both sides or twice"),
        }
    }
}

impl std::error::Error for InputError {}

/// Parses `a = expr, b = expr` into (name, expression text) pairs; a name given twice is an
/// error (not "the last one wins").
pub(crate) fn pairs(text: &str) -> Result<Vec<(String, String)>, InputError> {
    let mut out: Vec<(String, String)> = Vec::new();
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        let (l, r) = part
            .split_once('=')
            .ok_or_else(|| InputError::NotAnAssignment {
                text: part.trim().to_string(),
            })?;
        let name = l.trim().to_string();
        if out.iter().any(|(n, _)| *n == name) {
            return Err(InputError::Repeated { name });
        }
        out.push((name, r.trim().to_string()));
    }
    Ok(out)
}

/// Names that read as floating-point values but are not numbers of the exact language.
const NOT_NUMBERS: [&str; 6] = ["NaN", "nan", "inf", "Inf", "infinity", "Infinity"];

/// The names that mean π on the command line, unless the model declares a symbol of that name.
pub const PI_NAMES: [&str; 4] = ["pi", "Pi", "PI", "π"];

/// Whether `id` means π in a table: one of [`PI_NAMES`] that is not a symbol of the table.
pub fn is_pi(id: &str, symbols: &Symbols) -> bool {
    PI_NAMES.contains(&id) && symbols.id(id).is_none()
}

/// A copy of `symbols` with each name of π ([`PI_NAMES`]) that the model does not use declared
/// as a real symbol, and their variables: a value with π is read over it and its multiple of π
/// taken apart by [`pi_multiple`].
pub fn with_pi(symbols: &Symbols) -> (Symbols, Vec<Var>) {
    let mut table = symbols.clone();
    let pis = PI_NAMES
        .iter()
        .filter(|n| is_pi(n, symbols))
        .map(|n| {
            let i = table.add(n, SymbolKind::Other, Sign::Real);
            table.var(i)
        })
        .collect();
    (table, pis)
}

/// `e` as rest + r·π, the symbols of π `pis` ([`with_pi`]): (rest, r), or `None` when π's
/// coefficient is not a rational number (π², α·π).
pub fn pi_multiple(e: &RatFunc, pis: &[Var]) -> Option<(RatFunc, Q)> {
    let mut rest = e.clone();
    let mut multiple = Q::int(0);
    for &p in pis {
        let r = e.diff_var(p).as_constant()?;
        rest = &rest - &(&RatFunc::from(r.clone()) * &RatFunc::var(p));
        multiple = &multiple + &r;
    }
    Some((rest, multiple))
}

/// Refuses a value of `name` that names π (see [`InputError::Pi`]), before it could be read as
/// a new symbol.
pub fn refuse_pi(name: &str, text: &str, symbols: &Symbols) -> Result<(), InputError> {
    match identifiers(text).iter().any(|id| is_pi(id, symbols)) {
        true => Err(InputError::Pi { name: name.into() }),
        false => Ok(()),
    }
}

/// Parses the value of `name` in the symbols of `symbols` (which holds its new symbols),
/// refusing π and the state: a value is written in parameters, inputs and new symbols, and a
/// state variable only when it is left free at the point (`free`: `omega = omega` keeps ω a
/// symbol, which then means ω's value there). `--at "v = omega, omega = 0"` would otherwise
/// give ω two meanings, a number and a symbol.
pub(crate) fn parse_value(
    name: &str,
    text: &str,
    symbols: &Symbols,
    free: &[SymbolId],
) -> Result<RatFunc, InputError> {
    refuse_pi(name, text, symbols)?;
    parse_value_allowing_pi(name, text, symbols, free)
}

/// [`parse_value`] without the refusal of π: for an angle, whose reader declares `pi` as a
/// symbol of its own table and takes its multiple apart.
pub(crate) fn parse_value_allowing_pi(
    name: &str,
    text: &str,
    symbols: &Symbols,
    free: &[SymbolId],
) -> Result<RatFunc, InputError> {
    let error = |message: String| InputError::Expression {
        name: name.into(),
        message,
    };
    let e = parse_str(text, &Scope::everything(symbols)).map_err(|e| error(e.to_string()))?;
    let state = e.symbol_ids().into_iter().find(|&i| {
        let kind = symbols.get(i).kind;
        let value = matches!(
            kind,
            SymbolKind::Parameter | SymbolKind::Input | SymbolKind::Other
        );
        !value && !free.contains(&i)
    });
    match state {
        None => Ok(e),
        Some(i) => {
            let s = symbols.get(i);
            let free = match s.kind {
                SymbolKind::Pseudovelocity | SymbolKind::Coordinate => {
                    format!(
                        ", or in `{}` when it is left free: `{} = {}`",
                        s.name, s.name, s.name
                    )
                }
                _ => String::new(),
            };
            Err(error(format!(
                "`{}` is {} and cannot appear in a value on the command line (values are \
                 written in parameters, inputs and new symbols{free})",
                s.name,
                crate::front::kind_name(s.kind),
            )))
        }
    }
}

/// The identifiers of a command-line expression that would become new symbols; `NaN` and
/// `inf` are refused rather than read as symbols, and so is π (see [`InputError::Pi`]).
pub(crate) fn new_identifiers(text: &str, symbols: &Symbols) -> Result<Vec<String>, InputError> {
    let mut out = Vec::new();
    for id in identifiers(text) {
        if NOT_NUMBERS.contains(&id.as_str()) {
            return Err(InputError::NotANumber { name: id });
        }
        if is_pi(&id, symbols) {
            return Err(InputError::Pi { name: id });
        }
        if symbols.id(&id).is_none()
            && !crate::mechanics::spec::RESERVED_NAMES.contains(&id.as_str())
            && !out.contains(&id)
        {
            out.push(id);
        }
    }
    Ok(out)
}

/// [`new_identifiers`] of an angle, where `pi` is π (not a new symbol, not refused).
pub(crate) fn new_angle_identifiers(
    text: &str,
    symbols: &Symbols,
) -> Result<Vec<String>, InputError> {
    new_identifiers(text, &with_pi(symbols).0)
}

/// The identifiers of a text, in order (a digit does not start one).
pub(crate) fn identifiers(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for ch in text.chars().chain(std::iter::once(' ')) {
        if ch.is_alphanumeric() || ch == '_' {
            cur.push(ch);
        } else {
            if cur
                .chars()
                .next()
                .map(|c| c.is_alphabetic() || c == '_')
                .unwrap_or(false)
            {
                out.push(cur.clone());
            }
            cur.clear();
        }
    }
    out
}

/// Reads relations `name = value` for parameters or inputs (`"u3 = -rho*u1, lambda = 1/10"`),
/// in order: each a symbol for which `is_param` holds, given in terms of such symbols and
/// numbers, earlier relations holding in later ones and later in earlier, never circular,
/// never against the declared sign of its symbol.
pub(crate) fn given_relations(
    text: &str,
    symbols: &Symbols,
    is_param: &dyn Fn(Var) -> bool,
) -> Result<Vec<(Var, RatFunc)>, InputError> {
    let mut given: Vec<(Var, RatFunc)> = Vec::new();
    for (name, value) in pairs(text)? {
        let v = symbols
            .var_named(&name)
            .filter(|&v| is_param(v))
            .ok_or_else(|| InputError::NotAParameter { name: name.clone() })?;
        refuse_pi(&name, &value, symbols)?;
        let e =
            parse_str(&value, &Scope::everything(symbols)).map_err(|e| InputError::Expression {
                name: name.clone(),
                message: e.to_string(),
            })?;
        if e.contains_where(|x| !is_param(x)) {
            return Err(InputError::NotParametersOnly { name, value });
        }
        let zero_div = || InputError::DividesByZero {
            what: format!("`{name} = {value}`"),
        };
        // Read in order: earlier relations hold in this one, and this one in the earlier.
        let e = e
            .subs(&|x| crate::analysis::linearization::given_value(&given, x))
            .ok_or_else(zero_div)?;
        let declared = symbols.get_var(v).sign;
        let wrong = match declared {
            Sign::Positive => crate::algebra::sign::provably_nonpositive(&e, symbols),
            Sign::NonZero => e.is_zero(),
            Sign::Real => false,
        };
        if wrong {
            return Err(InputError::ContradictsSign {
                name,
                value,
                sign: declared,
            });
        }
        if e.contains(v) || given.iter().any(|(g, _)| *g == v) {
            return Err(InputError::Circular { name });
        }
        for g in given.iter_mut() {
            g.1 =
                g.1.subs(&|x| (x == v).then(|| e.clone()))
                    .ok_or_else(zero_div)?;
        }
        given.push((v, e));
    }
    Ok(given)
}

/// The cosine and sine of an angle written as text (`0`, `p`, `2*p - q`, `pi/2`,
/// `alpha + 2*pi/3`), over `symbols`: an integer combination of parameters and new symbols
/// plus a rational multiple rπ of π, where `pi` (or `π`) is π unless the model declares a
/// symbol of that name. The multiple's cosine and sine are exact when 12r is an integer (the
/// angles kπ/12, in √2, √3 and √6), and refused otherwise; the state (a coordinate, a
/// pseudovelocity) is refused, as in every value.
pub fn angle_value(
    symbols: &Symbols,
    coordinate: SymbolId,
    name: &str,
    text: &str,
) -> Result<ShapeValue, InputError> {
    let error = |message: String| InputError::Expression {
        name: name.to_string(),
        message,
    };
    let (table, pis) = with_pi(symbols);
    // `theta = theta` keeps the angle free: its own symbol may stand for it.
    let free: Vec<SymbolId> = (text.trim() == name)
        .then_some(coordinate)
        .into_iter()
        .collect();
    let angle = parse_value_allowing_pi(name, text, &table, &free)?;
    let (rest, multiple) = pi_multiple(&angle, &pis)
        .ok_or_else(|| error("the multiple of pi in an angle must be a rational number".into()))?;
    let (c0, s0) = cos_sin_of_pi_multiple(&multiple).ok_or_else(|| {
        error(format!(
            "the angle {multiple}·π has no exact cosine and sine in omni's numbers (the \
             multiples of π/12 have: pi/2, pi/3, pi/4, pi/6, pi/12, …)"
        ))
    })?;
    let (c, s) = if rest.is_zero() {
        (RatFunc::one(), RatFunc::zero())
    } else {
        let rest = Printer::new(symbols).print(&rest, Format::Ascii);
        let read = |f: &str| parse_value_allowing_pi(name, &format!("{f}({rest})"), symbols, &free);
        (read("cos")?, read("sin")?)
    };
    Ok(ShapeValue {
        coordinate,
        cos: &(&c * &c0) - &(&s * &s0),
        sin: &(&s * &c0) + &(&c * &s0),
    })
}

/// The exact cosine and sine of rπ when 12r is an integer: cos and sin of kπ/12 for k in
/// 0..=6 from the half- and third-angle values, the other quadrants by symmetry.
fn cos_sin_of_pi_multiple(r: &Q) -> Option<(RatFunc, RatFunc)> {
    let twelve = r * &Q::int(12);
    if !twelve.is_integer() {
        return None;
    }
    let k = twelve.numer().mod_floor(&24.into());
    let k: usize = k.try_into().ok()?;
    const FIRST_QUADRANT: [(&str, &str); 7] = [
        ("1", "0"),
        ("(sqrt(6) + sqrt(2))/4", "(sqrt(6) - sqrt(2))/4"),
        ("sqrt(3)/2", "1/2"),
        ("sqrt(2)/2", "sqrt(2)/2"),
        ("1/2", "sqrt(3)/2"),
        ("(sqrt(6) - sqrt(2))/4", "(sqrt(6) + sqrt(2))/4"),
        ("0", "1"),
    ];
    let table = Symbols::new();
    let read = |t: &str| parse_str(t, &Scope::everything(&table)).ok();
    let at = |j: usize| Some((read(FIRST_QUADRANT[j].0)?, read(FIRST_QUADRANT[j].1)?));
    Some(match k {
        0..=6 => at(k)?,
        7..=12 => {
            let (c, s) = at(12 - k)?;
            (-&c, s)
        }
        13..=18 => {
            let (c, s) = at(k - 12)?;
            (-&c, -&s)
        }
        _ => {
            let (c, s) = at(24 - k)?;
            (c, -&s)
        }
    })
}

/// Reads the command line's form of a steady-motion problem (`--unknowns`, `--given`; see
/// [`crate::analysis::steady::steady`]) into the typed problem, with every refusal of the
/// text: a name that is not a pseudovelocity or a shape coordinate, π, `NaN`, the state in a
/// value, a name given twice, a relation that is not among parameters and inputs.
pub fn read_steady(
    eq: &Equations,
    unknowns: &str,
    given: &str,
) -> Result<SteadyProblem, AnalysisError> {
    let spec = &eq.spec;
    let shape_coordinates = closed_shape(eq)?;
    let is_param = |v: Var| is_given_parameter(spec, v);
    let mut symbols = spec.symbols.clone();
    let written = pairs(unknowns).map_err(AnalysisError::Point)?;
    let mut unknown_vars: Vec<Var> = Vec::new();
    let mut fixed_shape: Vec<Option<ShapeValue>> = vec![None; shape_coordinates.len()];
    let point = if written.is_empty() {
        unknown_vars = (0..spec.m()).map(|a| spec.nu(a)).collect();
        (0..spec.m()).map(|a| RatFunc::var(spec.nu(a))).collect()
    } else {
        let mut read = Written {
            symbols: &mut symbols,
            unknowns: &mut unknown_vars,
            fixed_shape: &mut fixed_shape,
        };
        read.pseudovelocities(spec, &shape_coordinates, &written)?
    };
    // A shape angle not fixed is two unknowns, its cosine and sine, on the unit circle.
    let shape = shape_unknowns(
        spec,
        &shape_coordinates,
        fixed_shape,
        &mut symbols,
        &mut unknown_vars,
    );
    let mu_index = fresh_symbol(&mut symbols, "mu", Sign::Real);
    let mu = symbols.var(mu_index);
    let given = given_relations(given, &symbols, &is_param).map_err(AnalysisError::Given)?;
    Ok(SteadyProblem {
        symbols,
        point,
        unknowns: unknown_vars,
        shape,
        mu,
        given,
    })
}

/// A shape coordinate fixed among the steady motions' unknowns: at an angle in the model's
/// symbols (`psi = 0`), never in new ones (leaving it out solves for it).
fn fixed_angle(
    symbols: &Symbols,
    c: SymbolId,
    name: &str,
    value: &str,
) -> Result<ShapeValue, AnalysisError> {
    let fresh = |id: &String| {
        symbols.id(id).is_none()
            && !crate::mechanics::spec::RESERVED_NAMES.contains(&id.as_str())
            && !is_pi(id, symbols)
    };
    if identifiers(value).iter().any(fresh) {
        return Err(AnalysisError::Point(InputError::Expression {
            name: name.to_string(),
            message: "a shape coordinate among the unknowns is fixed at an angle in the \
                      model's symbols (psi = 0); leave it out to solve for it"
                .into(),
        }));
    }
    angle_value(symbols, c, name, value).map_err(AnalysisError::Point)
}

/// Which of the shape coordinates (indices into the coordinates) is named `name`.
fn shape_named(
    spec: &crate::mechanics::ModelSpec,
    shape_coordinates: &[usize],
    name: &str,
) -> Option<usize> {
    shape_coordinates
        .iter()
        .position(|&i| spec.symbols.get(spec.coordinates[i]).name == name)
}

/// The index of the pseudovelocity named `name`, or the point's error that there is none.
fn pseudovelocity_named(
    spec: &crate::mechanics::ModelSpec,
    name: &str,
) -> Result<usize, AnalysisError> {
    spec.pseudovelocities
        .iter()
        .position(|&i| spec.symbols.get(i).name == name)
        .ok_or_else(|| AnalysisError::Point(InputError::NotAPseudovelocity { name: name.into() }))
}

/// Reads the command line's form of a point (`--at`, with `--params` as given relations; see
/// [`crate::analysis::linearize_given`]) into the typed point, with every refusal of the text:
/// a name that is not a pseudovelocity or a shape coordinate, a value missing, π outside an
/// angle, `NaN`, the state in a value, a name given twice, a relation that is not among
/// parameters and inputs.
pub fn read_point(eq: &Equations, at: &str, given: &str) -> Result<Point, AnalysisError> {
    let spec = &eq.spec;
    let shape_coordinates = closed_shape(eq)?;
    let mut symbols = spec.symbols.clone();
    let pairs = pairs(at).map_err(AnalysisError::Point)?;
    let is_shape = |name: &str| shape_named(spec, &shape_coordinates, name);
    // The new symbols of the values (in an angle, `pi` is π).
    for (name, value) in &pairs {
        let ids = match is_shape(name) {
            Some(_) => new_angle_identifiers(value, &symbols),
            None => {
                refuse_pi(name, value, &symbols).map_err(AnalysisError::Point)?;
                new_identifiers(value, &symbols)
            }
        };
        for id in ids.map_err(AnalysisError::Point)? {
            symbols.add(&id, SymbolKind::Other, Sign::Real);
        }
    }
    // The state variables left free at the point (`v = v`): their symbols mean their values.
    let free: Vec<SymbolId> = pairs
        .iter()
        .filter(|(name, value)| name == value)
        .filter_map(|(name, _)| spec.symbols.id(name))
        .collect();
    let given = given_relations(given, &symbols, &|v| spec.is_parameter_var(v))
        .map_err(AnalysisError::Given)?;
    let mu_index = fresh_symbol(&mut symbols, "mu", Sign::Real);
    let mu = symbols.var(mu_index);
    let mut point: Vec<Option<RatFunc>> = vec![None; spec.m()];
    let mut shape_values: Vec<Option<ShapeValue>> = vec![None; shape_coordinates.len()];
    for (name, value) in &pairs {
        if let Some(s) = is_shape(name) {
            let c = spec.coordinates[shape_coordinates[s]];
            let v = angle_value(&symbols, c, name, value).map_err(AnalysisError::Point)?;
            shape_values[s] = Some(v);
            continue;
        }
        let k = pseudovelocity_named(spec, name)?;
        let v = parse_value(name, value, &symbols, &free).map_err(AnalysisError::Point)?;
        point[k] = Some(v);
    }
    let missing = |id: SymbolId| {
        AnalysisError::Point(InputError::Missing {
            name: spec.symbols.get(id).name.clone(),
        })
    };
    let velocities: Vec<RatFunc> = point
        .into_iter()
        .enumerate()
        .map(|(k, p)| p.ok_or_else(|| missing(spec.pseudovelocities[k])))
        .collect::<Result<_, _>>()?;
    let shape: Vec<ShapeValue> = shape_values
        .into_iter()
        .enumerate()
        .map(|(s, v)| v.ok_or_else(|| missing(spec.coordinates[shape_coordinates[s]])))
        .collect::<Result<_, _>>()?;
    Ok(Point {
        symbols,
        mu,
        velocities,
        shape,
        given,
    })
}

/// What the written unknowns of a steady-motion problem add: new symbols (each an unknown) and
/// the fixed shape angles.
struct Written<'a> {
    symbols: &'a mut Symbols,
    unknowns: &'a mut Vec<Var>,
    fixed_shape: &'a mut Vec<Option<ShapeValue>>,
}

impl Written<'_> {
    /// ν in the written unknowns (`nu3 = Lambda*omega`); a pseudovelocity not written, or
    /// written as itself, stays an unknown of its own.
    fn pseudovelocities(
        &mut self,
        spec: &crate::mechanics::ModelSpec,
        shape_coordinates: &[usize],
        written: &[(String, String)],
    ) -> Result<Vec<RatFunc>, AnalysisError> {
        let m = spec.m();
        let mut point: Vec<RatFunc> = (0..m).map(|a| RatFunc::var(spec.nu(a))).collect();
        let mut seen = vec![false; m];
        // The pseudovelocities that stay unknowns of their own (not written, or written as
        // themselves): their symbols may appear in the others' values.
        let free: Vec<SymbolId> = spec
            .pseudovelocities
            .iter()
            .copied()
            .filter(|&i| {
                let n = &spec.symbols.get(i).name;
                written.iter().all(|(w, v)| w != n || v == n)
            })
            .collect();
        for (name, value) in written {
            if let Some(s) = shape_named(spec, shape_coordinates, name) {
                let c = spec.coordinates[shape_coordinates[s]];
                self.fixed_shape[s] = Some(fixed_angle(self.symbols, c, name, value)?);
                continue;
            }
            let k = pseudovelocity_named(spec, name)?;
            if value == name {
                continue; // written as itself: an unknown of its own, as if not written
            }
            seen[k] = true;
            refuse_pi(name, value, self.symbols).map_err(AnalysisError::Point)?;
            for id in new_identifiers(value, self.symbols).map_err(AnalysisError::Point)? {
                let i = self.symbols.add(&id, SymbolKind::Other, Sign::Real);
                self.unknowns.push(self.symbols.var(i));
            }
            point[k] =
                parse_value(name, value, self.symbols, &free).map_err(AnalysisError::Point)?;
        }
        // Pseudovelocities not written stay unknowns of their own.
        for (k, s) in seen.iter().enumerate() {
            if !s {
                self.unknowns.push(spec.nu(k));
            }
        }
        Ok(point)
    }
}
