//! Model families: composition (`extends`, `with`, `replace`, `substitute`) at the derive, in
//! model files and in the builder, across modules and crates; and the Chaplygin-sleigh family of
//! built-ins, each cross-checked by the Lagrange derivation and read against the mechanics.

use crate::common::{formula, oracle_agrees, snapshot};
use omni::core::algebra::{Format, Poly, Printer, RatFunc, Sign};
use omni::core::analysis::linearize;
use omni::models::{
    ChaplyginSleigh, OmniVehicle, OmniVehicleControlled, OmniVehicleFriction, Section2Sleigh,
    SleighIncline, SleighViscous,
};
use omni::{Equations, NonholonomicModel};
use omni_core::mechanics::{IntegralKind, SpecBuilder};
use omni_core::syntax::Key;

/// Bases and variants in separate modules of this crate: a path to the base struct is a path to
/// its callback macro, by `use` or written out.
mod bases {
    use omni::NonholonomicModel;

    /// A cart on a line: the smallest base.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        name = "cart",
        coordinates(x),
        pseudovelocities(v),
        kinematics(x = v),
        kinetic_energy = m*dot(x)^2/2,
    )]
    pub struct Cart {
        /// m, the mass.
        #[param(positive)]
        pub m: f64,
    }
}

mod variants {
    use super::bases::Cart;
    use omni::NonholonomicModel;

    /// The cart on a spring, through a `use` of the base.
    #[derive(NonholonomicModel, Debug)]
    #[model(extends(Cart), name = "spring-cart", with(potential_energy = k*x^2/2))]
    pub struct SpringCart {
        /// m, the base's parameter.
        pub m: f64,
        /// k, the spring's stiffness.
        #[param(positive)]
        pub k: f64,
    }

    /// The damped spring cart: a variant of a variant, by the full path of its base.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        extends(crate::families::variants::SpringCart),
        name = "damped-spring-cart",
        with(dissipation = -c*v^2/2),
        substitute(k = 4*m),
    )]
    pub struct DampedCart {
        /// m.
        pub m: f64,
        /// c, the damping.
        #[param(positive)]
        pub c: f64,
    }
}

/// A variant of a built-in from this crate (another crate than omni): the sleigh with a wheel
/// of inertia J turned by the blade's speed, `use`d by name...
mod across_crates {
    use omni::models::ChaplyginSleigh;
    use omni::NonholonomicModel;

    /// The sleigh dragging a rotor: replaces the kinetic energy and adds a coordinate's row.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        extends(ChaplyginSleigh),
        name = "sleigh-with-rotor",
        replace(
            coordinates(x, y, theta, phi),
            kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2
                + (dot(y) + a*cos(theta)*dot(theta))^2) + I/2*dot(theta)^2 + J/2*dot(phi)^2,
        ),
        with(kinematics(phi = v/r)),
    )]
    pub struct RotorSleigh {
        /// m.
        pub m: f64,
        /// a.
        pub a: f64,
        /// I.
        pub inertia: f64,
        /// J, the rotor's moment of inertia.
        #[param(symbol = "J", positive)]
        pub rotor: f64,
        /// r, the rotor's radius.
        #[param(positive)]
        pub r: f64,
    }

    /// ... and the inclined sleigh (itself a variant) with friction, by its full path: a chain
    /// of three across crates.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        extends(omni::models::SleighIncline),
        name = "sleigh-incline-viscous",
        with(dissipation = -k/2*v^2),
    )]
    pub struct InclineViscous {
        /// m.
        pub m: f64,
        /// a.
        pub a: f64,
        /// I.
        pub inertia: f64,
        /// g.
        pub g: f64,
        /// k.
        #[param(positive)]
        pub k: f64,
    }
}

fn f(eq: &Equations, text: &str) -> RatFunc {
    formula(&eq.spec().symbols, text)
}

fn energy_integral(eq: &Equations) -> &RatFunc {
    let i = eq
        .first_integrals()
        .iter()
        .find(|i| i.kind == IntegralKind::Energy)
        .expect("the energy is an integral");
    assert!(i.derivative.is_zero());
    &i.expr
}

