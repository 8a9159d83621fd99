//! Reading the command-line forms of a point, of written unknowns and of given relations:
//! `name = expression` pairs, with typed errors.

use crate::algebra::{RatFunc, Sign, SymbolId, SymbolKind, Symbols, Var};
use crate::front::{parse_str, Scope};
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
pub fn pi_multiple(e: &RatFunc, pis: &[Var]) -> Option<(RatFunc, crate::algebra::Q)> {
    let mut rest = e.clone();
    let mut multiple = crate::algebra::Q::int(0);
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
        let e = e.subs(&|x| given_value(&given, x)).ok_or_else(zero_div)?;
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

/// The value a symbol's variable (or its sine, cosine) takes under given relations.
pub(crate) fn given_value(given: &[(Var, RatFunc)], v: Var) -> Option<RatFunc> {
    given
        .iter()
        .find(|(g, _)| g.same_symbol(v))
        .map(|(_, e)| e.clone())
}
