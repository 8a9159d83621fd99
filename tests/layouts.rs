//! Vehicles on N ideal omniwheels from the layout of their wheels: the builder against the
//! written-out description, the built-in symmetric vehicles, and the paper's claim on the
//! regular triangle.

use crate::common::{formula, oracle_agrees};
use omni::core::algebra::{Format, Printer, RatFunc, Sign};
use omni::core::analysis::linearize;
use omni::core::analysis::steady::steady;
use omni::core::mechanics::{derive, OmniwheelLayout};
use omni::models::{layouts, OmniVehicle};
use omni::{Equations, NonholonomicModel};
use omni_core::algebra::sign::provably_positive;

/// `e` of model `a` as an expression of model `b` (their symbol tables differ): printed in the
/// ASCII form and parsed back, exactly.
fn transfer(a: &Equations, b: &Equations, e: &RatFunc) -> RatFunc {
    formula(
        &b.spec().symbols,
        &Printer::new(&a.spec().symbols).print(e, Format::Ascii),
    )
}

/// The paper's vehicle as a layout: wheel 1 at x = Λσ rolling along y, wheel 2 at y = Λρ
/// rolling along −x, wheel 3 at x = −Λσ rolling along −y.
fn paper_layout() -> Equations {
    let spec = OmniwheelLayout::new("paper-layout")
        .parameter("rho", Sign::Real)
        .parameter("sigma", Sign::Real)
        .wheel(["Lambda*sigma", "0"], ["0", "1"])
        .wheel(["0", "Lambda*rho"], ["-1", "0"])
        .wheel(["-Lambda*sigma", "0"], ["0", "-1"])
        .build()
        .expect("the paper's layout is a valid description");
    derive(&spec).expect("derives")
}

#[test]
fn the_paper_vehicle_from_its_layout_is_the_omniwheel_model() {
    let from_layout = paper_layout();
    let written = OmniVehicle::equations();
    let m = written.spec().m();
    for i in 0..m {
        for j in 0..m {
            assert_eq!(
                transfer(&from_layout, written, &from_layout.mass_matrix()[(i, j)]),
                written.mass_matrix()[(i, j)],
                "A[{i}][{j}]"
            );
        }
        assert_eq!(
            transfer(&from_layout, written, &from_layout.rhs()[i]),
            written.rhs()[i],
            "F[{i}]"
        );
    }
    assert_eq!(
        &transfer(&from_layout, written, from_layout.energy()),
        written.energy()
    );
    assert_eq!(
        from_layout.first_integrals().len(),
        written.first_integrals().len()
    );
}

#[test]
fn regular_triangle_has_sqrt3_over_2_in_xi_and_a_diagonal_mass_matrix() {
    let eq = layouts::regular_triangle();
    let s = &eq.spec().symbols;
    let row = |k: usize| eq.spec().map.row(eq.spec().constraint_rows[k]).to_vec();
    assert_eq!(row(1)[1], formula(s, "-sqrt(3)/2"));
    assert_eq!(row(2)[1], formula(s, "sqrt(3)/2"));
    for k in 0..3 {
        assert_eq!(row(k)[2], formula(s, "d/Lambda"), "every lever arm is d");
    }
    let expected = [
        ["1 + 3*lambda^2/2", "0", "0"],
        ["0", "1 + 3*lambda^2/2", "0"],
        ["0", "0", "1 + 3*lambda^2*d^2/Lambda^2"],
    ];
    for (i, r) in expected.iter().enumerate() {
        for (j, e) in r.iter().enumerate() {
            assert_eq!(eq.mass_matrix()[(i, j)], formula(s, e), "A[{i}][{j}]");
        }
    }
}

#[test]
fn every_layout_model_agrees_with_the_lagrange_multiplier_derivation() {
    for eq in [
        layouts::regular_triangle(),
        layouts::regular_triangle_friction(),
        layouts::four_wheel(),
    ] {
        oracle_agrees(eq);
    }
}

