//! An algebra oracle for differential testing (issue 8): reads one JSON query per line on stdin
//! and writes one JSON answer per line on stdout, so that an outside system (SymPy, in
//! `scripts/differential_sympy.py`) can check omni's exact algebra. Not part of the test command.
//!
//! A query:
//!
//! ```json
//! {"op": "mul", "symbols": [{"name": "x", "kind": "parameter", "sign": "real"},
//!                           {"name": "th", "kind": "coordinate"}],
//!  "args": ["x*sin(th) + 1", "x - cos(th)"], "var": "x"}
//! ```
//!
//! Operations, on arguments in omni's ASCII form:
//! - `normal`: the canonical form of one rational function;
//! - `mul`: the product of two rational functions;
//! - `gcd`: [`gcd`] of two polynomials (free ring, atoms as indeterminates, normalized to
//!   coprime integer coefficients and a positive leading coefficient);
//! - `diff`: ∂/∂var of one rational function (`RatFunc::diff_symbol`: the symbol and its
//!   sin/cos atoms);
//! - `resultant`: Res_var(f, g), the determinant of the Sylvester matrix with f's rows first;
//! - `charpoly`: det(var·I − M) of the square matrix whose entries, row by row, are the
//!   arguments (`Matrix::charpoly`, Berkowitz).
//!
//! An answer: `{"ok": true, "result": "...", "numer": "...", "denom": "...", "args": [normal
//! forms of the arguments], "micros": 12}` or `{"ok": false, "error": "..."}`. `micros` times the operation alone, not
//! the parsing or printing.

use omni::core::algebra::{
    gcd, parse_str, Format, Matrix, Printer, RatFunc, Scope, Sign, SymbolId, SymbolKind, Symbols,
};
use omni_core::algebra::univariate::resultant;
use serde_json::{json, Value};
use std::io::{BufRead, Write};
use std::time::Instant;

fn symbols_of(query: &Value) -> Result<Symbols, String> {
    let mut symbols = Symbols::new();
    let list = query["symbols"]
        .as_array()
        .ok_or("`symbols` must be an array")?;
    for s in list {
        let name = s["name"].as_str().ok_or("a symbol needs a `name`")?;
        let kind = match s["kind"].as_str().unwrap_or("parameter") {
            "parameter" => SymbolKind::Parameter,
            "coordinate" => SymbolKind::Coordinate,
            "other" => SymbolKind::Other,
            k => return Err(format!("unknown symbol kind `{k}`")),
        };
        let sign = match s["sign"].as_str().unwrap_or("real") {
            "real" => Sign::Real,
            "nonzero" => Sign::NonZero,
            "positive" => Sign::Positive,
            k => return Err(format!("unknown sign `{k}`")),
        };
        if symbols.id(name).is_some() {
            return Err(format!("symbol `{name}` declared twice"));
        }
        symbols.add(name, kind, sign);
    }
    Ok(symbols)
}

fn answer(query: &Value) -> Result<Value, String> {
    let symbols = symbols_of(query)?;
    let scope = Scope::everything(&symbols);
    let args: Vec<RatFunc> = query["args"]
        .as_array()
        .ok_or("`args` must be an array")?
        .iter()
        .map(|a| {
            let text = a.as_str().ok_or("arguments are strings")?;
            parse_str(text, &scope).map_err(|e| format!("parse error in `{text}`: {e}"))
        })
        .collect::<Result<_, String>>()?;
    let var = || -> Result<SymbolId, String> {
        let name = query["var"].as_str().ok_or("this operation needs `var`")?;
        symbols
            .id(name)
            .ok_or_else(|| format!("unknown variable `{name}`"))
    };
    let arity = |n: usize| -> Result<(), String> {
        if args.len() == n {
            Ok(())
        } else {
            Err(format!("{n} arguments expected, {} given", args.len()))
        }
    };
    let op = query["op"].as_str().ok_or("`op` must be a string")?;
    let start = Instant::now();
    let result = match op {
        "normal" => {
            arity(1)?;
            args[0].clone()
        }
        "mul" => {
            arity(2)?;
            &args[0] * &args[1]
        }
        "gcd" => {
            arity(2)?;
            let (a, b) = (polynomial(&args[0])?, polynomial(&args[1])?);
            RatFunc::from(gcd(a, b))
        }
        "diff" => {
            arity(1)?;
            args[0].diff_symbol(var()?)
        }
        "resultant" => {
            arity(2)?;
            let x = symbols.var(var()?);
            let (f, g) = (polynomial(&args[0])?, polynomial(&args[1])?);
            resultant(f, g, x).ok_or("resultant undefined (a zero operand or negative powers)")?
        }
        "charpoly" => {
            let n = (args.len() as f64).sqrt().round() as usize;
            if n * n != args.len() || n == 0 {
                return Err(format!(
                    "{} entries do not make a square matrix",
                    args.len()
                ));
            }
            let m = Matrix::from_fn(n, n, |i, j| args[i * n + j].clone());
            m.charpoly(symbols.var(var()?))
        }
        _ => return Err(format!("unknown operation `{op}`")),
    };
    let micros = start.elapsed().as_micros() as u64;
    let printer = Printer::new(&symbols);
    Ok(json!({
        "ok": true,
        "result": printer.print(&result, Format::Ascii),
        "numer": printer.print(&RatFunc::from(result.numer().clone()), Format::Ascii),
        "denom": printer.print(&RatFunc::from(result.denom().clone()), Format::Ascii),
        "args": args.iter().map(|a| printer.print(a, Format::Ascii)).collect::<Vec<_>>(),
        "micros": micros,
    }))
}

/// The polynomial of a rational function with denominator 1 and no negative exponent.
fn polynomial(r: &RatFunc) -> Result<&omni::core::algebra::Poly, String> {
    r.as_poly()
        .filter(|p| p.is_polynomial())
        .ok_or_else(|| "a polynomial argument (no denominator, no negative power) expected".into())
}

fn main() {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for line in stdin.lock().lines() {
        let line = match line {
            Ok(l) => l,
            Err(e) => {
                eprintln!("algebra_oracle: reading stdin: {e}");
                std::process::exit(2);
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        // A panic inside the algebra is an answer too (and a finding), not the end of the run.
        let reply = match serde_json::from_str::<Value>(&line) {
            Err(e) => json!({"ok": false, "error": format!("invalid JSON: {e}")}),
            Ok(query) => match std::panic::catch_unwind(|| answer(&query)) {
                Ok(Ok(v)) => v,
                Ok(Err(e)) => json!({"ok": false, "error": e}),
                Err(p) => {
                    let msg = p
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    json!({"ok": false, "error": format!("panic: {msg}"), "panic": true})
                }
            },
        };
        if writeln!(out, "{reply}").and_then(|_| out.flush()).is_err() {
            return;
        }
    }
}