#[test]
fn variants_across_modules_derive_their_composed_description() {
    use variants::{DampedCart, SpringCart};
    // The base is an ordinary model of its own.
    assert_eq!(bases::Cart { m: 2.0 }.parameter_values(), [2.0]);
    let spring = SpringCart::equations();
    assert_eq!(spring.spec().name, "spring-cart");
    assert_eq!(spring.rhs(), vec![f(spring, "-k*x")]);
    assert_eq!(f(spring, "m*v^2/2 + k*x^2/2"), *energy_integral(spring));
    let damped = DampedCart::equations();
    // k is substituted: no longer a parameter, 4m wherever the base said k.
    let names: Vec<&str> = damped
        .spec()
        .parameters
        .iter()
        .map(|p| &p.field[..])
        .collect();
    assert_eq!(names, ["m", "c"]);
    assert_eq!(damped.rhs(), vec![f(damped, "-4*m*x - c*v")]);
    // The generated code is the composed model's.
    let cart = DampedCart { m: 2.0, c: 0.5 };
    let q = DampedCart::config(&[1.0]);
    let nu = DampedCart::velocity(&[3.0]);
    assert_eq!(cart.rhs(&q, &nu)[0], -8.0 - 1.5);
    assert_eq!(DampedCart::NAME, "damped-spring-cart");
    // SOURCE is the chain, root first (what `equations()` reads is the composed spec).
    assert_eq!(DampedCart::SOURCE.matches("struct ").count(), 3);
}

#[test]
fn variants_across_crates_derive_and_agree_with_lagrange() {
    use across_crates::{InclineViscous, RotorSleigh};
    let rotor = RotorSleigh::equations();
    oracle_agrees(rotor);
    assert_eq!(rotor.mass_matrix()[(0, 0)], f(rotor, "m + J/r^2"));
    let chain = InclineViscous::equations();
    oracle_agrees(chain);
    assert_eq!(
        chain.rhs(),
        vec![
            f(chain, "m*a*omega^2 - m*g*sin(theta) - k*v"),
            f(chain, "-m*a*v*omega - m*g*a*cos(theta)")
        ]
    );
}

/// The omniwheel vehicle through the builder, as `src/models.rs` writes it with the derive.
fn omniwheel_builder() -> SpecBuilder {
    SpecBuilder::new("omniwheel")
        .parameter("lambda", Sign::Positive)
        .parameter("Lambda", Sign::Positive)
        .parameter("rho", Sign::Real)
        .parameter("sigma", Sign::Real)
        .parameter("M", Sign::Positive)
        .parameter("R", Sign::Positive)
        .coordinates(&["x", "y", "theta", "chi1", "chi2", "chi3"])
        .pseudovelocities(&["nu1", "nu2", "nu3"])
        .kinematics("x", "R*cos(theta)*nu1 - R*sin(theta)*nu2")
        .kinematics("y", "R*sin(theta)*nu1 + R*cos(theta)*nu2")
        .kinematics("theta", "nu3/Lambda")
        .constraint_matrix(
            &["chi1", "chi2", "chi3"],
            &[&["0", "1", "sigma"], &["-1", "0", "rho"], &["0", "-1", "sigma"]],
        )
        .define("I_S", "Lambda^2*M*R^2")
        .define("J", "lambda^2*M*R^2")
        .kinetic_energy(
            "(M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2 + J*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2",
        )
        .normalize("M*R^2")
}

fn same_equations(a: &Equations, b: &Equations) {
    let (p, q) = (
        Printer::new(&a.spec().symbols),
        Printer::new(&b.spec().symbols),
    );
    let show = |p: &Printer, r: &[RatFunc]| -> Vec<String> {
        r.iter().map(|x| p.print(x, Format::Ascii)).collect()
    };
    crate::common::same_mass_matrix(a, b);
    assert_eq!(show(&p, a.rhs()), show(&q, b.rhs()));
}

