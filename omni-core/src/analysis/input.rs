//! Reading the command-line forms of a point, of written unknowns and of given relations:
//! `name = expression` pairs, with typed errors.

use crate::algebra::{Sign, Symbols};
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
    /// A written unknown involves the state (it must use new symbols and parameters).
    StateInUnknown {
        /// The pseudovelocity.
        name: String,
        /// Its value as written.
        value: String,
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
            InputError::NotAPseudovelocity { name } => {
                write!(f, "`{name}` is not a pseudovelocity")
            }
            InputError::NotAParameter { name } => {
                write!(f, "`{name}` is not a parameter or an input of the model")
            }
            InputError::Missing { name } => write!(f, "no value for `{name}`"),
            InputError::Expression { name, message } => write!(f, "`{name}`: {message}"),
            InputError::StateInUnknown { name, value } => write!(
                f,
                "`{name} = {value}`: write the pseudovelocities in new symbols and parameters"
            ),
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

/// The identifiers of a command-line expression that would become new symbols; `NaN` and
/// `inf` are refused rather than read as symbols.
pub(crate) fn new_identifiers(text: &str, symbols: &Symbols) -> Result<Vec<String>, InputError> {
    let mut out = Vec::new();
    for id in identifiers(text) {
        if NOT_NUMBERS.contains(&id.as_str()) {
            return Err(InputError::NotANumber { name: id });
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
