//! What a value on the command line means, read through the library: an angle of a shape
//! coordinate may be a rational multiple of π, with its exact cosine and sine; `--params` and
//! `--given` of `omni linearize` give the linearization of the model with those values
//! substituted, the same as substituting them in the result.

use crate::common::formula;
use omni::core::algebra::RatFunc;
use omni::core::analysis::{linearize, linearize_given};
use omni::core::point::angle_value;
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

/// The typed point the command line's text is read into gives the linearization the text
/// gives (two paths: `linearize_given`, and `read_point` then `linearize_at`), and a point
/// built by hand with the same values does too.
#[test]
fn a_typed_point_linearizes_as_its_text_does() {
    use omni::core::analysis::{linearize_at, Point};
    use omni::core::point::read_point;
    let eq = (models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let (at, given) = ("v=w*a, omega=0", "a=2*m, m=3");
    let text = linearize_given(eq, at, given).expect("with values");
    let read = read_point(eq, at, given).expect("reads");
    assert_eq!(linearize_at(eq, read.clone()).expect("typed"), text);
    // By hand: the model's table, a new symbol w, μ, ν = (w·a, 0), a = 2m and m = 3.
    let mut symbols = eq.spec().symbols.clone();
    let w = symbols.add(
        "w",
        omni::core::algebra::SymbolKind::Other,
        omni::core::algebra::Sign::Real,
    );
    let mu = symbols.add(
        "mu",
        omni::core::algebra::SymbolKind::Other,
        omni::core::algebra::Sign::Real,
    );
    let (a, m) = (
        symbols.var_named("a").unwrap(),
        symbols.var_named("m").unwrap(),
    );
    let point = Point {
        velocities: vec![formula(&symbols, "w*a"), RatFunc::zero()],
        mu: symbols.var(mu),
        shape: Vec::new(),
        given: vec![(a, formula(&symbols, "6")), (m, formula(&symbols, "3"))],
        symbols,
    };
    assert_eq!(point.symbols.var(w), read.symbols.var_named("w").unwrap());
    assert_eq!(linearize_at(eq, point).expect("by hand"), text);
}

/// What a typed point can hold that would make the linearization wrong is refused, as the
/// text's reader refuses it: a relation for the state, a value in the state, a circular
/// relation, a value against a declared sign, a point of the wrong length, μ one of the
/// model's symbols or in a value.
#[test]
fn a_typed_point_that_would_make_the_answer_wrong_is_refused() {
    use omni::core::analysis::{linearize_at, AnalysisError, Point};
    use omni::core::point::read_point;
    let eq = (models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let base = read_point(eq, "v=w*a, omega=0", "").expect("reads");
    let s = base.symbols.clone();
    let var = |n: &str| s.var_named(n).unwrap();
    let f = |t: &str| formula(&s, t);
    let with = |edit: &dyn Fn(&mut Point)| {
        let mut p = base.clone();
        edit(&mut p);
        linearize_at(eq, p)
    };
    let given = |g: &[(&'static str, &'static str)]| {
        let g: Vec<_> = g.iter().map(|(v, e)| (var(v), f(e))).collect();
        move |p: &mut Point| p.given = g.clone()
    };
    let refused: Vec<(&str, Result<_, AnalysisError>)> = vec![
        ("a relation for the state", with(&given(&[("omega", "1")]))),
        ("a value in the state", with(&given(&[("a", "v")]))),
        ("a circular relation", with(&given(&[("a", "2*a")]))),
        (
            "two relations in each other",
            with(&given(&[("a", "m"), ("m", "a")])),
        ),
        ("a positive mass set negative", with(&given(&[("m", "-1")]))),
        ("too few values", with(&|p| p.velocities.truncate(1))),
        ("μ a parameter", with(&|p| p.mu = var("m"))),
        (
            "μ in a value",
            with(&|p| p.velocities[1] = RatFunc::var(p.mu)),
        ),
        (
            "a value in a pseudovelocity with a value of its own",
            with(&|p| p.velocities[0] = f("omega")),
        ),
        (
            "a value in a coordinate",
            with(&|p| p.velocities[0] = f("cos(theta)")),
        ),
    ];
    for (what, r) in refused {
        assert!(r.is_err(), "{what}: {r:?}");
    }
    assert!(with(&given(&[("a", "2*m")])).is_ok(), "a valid relation");
    // v left free (its value itself, `--at "v = v, omega = 0"`) is a value of the point.
    let free = with(&|p| p.velocities[0] = f("v"));
    assert!(free.is_ok(), "{free:?}");
}

/// Relations read in order are substituted in one another, and the sign of each is checked
/// on its final value: `m = a, a = -1` sets the positive mass m to −1 and is refused (it was
/// once read as m = −1 and gave a linearization with a negative mass, with exit 0).
#[test]
fn a_relation_whose_final_value_contradicts_a_sign_is_refused() {
    let eq = (models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let at = "v=w*a, omega=0";
    for given in ["m = a, a = -1", "a = -1, m = a"] {
        let e = linearize_given(eq, at, given).expect_err(given);
        assert!(
            e.to_string()
                .contains("contradicts the declared sign of `m`"),
            "{given}: {e}"
        );
    }
    let e = omni::core::analysis::steady::steady(eq, "", "m = a, a = -1").expect_err("steady");
    assert!(
        e.to_string()
            .contains("contradicts the declared sign of `m`"),
        "{e}"
    );
}

/// A steady-motion problem read from its text and solved as a typed value is solved as the
/// text is; what a typed problem can hold that would make the answer wrong is refused.
#[test]
fn a_typed_steady_problem_is_solved_as_its_text_and_checked_as_its_text() {
    use omni::core::analysis::shape::ShapeValue;
    use omni::core::analysis::steady::{steady, steady_motions, ShapeUnknown, SteadyProblem};
    use omni::core::point::read_steady;
    let eq = (models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let text = steady(eq, "v = p", "a = 2*m").expect("solves");
    let read = read_steady(eq, "v = p", "a = 2*m").expect("reads");
    assert_eq!(steady_motions(eq, read.clone()).expect("typed"), text);
    let s = read.symbols.clone();
    let with = |edit: &dyn Fn(&mut SteadyProblem)| {
        let mut p = read.clone();
        edit(&mut p);
        steady_motions(eq, p)
    };
    let x = s.id("x").expect("a coordinate");
    let refused = [
        (
            "a relation for the state",
            with(&|p| p.given = vec![(s.var_named("omega").unwrap(), RatFunc::zero())]),
        ),
        (
            "a positive mass set negative",
            with(&|p| p.given = vec![(s.var_named("m").unwrap(), formula(&s, "-2"))]),
        ),
        ("too few values", with(&|p| p.point.truncate(1))),
        (
            "a value in a pseudovelocity that is not an unknown",
            with(&|p| p.point[1] = formula(&s, "v")),
        ),
        (
            "a shape coordinate the model has not",
            with(&|p| {
                p.shape.push(ShapeUnknown {
                    coordinate: x,
                    value: ShapeValue {
                        coordinate: x,
                        cos: RatFunc::one(),
                        sin: RatFunc::zero(),
                    },
                })
            }),
        ),
    ];
    for (what, r) in refused {
        assert!(r.is_err(), "{what}: {r:?}");
    }
}