/// Without friction the symmetric vehicles turn their velocity at a constant rate: ν̇₁ = kν₂,
/// ν̇₂ = −kν₁, ν̇₃ = 0 with k = 2ν₃/(Λ(2 + 3λ²)) for the triangle. So a perturbation ν₃ = ε of
/// the rectilinear motion (0, v, 0) turns (ν₁, ν₂) through π in the time πΛ(2 + 3λ²)/(2ε): the
/// motion is not stable, let alone globally asymptotically stable — and the linearization
/// says so only as a critical case: a zero root of multiplicity 3 with a kernel of B of
/// dimension 2, a Jordan block.
#[test]
fn regular_triangle_rectilinear_motion_is_a_jordan_block_and_not_stable() {
    let eq = layouts::regular_triangle();
    let s = &eq.spec().symbols;
    let k = formula(s, "2*nu3/(Lambda*(2 + 3*lambda^2))");
    assert_eq!(
        eq.acceleration().expect("ν̇ is formed")[0],
        &k * &formula(s, "nu2")
    );
    assert_eq!(
        eq.acceleration().expect("ν̇ is formed")[1],
        &k * &formula(s, "-nu1")
    );
    assert!(eq.acceleration().expect("ν̇ is formed")[2].is_zero());
    let lin = linearize(eq, "nu1 = 0, nu2 = v, nu3 = 0").expect("a steady motion");
    assert_eq!((lin.zero_roots, lin.kernel_dimension), (3, 2));
    assert!(lin.has_jordan_block());
    assert_eq!(lin.jordan_zero_roots(), 1);
    assert!(!lin.violated && lin.conditions.is_empty());
}

#[test]
fn the_report_of_a_jordan_block_says_critical_case() {
    let eq = layouts::four_wheel();
    let lin = linearize(eq, "nu1 = u, nu2 = v, nu3 = 0").expect("a steady motion");
    assert!(lin.has_jordan_block());
    let text = omni::report::text_linearization(eq, &lin, Format::Unicode, None);
    assert!(text.contains("Jordan block"), "{text}");
    assert!(text.contains("critical case"), "{text}");
    let json = omni::report::json_linearization(eq, &lin);
    assert_eq!(
        json["jordan_block"],
        serde_json::Value::Bool(true),
        "{json}"
    );
    // The paper's vehicle at its rectilinear motions: two zero roots, both explained.
    let lin = linearize(OmniVehicle::equations(), "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    assert!(!lin.has_jordan_block());
    let json = omni::report::json_linearization(OmniVehicle::equations(), &lin);
    assert_eq!(json["jordan_block"], serde_json::Value::Bool(false));
}

/// With viscous friction on the axles, dh/dt = 2Φ = −cMR²Σχ̇ᵢ² along the equations, a
/// negative definite form in ν (ΞᵀΞ = diag(3/2, 3/2, 3d²/Λ²)): the energy is a strict
/// Lyapunov function, rest is the only steady motion, and it is globally asymptotically
/// stable. Rectilinear motion itself is no longer a motion.
#[test]
fn regular_triangle_with_axle_friction_comes_to_rest() {
    let eq = layouts::regular_triangle_friction();
    let s = &eq.spec().symbols;
    let phi = &eq.spec().dissipation;
    assert_eq!(
        eq.time_derivative(eq.energy()).expect("a time derivative"),
        phi + phi,
        "dh/dt = 2Φ"
    );
    let nu = |a: usize| eq.spec().nu(a);
    let hessian = |a: usize, b: usize| phi.diff_var(nu(a)).diff_var(nu(b));
    for a in 0..3 {
        for b in 0..3 {
            if a != b {
                assert!(hessian(a, b).is_zero(), "∂²Φ/∂ν{a}∂ν{b}");
            }
        }
        let minus = &RatFunc::zero() - &hessian(a, a);
        assert!(provably_positive(&minus, s), "−∂²Φ/∂ν{a}² > 0");
    }
    let st = steady(eq, "", "").expect("steady motions");
    assert_eq!(st.families.len(), 1);
    assert!(st.point.iter().all(|p| {
        st.families[0]
            .solved
            .iter()
            .any(|(v, e)| p == &RatFunc::var(*v) && e.is_zero())
    }));
}

#[test]
fn a_layout_with_a_direction_that_is_not_a_unit_vector_is_refused() {
    let err = OmniwheelLayout::new("bad")
        .wheel(["1", "0"], ["0", "1"])
        .wheel(["0", "1"], ["1", "1"])
        .build()
        .unwrap_err();
    assert!(err.message.contains("wheel 2"), "{err}");
    assert!(err.message.contains("unit vector"), "{err}");
    let err = OmniwheelLayout::new("empty").build().unwrap_err();
    assert!(err.message.contains("between 1 and"), "{err}");
}

fn f(eq: &Equations, text: &str) -> RatFunc {
    formula(&eq.spec().symbols, text)
}

fn energy_integral(eq: &Equations) -> &RatFunc {
    let i = eq
        .first_integrals()
        .iter()
        .find(|i| i.kind == omni_core::mechanics::IntegralKind::Energy)
        .expect("the energy is an integral");
    assert!(i.derivative.is_zero());
    &i.expr
}

/// The regular triangle written with the derive's `omniwheels(...)`: positions as exact
/// expressions, rolling directions as angles in degrees.
#[derive(NonholonomicModel, Debug)]
#[model(
    name = "triangle-by-derive",
    omniwheels((0, d, 180), (-sqrt(3)/2*d, -d/2, -60), (sqrt(3)/2*d, -d/2, 60)),
)]
struct DerivedTriangle {
    #[param(positive)]
    lambda: f64,
    #[param(symbol = "Lambda", positive)]
    big_lambda: f64,
    #[param(symbol = "M", positive)]
    mass: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
    #[param(positive)]
    d: f64,
}