#[test]
fn builder_variants_are_the_derive_variants() {
    let base = omniwheel_builder();
    let friction = SpecBuilder::variant("omniwheel-friction", &base)
        .with(|p| {
            p.parameter("Delta", Sign::Positive)
                .parameter("c", Sign::Positive)
                .dissipation("-c*M*R^2/2*(nu1 + Delta/Lambda*nu3)^2")
        })
        .build()
        .expect("a valid variant");
    let friction = omni_core::mechanics::derive(&friction).expect("derives");
    same_equations(&friction, OmniVehicleFriction::equations());
    let controlled = SpecBuilder::variant("omniwheel-controlled", &base)
        .with(|p| {
            p.parameter("b", Sign::Positive)
                .parameter("c", Sign::Positive)
                .input("U1")
                .input("U2")
                .input("U3")
                .force("chi1", "b*U1 - c*dot(chi1)")
                .force("chi2", "b*U2 - c*dot(chi2)")
                .force("chi3", "b*U3 - c*dot(chi3)")
                .time_scale("c/(M*R^2)")
                .combine("u1", "M*R^2*b/c^2*(-U2)")
                .combine("u2", "M*R^2*b/c^2*(U1 - U3)")
                .combine("u3", "M*R^2*b/c^2*(sigma*U1 + rho*U2 + sigma*U3)")
        })
        .build()
        .expect("a valid variant");
    let controlled = omni_core::mechanics::derive(&controlled).expect("derives");
    same_equations(&controlled, OmniVehicleControlled::equations());
    // The base's mass matrix, unchanged by either.
    crate::common::same_mass_matrix(&friction, OmniVehicle::equations());
}

#[test]
fn builder_composition_errors_name_the_key() {
    let base = omniwheel_builder();
    let err = |b: SpecBuilder| b.build().expect_err("refused");
    let e = err(SpecBuilder::variant("v", &base).replace(|p| p.dissipation("-nu1^2")));
    assert_eq!(e.key, Key::Dissipation);
    assert!(
        e.message
            .contains("has no `dissipation` to replace: add it with `with(dissipation ...)`"),
        "{e}"
    );
    let e = err(SpecBuilder::variant("v", &base).with(|p| p.normalize("M")));
    assert_eq!(e.key, Key::Normalize);
    assert!(e.message.contains("already has `normalize`"), "{e}");
    let e = err(SpecBuilder::variant("v", &base).with(|p| p.define("J", "lambda")));
    assert!(e.message.contains("already has `define(J = ...)`"), "{e}");
    let e = err(SpecBuilder::variant("v", &base).substitute("nu1", "0"));
    assert_eq!(e.key, Key::Substitute);
    assert!(
        e.message.contains("`nu1` is not a parameter of the base"),
        "{e}"
    );
    // A substitution that leaves the model valid: σ = 0 puts wheels 1 and 3 on the axis through Q.
    let s = SpecBuilder::variant("v", &base)
        .substitute("sigma", "0")
        .build()
        .expect("valid");
    assert_eq!(s.parameters.len(), 5);
}

fn linearization_text(eq: &Equations, at: &str) -> String {
    let lin = linearize(eq, at).expect("a steady motion");
    omni::report::text_linearization(eq, &lin, Format::Unicode, None)
}

#[test]
fn chaplygin_sleigh_equations_and_the_stability_of_straight_motion() {
    let e = ChaplyginSleigh::equations();
    oracle_agrees(e);
    assert_eq!(
        *e.mass_matrix(),
        crate::common::matrix(&e.spec().symbols, &[&["m", "0"], &["0", "I + m*a^2"]])
    );
    assert_eq!(e.rhs(), vec![f(e, "m*a*omega^2"), f(e, "-m*a*v*omega")]);
    assert_eq!(*energy_integral(e), f(e, "m*v^2/2 + (I + m*a^2)*omega^2/2"));
    // Straight motion v, ω = 0: one zero root, explained by the family of straight motions
    // (the kernel of B is one-dimensional), and μ = −mav/(I + ma²): stable iff av > 0.
    let lin = linearize(e, "v = v, omega = 0").expect("steady");
    let s = &lin.symbols;
    assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
    let mu = s.var_named("mu").expect("the variable of the polynomial");
    let (b1, b0) = (
        RatFunc::from(lin.reduced.coefficient(mu, 1)),
        RatFunc::from(lin.reduced.coefficient(mu, 0)),
    );
    assert_eq!(-&(&b0 / &b1), formula(s, "-m*a*v/(I + m*a^2)"));
    assert_eq!(lin.conditions, vec![formula(s, "a*v")]);
    assert!(!lin.violated);
    snapshot!("family-chaplygin-sleigh", omni::report::text(e));
    snapshot!(
        "family-chaplygin-sleigh-linearization",
        linearization_text(e, "v = v, omega = 0")
    );
    let sleigh = ChaplyginSleigh {
        m: 2.0,
        a: -0.3,
        inertia: 0.7,
    };
    crate::numeric::check_generated(&sleigh, 21, 32);
}

