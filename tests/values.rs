//! What a value on the command line means, read through the library: an angle of a shape
//! coordinate may be a rational multiple of π, with its exact cosine and sine; `--params` and
//! `--given` of `omni linearize` give the linearization of the model with those values
//! substituted, the same as substituting them in the result.

use crate::common::formula;
use omni::core::algebra::RatFunc;
use omni::core::analysis::{linearize, linearize_given, shape::angle_value};
use omni::models;

fn disc() -> &'static omni::Equations {
    (models::find("rolling-disc").expect("built-in").equations)()
}

/// The f64 value of an exact constant with square roots (each √p atom its f64 value).
fn value(e: &RatFunc) -> f64 {
    e.eval_f64(&|v| match v.radicand() {
        Some(p) => f64::from(p).sqrt(),
        None => panic!("a constant has only square roots"),
    })
}

#[test]
fn an_angle_may_be_a_multiple_of_pi_with_its_exact_cosine_and_sine() {
    let eq = disc();
    let symbols = &eq.spec().symbols;
    let theta = symbols.id("theta").expect("the lean");
    for k in -30i32..=30 {
        let text = format!("{k}*pi/12");
        let v = angle_value(symbols, theta, "theta", &text).expect(&text);
        // f64 cos and sin of the rounded angle are within about |x|·ε of the exact values.
        let x = f64::from(k) * std::f64::consts::PI / 12.0;
        let (c, s) = (value(&v.cos), value(&v.sin));
        assert!(
            (c - x.cos()).abs() < 1e-14,
            "{text}: cos {c} against {}",
            x.cos()
        );
        assert!(
            (s - x.sin()).abs() < 1e-14,
            "{text}: sin {s} against {}",
            x.sin()
        );
        let one = &(&v.cos * &v.cos) + &(&v.sin * &v.sin);
        assert!(one.is_one(), "{text}: cos² + sin² = 1 exactly");
    }
    // π with a symbol: the angle-addition formula.
    let mut table = symbols.clone();
    table.add(
        "alpha",
        omni::core::algebra::SymbolKind::Other,
        omni::core::algebra::Sign::Real,
    );
    let v = angle_value(&table, theta, "theta", "alpha + pi/2").expect("alpha + pi/2");
    assert_eq!(v.cos, formula(&table, "-sin(alpha)"));
    assert_eq!(v.sin, formula(&table, "cos(alpha)"));
    // The same angle written two ways.
    let a = angle_value(symbols, theta, "theta", "2*pi").expect("2π");
    let b = angle_value(symbols, theta, "theta", "0").expect("0");
    assert_eq!(a, b);
    // Refused: not a multiple of π/12, an irrational multiple, the state.
    for bad in ["pi/5", "pi*pi", "1", "x", "w_phi"] {
        assert!(angle_value(symbols, theta, "theta", bad).is_err(), "{bad}");
    }
}

#[test]
fn linearize_with_params_and_given_is_the_linearization_with_them_substituted() {
    let eq = (models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let at = "v=w*a, omega=0";
    let general = linearize(eq, at).expect("straight motion");
    let given = linearize_given(eq, at, "a=2*m, m=3").expect("with values");
    // Substituting a = 2m, then m = 3, in the general result.
    let s = &general.symbols;
    let (a, m) = (s.var_named("a").unwrap(), s.var_named("m").unwrap());
    let subs = |e: &RatFunc| {
        e.subs(&|v| (v == a).then(|| formula(s, "2*m")))
            .and_then(|e| e.subs(&|v| (v == m).then(|| formula(s, "3"))))
            .expect("no division by zero")
    };
    assert_eq!(given.jacobian, general.jacobian.map(subs));
    assert_eq!(
        given.point,
        general.point.iter().map(subs).collect::<Vec<_>>()
    );
    assert!(given
        .jacobian
        .to_rows()
        .iter()
        .flatten()
        .all(|e| !e.contains(a) && !e.contains(m)));
    // A value that contradicts a declared sign, a state variable, π: refused.
    for bad in ["m=-1", "a=v", "m=pi", "a=2*m, m=a"] {
        assert!(linearize_given(eq, at, bad).is_err(), "{bad}");
    }
}