/// The four-wheel mecanum idealization with the derive.
#[derive(NonholonomicModel, Debug)]
#[model(
    name = "four-wheel-by-derive",
    omniwheels((a, b, -45), (a, -b, 45), (-a, b, 45), (-a, -b, -45)),
)]
struct DerivedFourWheel {
    #[param(positive)]
    lambda: f64,
    #[param(symbol = "Lambda", positive)]
    big_lambda: f64,
    #[param(symbol = "M", positive)]
    mass: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
    #[param(positive)]
    a: f64,
    #[param(positive)]
    b: f64,
}

/// The paper's vehicle by its layout: wheel 1 at x = Λσ rolling along y, wheel 2 at y = Λρ
/// rolling along −x, wheel 3 at x = −Λσ rolling along −y.
#[derive(NonholonomicModel, Debug)]
#[model(
    name = "paper-by-layout",
    omniwheels((Lambda*sigma, 0, 90), (0, Lambda*rho, 180), (-Lambda*sigma, 0, 270)),
)]
struct PaperLayout {
    #[param(positive)]
    lambda: f64,
    #[param(symbol = "Lambda", positive)]
    big_lambda: f64,
    rho: f64,
    sigma: f64,
    #[param(symbol = "M", positive)]
    mass: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
}

/// A layout model is a base like any other: the triangle on a slope.
#[derive(NonholonomicModel, Debug)]
#[model(
    extends(DerivedTriangle),
    name = "triangle-incline",
    with(potential_energy = M*g*y),
)]
struct TriangleIncline {
    lambda: f64,
    big_lambda: f64,
    mass: f64,
    radius: f64,
    d: f64,
    #[param(positive)]
    g: f64,
}

/// The derived equations of two descriptions of one vehicle are the same, exactly: Ξ and V, A,
/// F, ν̇, the energy and the first integrals (symbol tables may order the parameters apart).
fn same_vehicle(a: &Equations, b: &Equations) {
    let (n, m) = (b.spec().n(), b.spec().m());
    assert_eq!((a.spec().n(), a.spec().m()), (n, m));
    assert_eq!(a.spec().constraint_rows, b.spec().constraint_rows);
    for i in 0..n {
        for k in 0..m {
            assert_eq!(transfer(a, b, &a.spec().map[(i, k)]), b.spec().map[(i, k)]);
        }
    }
    for i in 0..m {
        for j in 0..m {
            assert_eq!(
                transfer(a, b, &a.mass_matrix()[(i, j)]),
                b.mass_matrix()[(i, j)],
                "A[{i}][{j}]"
            );
        }
        assert_eq!(transfer(a, b, &a.rhs()[i]), b.rhs()[i], "F[{i}]");
        assert_eq!(
            transfer(a, b, &a.acceleration().expect("ν̇ is formed")[i]),
            b.acceleration().expect("ν̇ is formed")[i],
            "ν̇[{i}]"
        );
    }
    assert_eq!(&transfer(a, b, a.energy()), b.energy());
    assert_eq!(a.first_integrals().len(), b.first_integrals().len());
    for (x, y) in a.first_integrals().iter().zip(b.first_integrals()) {
        assert_eq!(transfer(a, b, &x.expr), y.expr);
    }
    assert_eq!(a.invariant_measure(), b.invariant_measure());
}