/// The nonzero root of a linearization with one zero root factored out: −b₀/b₁ of the reduced
/// polynomial b₁μ + b₀, or of the limit c → ∞ of the quadratic's finite root −a₀/a₁ when a₀, a₁
/// are of degree 1 in c.
fn ratio(
    lin: &omni::core::analysis::Linearization,
    num: i32,
    den: i32,
    c: Option<&str>,
) -> RatFunc {
    let s = &lin.symbols;
    let mu = s.var_named("mu").expect("mu");
    let (mut a0, mut a1) = (
        lin.reduced.coefficient(mu, num),
        lin.reduced.coefficient(mu, den),
    );
    if let Some(c) = c {
        let c = s.var_named(c).expect("c");
        assert_eq!((a0.degree(c), a1.degree(c)), (Some(1), Some(1)));
        a0 = a0.coefficient(c, 1);
        a1 = a1.coefficient(c, 1);
    }
    -&(&RatFunc::from(a0) / &RatFunc::from(a1))
}

#[test]
fn section2_sleigh_is_the_limit_of_the_friction_family() {
    let e = Section2Sleigh::equations();
    oracle_agrees(e);
    let a3s = "(1 + Delta^2/Lambda^2 + 2*sigma^2*lambda^2)";
    assert_eq!(
        *e.mass_matrix(),
        crate::common::matrix(&e.spec().symbols, &[&["1 + 2*lambda^2", "0"], &["0", a3s]])
    );
    let sleigh = linearize(e, "nu2 = v, nu3 = 0").expect("steady");
    assert_eq!((sleigh.zero_roots, sleigh.kernel_dimension), (1, 1));
    assert_eq!(sleigh.conditions, vec![formula(&sleigh.symbols, "v")]);
    let root = ratio(&sleigh, 0, 1, None);
    assert_eq!(
        root,
        formula(&sleigh.symbols, &format!("-Delta/Lambda^2*v/{a3s}"))
    );
    // The friction family (wheel 2 kept): the finite root of its quadratic as c → ∞.
    let family = linearize(
        OmniVehicleFriction::equations(),
        "nu1 = 0, nu2 = v, nu3 = 0",
    )
    .expect("steady");
    let s = &family.symbols;
    let limit = ratio(&family, 0, 1, Some("c"));
    let printed = Printer::new(&sleigh.symbols).print(&root, Format::Ascii);
    let root = formula(s, &printed);
    // The limit is the sleigh's root with wheel 2's inertia λ²(ΔΛ⁻¹ + ρ)² added (it spins at
    // χ̇₂ = (ΔΛ⁻¹ + ρ)ν₃ under the constraint): the same sign, so the same condition v > 0 ...
    let wheel2 = "lambda^2*(Delta/Lambda + rho)^2";
    assert_eq!(
        limit,
        &root * &formula(s, &format!("{a3s}/({a3s} + {wheel2})"))
    );
    // ... and equal to it exactly when wheel 2 does not turn, at ρ = −ΔΛ⁻¹ (its centre at Q).
    let rho = s.var_named("rho").expect("rho");
    let at_q = |r: &RatFunc| {
        r.subs(&|v| (v == rho).then(|| formula(s, "-Delta/Lambda")))
            .expect("rho is not in a denominator")
    };
    assert_eq!(at_q(&limit), root);
    snapshot!("family-sleigh-section2", omni::report::text(e));
    snapshot!(
        "family-sleigh-section2-linearization",
        linearization_text(e, "nu2 = v, nu3 = 0")
    );
    let model = Section2Sleigh {
        lambda: 0.2,
        big_lambda: 1.1,
        sigma: 0.8,
        delta: 0.6,
        mass: 3.0,
        radius: 0.2,
    };
    crate::numeric::check_generated(&model, 22, 32);
}

#[test]
fn inclined_sleigh_conserves_kinetic_plus_potential_energy() {
    let e = SleighIncline::equations();
    oracle_agrees(e);
    // The base's A; gravity's generalized forces in F.
    crate::common::same_mass_matrix(e, ChaplyginSleigh::equations());
    assert_eq!(
        e.rhs(),
        vec![
            f(e, "m*a*omega^2 - m*g*sin(theta)"),
            f(e, "-m*a*v*omega - m*g*a*cos(theta)")
        ]
    );
    // T + U, and its derivative along the derived equations (q̇ = V(q)ν and ν̇) is exactly 0.
    let h = f(
        e,
        "m*v^2/2 + (I + m*a^2)*omega^2/2 + m*g*(y + a*sin(theta))",
    );
    assert_eq!(*energy_integral(e), h);
    assert!(e.time_derivative(&h).expect("a time derivative").is_zero());
    // T alone is not conserved: the slope does work.
    assert!(!e
        .time_derivative(&f(e, "m*v^2/2 + (I + m*a^2)*omega^2/2"))
        .expect("a time derivative")
        .is_zero());
    // θ is a shape coordinate (A and F depend on it, and θ̇ = ω): rest is no steady motion,
    // at any heading.
    let err = linearize(e, "v = 0, omega = 0, theta = 0").unwrap_err();
    assert!(
        err.to_string()
            .starts_with("the point is not a steady motion"),
        "{err}"
    );
    // With θ in the state (cos θ, sin θ on the circle): F = 0 needs sin θ = 0 and, for a ≠ 0,
    // cos θ = 0, so no steady motion. For a = 0 (the centre of mass on the blade) gravity has
    // no component along the blade when it points along a level line (θ = 0 or π): uniform
    // motion there, v free and ω = 0. Those are the two families, each with the relation a = 0.
    let st = omni::core::analysis::steady::steady(e, "", "").expect("solved");
    assert_eq!(st.families.len(), 2, "{:?}", st.families);
    let a = e.spec().symbols.id("a").expect("a parameter a");
    let mut cosines = Vec::new();
    for fam in &st.families {
        assert_eq!(fam.relations.len(), 1, "{fam:?}");
        assert_eq!(fam.relations[0].0.symbol(), Some(a));
        assert!(fam.relations[0].1.is_zero());
        assert!(fam.equations.is_empty() && fam.free.len() == 1, "{fam:?}");
        assert_eq!(fam.shape.len(), 1);
        assert!(fam.shape[0].sin.is_zero());
        cosines.push(fam.shape[0].cos.clone());
    }
    assert!(
        cosines.contains(&RatFunc::from(Poly::int(1)))
            && cosines.contains(&RatFunc::from(Poly::int(-1)))
    );
    snapshot!("family-sleigh-incline", omni::report::text(e));
    let model = SleighIncline {
        m: 2.0,
        a: 0.4,
        inertia: 0.5,
        g: 3.0,
    };
    crate::numeric::check_generated(&model, 23, 32);
}