#[test]
fn a_layout_written_with_the_derive_is_the_run_time_layout() {
    same_vehicle(DerivedTriangle::equations(), layouts::regular_triangle());
    same_vehicle(DerivedFourWheel::equations(), layouts::four_wheel());
    // √3/2 in Ξ exactly, from the angle −60°.
    let e = DerivedTriangle::equations();
    let row = e.spec().map.row(e.spec().constraint_rows[1]).to_vec();
    assert_eq!(row[1], f(e, "-sqrt(3)/2"));
    // The paper's vehicle by its layout is the built-in `omniwheel`, and its generated code
    // agrees with the exact equations (its directions are rational: the numeric check
    // evaluates exactly at rational points).
    same_vehicle(PaperLayout::equations(), OmniVehicle::equations());
    let model = PaperLayout {
        lambda: 0.3,
        big_lambda: 1.1,
        rho: 0.4,
        sigma: 0.7,
        mass: 2.0,
        radius: 0.1,
    };
    crate::numeric::check_generated(&model, 33, 32);
    // A variant of it: gravity along the slope, T + U conserved.
    let incline = TriangleIncline::equations();
    oracle_agrees(incline);
    let h = energy_integral(incline);
    assert_eq!(*h, &transfer(e, incline, e.energy()) + &f(incline, "M*g*y"));
    assert!(incline
        .time_derivative(h)
        .expect("a time derivative")
        .is_zero());
}

/// A model file read by the command line goes through the same front end: the layout in
/// `tests/fixtures/layout.rs` derives the built-in `four-wheel`'s equations.
#[test]
fn a_layout_in_a_model_file_derives_on_the_command_line() {
    let file = syn::parse_file(include_str!("fixtures/layout.rs")).expect("parses");
    let models = omni_core::syntax::find_models(&file);
    let (_, from_file) =
        omni_core::syntax::parse_and_derive_chain(&models).expect("one model, derived");
    same_vehicle(&from_file, layouts::four_wheel());
    let (code, out, err) = crate::common::omni(&["derive", "tests/fixtures/layout.rs"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, omni::report::text(&from_file));
}

/// Angles and unit vectors are exact: 15° multiples are cos/sin in square roots; a direction
/// (3/5, 4/5) is a unit vector; anything else is refused at the wheel, with the key named.
#[test]
fn layout_directions_are_exact_or_refused() {
    let model = |wheels: &str, fields: &str| {
        format!(
            "#[derive(NonholonomicModel)]\n#[model(name = \"t\", omniwheels({wheels}))]\n\
             struct T {{ #[param(positive)] lambda: f64, #[param(symbol = \"Lambda\", positive)] \
             big_lambda: f64, #[param(symbol = \"M\", positive)] mass: f64, \
             #[param(symbol = \"R\", positive)] radius: f64, {fields} }}"
        )
    };
    let derive = |wheels: &str| omni_core::syntax::equations_from_source(&model(wheels, ""));
    // 15° and 75°: (√6 ± √2)/4, a unit vector exactly; the lever arm of a wheel at (1, 0).
    let e = derive("(1, 0, 15), (0, 1, 75), (-1, -1, 180)").expect("derives");
    let s = &e.spec().symbols;
    let row = |k: usize| e.spec().map.row(e.spec().constraint_rows[k]).to_vec();
    assert_eq!(row(0)[0], formula(s, "(sqrt(6) + sqrt(2))/4"));
    assert_eq!(row(0)[1], formula(s, "(sqrt(6) - sqrt(2))/4"));
    assert_eq!(row(0)[2], formula(s, "(sqrt(6) - sqrt(2))/(4*Lambda)"));
    assert_eq!(row(2)[..2], [formula(s, "-1"), RatFunc::zero()]);
    // −300° is 60°; a vector of rationals on the unit circle.
    let a = derive("(1, 0, -300), (0, 1, (3/5, 4/5))").expect("derives");
    let r = |k: usize| a.spec().map.row(a.spec().constraint_rows[k]).to_vec();
    assert_eq!(r(0)[1], formula(&a.spec().symbols, "sqrt(3)/2"));
    assert_eq!(r(1)[2], formula(&a.spec().symbols, "-3/(5*Lambda)"));
    let refused = |wheels: &str, fields: &str| {
        omni_core::syntax::equations_from_source(&model(wheels, fields))
            .expect_err("refused")
            .to_string()
    };
    assert!(refused("(0, 1, 10)", "").contains("a multiple of 15"));
    assert!(refused("(0, 1, (1, 1))", "").contains("not a unit vector"));
    assert!(refused("(0, 1, d)", "d: f64").contains("fixed angle in degrees"));
    assert!(refused("(0, 1)", "").contains("`(x, y, angle)`"));
    assert!(refused("", "").contains("at least one wheel"));
    let clash = omni_core::syntax::equations_from_source(
        &model("(0, 1, 90)", "").replace("name = \"t\",", "name = \"t\", coordinates(x),"),
    )
    .expect_err("refused")
    .to_string();
    assert!(clash.contains("is given by `omniwheels(...)`"), "{clash}");
    let missing = omni_core::syntax::equations_from_source(&model("(0, 1, 90)", "").replace(
        "#[param(symbol = \"Lambda\", positive)] big_lambda: f64, ",
        "",
    ))
    .expect_err("refused")
    .to_string();
    assert!(
        missing.contains("declare a field for each of Λ"),
        "{missing}"
    );
}

/// A run-time built-in with generated code (each layout) runs `omni simulate` on the code of
/// its derive twin, given the parameter values by position: the twin's equations are the
/// layout's exactly, with the parameters and the state in the same order. A new run-time
/// built-in with generated code fails here until its twin is listed.
#[test]
fn every_run_time_builtin_compiles_to_a_twin_with_its_equations() {
    use omni::models::layouts::{FourWheel, RegularTriangle, RegularTriangleFriction};
    use omni::models::trains::SleighTrain1;
    let twins: [(&str, &Equations); 4] = [
        ("regular-triangle", RegularTriangle::equations()),
        (
            "regular-triangle-friction",
            RegularTriangleFriction::equations(),
        ),
        ("four-wheel", FourWheel::equations()),
        ("sleigh-train-1", SleighTrain1::equations()),
    ];
    let names = |eq: &Equations, ids: &[omni::core::algebra::SymbolId]| -> Vec<String> {
        ids.iter()
            .map(|&i| eq.spec().symbols.get(i).name.clone())
            .collect()
    };
    let params = |eq: &Equations| -> Vec<String> {
        let ids: Vec<_> = eq.spec().parameters.iter().map(|p| p.symbol).collect();
        names(eq, &ids)
    };
    let run_time = omni::models::builtin()
        .into_iter()
        .filter(|b| b.type_name.is_empty() && b.compiled.is_some());
    let mut seen = 0;
    for b in run_time {
        let (_, twin) = twins
            .iter()
            .find(|(n, _)| *n == b.name)
            .unwrap_or_else(|| panic!("{}: no twin listed", b.name));
        let layout = (b.equations)();
        same_vehicle(twin, layout);
        assert_eq!(params(twin), params(layout), "{}", b.name);
        let state = |eq: &Equations| {
            let s = eq.spec();
            let ids: Vec<_> = s
                .coordinates
                .iter()
                .chain(&s.pseudovelocities)
                .copied()
                .collect();
            names(eq, &ids)
        };
        assert_eq!(state(twin), state(layout), "{}", b.name);
        seen += 1;
    }
    assert_eq!(seen, twins.len(), "every twin is a built-in's");
}