#[test]
fn viscous_sleigh_loses_energy_at_twice_the_rayleigh_function() {
    let e = SleighViscous::equations();
    oracle_agrees(e);
    crate::common::same_mass_matrix(e, ChaplyginSleigh::equations());
    assert_eq!(
        e.rhs(),
        vec![f(e, "m*a*omega^2 - k*v"), f(e, "-m*a*v*omega")]
    );
    assert!(!e
        .first_integrals()
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
    // dE/dt = Σ ν_α Q_α = 2Φ = −kv² along the derived equations.
    assert_eq!(
        e.time_derivative(e.energy()).expect("a time derivative"),
        f(e, "-k*v^2")
    );
    assert_eq!(
        e.time_derivative(e.energy()).expect("a time derivative"),
        &e.spec().dissipation * &RatFunc::int(2)
    );
    // Rest is the only steady motion; a straight motion slows down.
    assert!(linearize(e, "v = v, omega = 0").is_err());
    let lin = linearize(e, "v = 0, omega = 0").expect("rest is steady");
    assert_eq!(lin.zero_roots, 1);
    // Its kernel, the ω-axis, is not a family of steady motions (v̇ = aω² there): a critical
    // case, not a manifold of equilibria.
    assert!(!lin.kernel_steady && !lin.has_jordan_block());
    snapshot!("family-sleigh-viscous", omni::report::text(e));
    snapshot!(
        "family-sleigh-viscous-linearization",
        linearization_text(e, "v = 0, omega = 0")
    );
    let model = SleighViscous {
        m: 2.0,
        a: 0.4,
        inertia: 0.5,
        k: 0.3,
    };
    crate::numeric::check_generated(&model, 24, 32);
}

#[test]
fn the_family_is_listed_among_the_builtins() {
    let names: Vec<&str> = omni::models::builtin().iter().map(|b| b.name).collect();
    for name in [
        "chaplygin-sleigh",
        "sleigh-section2",
        "sleigh-incline",
        "sleigh-viscous",
    ] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
    // Every derive built-in re-derives from its SOURCE (a variant's: its chain) to the same
    // equations. (A layout model's source is its builder code: `tests/layouts.rs`.)
    for b in omni::models::builtin()
        .into_iter()
        .filter(|b| !b.type_name.is_empty())
    {
        let again = omni_core::syntax::equations_from_source(b.source).expect("derives");
        same_equations(&again, (b.equations)());
    }
}

#[test]
fn model_files_extend_builtins_and_models_of_the_same_file() {
    let source = include_str!("fixtures/variants.rs");
    let file = syn::parse_file(source).expect("parses");
    let all = omni_core::syntax::find_models(&file);
    let builtin = |p: &syn::Path| {
        let last = p.segments.last().expect("a name").ident.to_string();
        omni::models::find_type(&last).map(|b| b.source.to_string())
    };
    let derive = |name: &str| {
        let d = all.iter().find(|d| d.ident == name).expect("in the file");
        let chain = omni_core::syntax::resolve_chain(&all, d, &builtin).expect("resolves");
        omni_core::syntax::parse_and_derive_chain(&chain)
            .expect("derives")
            .1
    };
    // The file read as the command line reads it derives what the compiler derived.
    use crate::variants_fixture::{FileCart, FileSpringCart, TurnDamper};
    assert_eq!(FileCart { m: 1.5 }.parameter_values(), [1.5]);
    same_equations(&derive("TurnDamper"), TurnDamper::equations());
    same_equations(&derive("FileSpringCart"), FileSpringCart::equations());
    oracle_agrees(TurnDamper::equations());
    // An unknown base is an error at its path, in a file as in the compiler.
    let broken = source.replace("extends(FileCart)", "extends(NoSuchCart)");
    let file = syn::parse_file(&broken).expect("parses");
    let all = omni_core::syntax::find_models(&file);
    let d = all
        .iter()
        .find(|d| d.ident == "FileSpringCart")
        .expect("in the file");
    let e = omni_core::syntax::resolve_chain(&all, d, &builtin).expect_err("unknown base");
    assert!(
        e.to_string()
            .starts_with("unknown model `NoSuchCart` to extend"),
        "{e}"
    );
    let at = e.span().start();
    let line = broken
        .lines()
        .position(|l| l.contains("NoSuchCart"))
        .expect("the line")
        + 1;
    assert_eq!(at.line, line);
}

#[test]
fn the_command_line_derives_a_variant_from_a_file() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omni"))
        .args([
            "derive",
            "tests/fixtures/variants.rs",
            "--model",
            "sleigh-turn-damper",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the omni binary runs");
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        text,
        omni::report::text(crate::variants_fixture::TurnDamper::equations())
    );
}

/// The README's "Your own vehicle": a crate of one's own that depends on omni by path without
/// its default features (no command line), derives a variant of a built-in, runs its generated
/// code and its exact derivation; clap and serde_json are not among the binary's dependencies,
/// and the binary links no syn (`equations()` reads the embedded description without it).
/// Built by cargo in a target directory of its own under `target/tests/`
/// (sharing trybuild's would have the two projects rebuild each other's dependencies); the
/// first run compiles omni's lean dependencies once, later runs only what changed.
#[test]
fn your_own_vehicle_in_a_crate_of_its_own() {
    use std::path::Path;
    use std::process::Command;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/tests/own-vehicle");
    std::fs::create_dir_all(dir.join("src")).expect("a scratch directory");
    // Cargo's plain dev profile, as a new user's crate has it (unoptimized: the sleigh variant
    // derives in well under a second even so, and omni-core compiles in a fraction of the
    // optimized time), and the workspace's lock file, so that cargo resolves offline to the
    // versions already downloaded.
    let toml = format!(
        "[package]\nname = \"my-vehicle\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\
         publish = false\n\n[dependencies]\nomni = {{ path = {:?}, default-features = false }}\n\n\
         [workspace]\n",
        root.display().to_string()
    );
    std::fs::write(dir.join("Cargo.toml"), toml).expect("written");
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).expect("the lock file");
    let readme = std::fs::read_to_string(root.join("README.md")).expect("the README");
    let section = &readme[readme
        .find("## Your own vehicle")
        .expect("the README section")..];
    let start = section.find("```rust\n").expect("its program") + "```rust\n".len();
    let program = &section[start..start + section[start..].find("```").expect("closed")];
    std::fs::write(dir.join("src/main.rs"), program).expect("written");
    let out = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--offline"])
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // The program prints the state derivative at (x, y, θ, v, ω) = (0, 0, 0, 1, 0.5) of the
    // sleigh with m = 2, a = 0.25, I = 0.5 and a turn damper k = 0.1: compare with this crate's
    // copy of the same variant (`tests/fixtures/variants.rs`).
    use crate::variants_fixture::TurnDamper;
    let model = TurnDamper {
        m: 2.0,
        a: 0.25,
        inertia: 0.5,
        k: 0.1,
    };
    let mut expected = [0.0; 5];
    model.state_derivative(&[0.0, 0.0, 0.0, 1.0, 0.5], &mut expected);
    let eq = TurnDamper::equations();
    let energy = omni::core::algebra::Printer::new(&eq.spec().symbols)
        .print(eq.energy(), omni::core::algebra::Format::Ascii);
    let printed = String::from_utf8(out.stdout).expect("UTF-8");
    assert_eq!(printed, format!("my-sleigh {expected:?}\nE = {energy}\n"));

    // What the binary is built from: the normal dependencies, proc macros (which run in the
    // compiler, not in the binary) left out.
    let tree = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "-e", "normal,no-proc-macro"])
        .args(["--prefix", "none", "--format", "{p}"])
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .current_dir(&dir)
        .output()
        .expect("cargo tree runs");
    assert!(
        tree.status.success(),
        "{}",
        String::from_utf8_lossy(&tree.stderr)
    );
    let names: std::collections::BTreeSet<String> = String::from_utf8(tree.stdout)
        .expect("UTF-8")
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect();
    for needed in ["my-vehicle", "omni", "omni-core", "nalgebra"] {
        assert!(names.contains(needed), "{needed} missing from {names:?}");
    }
    for banned in ["clap", "serde_json", "omni-derive"] {
        assert!(!names.contains(banned), "{banned} in {names:?}");
    }

    // The linked code: the symbol table (nm, from binutils, which `.ci/run` installs) has the
    // run-time reader of the embedded description and nothing of syn, quote or proc-macro2
    // (omni-core still depends on them for its front end; the linker drops what equations()
    // does not reach). Without nm the check cannot run, and that is a failure, not a pass.
    let binary = dir.join("target/debug/my-vehicle");
    match Command::new("nm")
        .args(["-C", "--defined-only"])
        .arg(&binary)
        .output()
    {
        Ok(nm) if nm.status.success() => {
            let symbols = String::from_utf8_lossy(&nm.stdout);
            assert!(
                symbols.contains("omni_core::embedded::read"),
                "the listing is real: the binary reads its embedded description"
            );
            // The compiler folds identical machine code: `RawVec<T>::grow_one` for every T of
            // one size is one function with a name per T, and some of those T are syn's types
            // (the front end's). A name counts as linked syn code only when its address has
            // no name outside syn, quote and proc-macro2.
            let crates = ["syn::", "quote::", "proc_macro2::"];
            let foreign = |name: &str| crates.iter().any(|k| name.contains(k));
            let mut names: std::collections::BTreeMap<&str, Vec<&str>> = Default::default();
            for line in symbols.lines() {
                let mut parts = line.splitn(3, ' ');
                if let (Some(address), Some(_), Some(name)) =
                    (parts.next(), parts.next(), parts.next())
                {
                    names.entry(address).or_default().push(name);
                }
            }
            let hits: Vec<&str> = names
                .values()
                .filter(|at| at.iter().all(|n| foreign(n)))
                .flatten()
                .copied()
                .collect();
            assert!(
                hits.is_empty(),
                "syn, quote or proc-macro2 linked: {:?}",
                &hits[..hits.len().min(5)]
            );
        }
        Ok(nm) => panic!(
            "nm failed on the binary: {}",
            String::from_utf8_lossy(&nm.stderr)
        ),
        Err(e) => panic!("nm (binutils) is needed to check the binary's symbols: {e}"),
    }
}
