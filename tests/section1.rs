//! §1 of the paper: the free omniwheel vehicle. Every derived object is snapshotted in Unicode;
//! each printed formula is a claim of `claims/omniwheel-paper.claims`, decided here by the
//! verifier's library (the code of `omni verify`) and its verdict asserted. What no claim covers
//! (A = E + λ²ΞᵀΞ, the constraint structure, the integrals being found, the projected equations
//! derived here from the model, the printed variants of Ξ and T) is checked directly.

use crate::common::{claim, claim_differs, formula, matrix, part, snapshot};
use omni::core::algebra::{Format, Matrix, Printer, RatFunc, Sign, SymbolKind};
use omni::models::OmniVehicle;
use omni::verify::Verdict::{Agrees, Differs};
use omni::{Equations, NonholonomicModel};
use omni_core::mechanics::{lagrange, IntegralKind, SpecBuilder};

fn eq() -> &'static Equations {
    OmniVehicle::equations()
}

fn u(e: &RatFunc) -> String {
    Printer::new(&eq().spec().symbols).print(e, Format::Unicode)
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec().symbols, text)
}

#[test]
fn snapshots_of_every_derived_object() {
    // Each object as the report shows it (one renderer for the report and the snapshots).
    let e = eq();
    snapshot!("section1-lagrangian", part(e, "lagrangian"));
    snapshot!("section1-mass-matrix", part(e, "mass_matrix"));
    snapshot!("section1-p-functions", part(e, "p_functions"));
    snapshot!("section1-momenta-star", part(e, "momenta"));
    snapshot!("section1-brackets-formal", part(e, "formal_brackets"));
    snapshot!("section1-brackets-star", part(e, "brackets"));
    snapshot!(
        "section1-lagrangian-brackets",
        part(e, "lagrangian_brackets")
    );
    snapshot!("section1-rhs", part(e, "rhs"));
    snapshot!("section1-acceleration", part(e, "acceleration"));
    snapshot!("section1-energy", part(e, "energy"));
    snapshot!("section1-report", omni::report::text(e));
}

#[test]
fn mass_matrix_as_printed() {
    // A = ((1+λ², 0, −ρλ²), (0, 1+2λ², 0), (−ρλ², 0, 1+(2σ²+ρ²)λ²)), after eq. (3).
    claim("S1.A", Agrees);
}

#[test]
fn mass_matrix_is_identity_plus_lambda_squared_xi_transpose_xi() {
    // "the matrix A is equal to E + λ²ΞᵀΞ" (no claim: the print has no formula to transcribe
    // in the claims syntax).
    let s = &eq().spec().symbols;
    let xi = matrix(
        s,
        &[
            &["0", "1", "sigma"],
            &["-1", "0", "rho"],
            &["0", "-1", "sigma"],
        ],
    );
    let l2 = formula(s, "lambda^2");
    let a = Matrix::identity(3);
    let xtx = xi.transpose().mul(&xi);
    let expected = Matrix::from_fn(3, 3, |i, j| &a[(i, j)] + &(&l2 * &xtx[(i, j)]));
    assert_eq!(*eq().mass_matrix(), expected);
}

#[test]
fn p_functions_as_printed() {
    claim("S1.P", Agrees);
}

#[test]
fn formal_brackets_as_printed() {
    claim("S1.brackets", Agrees);
    // The lower half is the upper one's negative (the claim reads the upper half).
    let b = &eq().brackets();
    for a in 0..3 {
        for c in 0..3 {
            assert_eq!(b[(a, c)], -&b[(c, a)], "antisymmetry");
        }
    }
}

#[test]
fn momenta_and_starred_brackets_as_printed() {
    claim("S1.momenta", Agrees);
    claim("S1.brackets-star", Agrees);
}

#[test]
fn lagrangian_brackets_vanish() {
    // "Note that {P_α, L*} = 0."
    claim("S1.bracket-L", Agrees);
}

#[test]
fn dynamic_equations_as_printed() {
    // d/dt ∂T*/∂ν₁ = MR²/Λ ν₂ν₃, d/dt ∂T*/∂ν₂ = −MR²/Λ ν₁ν₃, d/dt ∂T*/∂ν₃ = 0.
    claim("S1.dynamic-equations", Agrees);
}

#[test]
fn equation_3_as_printed() {
    // A ν̇ = Λ⁻¹ a, a = (ν₂ν₃, −ν₁ν₃, 0)ᵀ.
    claim("S1.eq3", Agrees);
}

#[test]
fn pseudovelocity_nu3_is_printed_without_its_dot() {
    // "Let ν₃ = Λθ be velocity": the map (2) has θ̇ = ν₃/Λ.
    claim_differs("S1.nu3-definition", "lost dot");
}

#[test]
fn first_integrals_and_invariant_measure_as_printed() {
    // The energy (the ellipsoid MR²νᵀAν = 2h) and the linear integral MR²(A₃ν₃ − κA₃ν₁) as
    // printed, and the density |ν₃|⁻¹ of the measure.
    claim("S1.integrals", Agrees);
    claim("S1.measure", Agrees);
    // Beyond the print: the linear integral is found (exactly one, proved constant), not
    // assumed, and the measure's exponents are unique.
    let e = eq();
    let linear: Vec<_> = e
        .first_integrals()
        .iter()
        .filter(|i| i.kind == IntegralKind::Linear)
        .collect();
    assert_eq!(linear.len(), 1, "exactly one linear integral");
    assert!(linear[0].derivative.is_zero());
    let m = e.invariant_measure().expect("invariant measure found");
    assert_eq!(m.free_directions, 0);
    assert!(m.divergence.is_zero());
}

#[test]
fn projection_on_the_plane_nu1_zero_derived_from_the_model() {
    // The paper prints, on the level k of the linear integral,
    //   A₂ν̇₂ = −Λ⁻¹ ((A₃ν₃ − k)/(κA₃)) ν₃,   (κA₃ + A₁/κ) ν̇₃ = Λ⁻¹ ν₂ν₃.
    // The verifier: the first holds, the second needs a minus before κA₃.
    let k = claim_differs("S1.projection", "minus before `kappa*A3`");
    assert!(
        k.evidence.starts_with("equations 2 are not identities"),
        "{}",
        k.evidence
    );
    // The same derived here from the model alone: ν₁ solved from the derived linear integral
    // on its level MR²k, substituted into the derived ν̇ = A⁻¹F.
    let e = eq();
    let mut s = e.spec().symbols.clone();
    let ki = s.add("k", SymbolKind::Other, Sign::Real);
    let level = RatFunc::var(s.var(ki));
    let nu1 = e.spec().nu(0);
    let integral = &e
        .first_integrals()
        .iter()
        .find(|i| i.kind == IntegralKind::Linear)
        .expect("the linear integral is found")
        .expr;
    let a = integral.diff_var(nu1);
    assert!(a.diff_var(nu1).is_zero(), "linear in ν₁");
    let b = integral - &(&a * &RatFunc::var(nu1));
    let nu1_on_level = &(&(&formula(&s, "M*R^2") * &level) - &b) / &a;
    let on_level = |x: &RatFunc| {
        x.subs(&|v| (v == nu1).then(|| nu1_on_level.clone()))
            .expect("κA₃ ≠ 0")
    };
    let acc: Vec<RatFunc> = e
        .acceleration()
        .expect("ν̇ is formed")
        .iter()
        .map(on_level)
        .collect();
    let (a1, a2, a3, ka3) = (
        "(1 + lambda^2)",
        "(1 + 2*lambda^2)",
        "(1 + (2*sigma^2 + rho^2)*lambda^2)",
        "(rho*lambda^2)",
    );
    let kappa = format!("({ka3}/{a3})");
    let g = |t: &str| formula(&s, t);
    assert_eq!(nu1_on_level, g(&format!("({a3}*nu3 - k)/{ka3}")));
    // The motion stays on the level: ν̇₁ = d/dt ((A₃ν₃ − k)/(κA₃)) = ν̇₃/κ.
    assert_eq!(acc[0], &acc[2] / &g(&kappa));
    // The first printed equation holds on the level.
    assert_eq!(
        &g(a2) * &acc[1],
        g(&format!("-1/Lambda*(({a3}*nu3 - k)/{ka3})*nu3"))
    );
    // The second does not; with A₁/κ − κA₃ = (A₁A₃ − κ²A₃²)/(κA₃) it does.
    let rhs = g("nu2*nu3/Lambda");
    assert_ne!(&g(&format!("({ka3} + {a1}/{kappa})")) * &acc[2], rhs);
    assert_eq!(&g(&format!("({a1}/{kappa} - {ka3})")) * &acc[2], rhs);
    let a = e.mass_matrix();
    let (a1, a3, ka3) = (&a[(0, 0)], &a[(2, 2)], -&a[(0, 2)]);
    let kappa = &ka3 / a3;
    let derived = &(a1 / &kappa) - &ka3;
    let printed = &ka3 + &(a1 / &kappa);
    snapshot!(
        "section1-projection-coefficient",
        format!("derived: {}\nprinted: {}", u(&derived), u(&printed))
    );
}

#[test]
fn constraint_structure_as_stated() {
    // "The sum of the first and third equations in (1) can be integrated ... The remaining two
    // constraints are nonholonomic."
    claim("S1.holonomic-sum", Agrees);
    claim("S1.nonholonomic", Agrees);
    // The integral of the sum and the rank of the Lie closure (no claim of the paper).
    let c = &eq().constraints();
    assert_eq!(c.integrable.len(), 1);
    assert_eq!(
        c.integrable[0]
            .integral
            .clone()
            .expect("constant coefficients"),
        f("chi1 + chi3 - 2*Lambda*sigma*theta")
    );
    assert_eq!((c.closure_rank, c.holonomic, c.nonholonomic), (5, 1, 2));
}

#[test]
fn free_rectilinear_motions_and_the_regular_triangle() {
    // Stable for ν₂ < 0, not for ν₂ > 0 (ρ > 0); the regular triangle's "globally
    // asymptotically stable" is a Jordan block of the zero root (docs/paper.md, §1).
    claim("S1.free-stability", Agrees);
    let k = claim("S1.regular-triangle", Differs);
    assert!(k.evidence.contains("Jordan block"), "{}", k.evidence);
}

/// The omniwheel spec with a chosen Ξ and kinetic energy, built without the macro.
fn variant(xi_row2: [&str; 3], chi3_term: &str) -> Equations {
    let spec = SpecBuilder::new("omniwheel-variant")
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
            &[&["0", "1", "sigma"], &xi_row2, &["0", "-1", "sigma"]],
        )
        .define("I_S", "Lambda^2*M*R^2")
        .define("J", "lambda^2*M*R^2")
        .kinetic_energy(&format!(
            "(M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2 + J*(dot(chi1)^2 + dot(chi2)^2 + {chi3_term}))/2"
        ))
        .normalize("M*R^2")
        .build()
        .expect("valid spec");
    omni::core::mechanics::derive(&spec).expect("derives")
}

#[test]
fn builder_and_derive_agree() {
    // The same model through the builder and through the macro: the same equations.
    let b = variant(["-1", "0", "rho"], "dot(chi3)^2");
    assert_eq!(b.mass_matrix(), eq().mass_matrix());
    assert_eq!(b.rhs(), eq().rhs());
    assert_eq!(b.brackets_star(), eq().brackets_star());
}

#[test]
fn equation_1_sign_of_nu1_differs_from_xi() {
    claim_differs("S1.constraints-eq1", "a minus before `nu1`");
    // Eq. (1) prints χ̇₂ = ν₁ + (δ₂ − Δ)θ̇, i.e. the row (1, 0, ρ); the printed Ξ has (−1, 0, ρ).
    // The printed A (A₁₃ = −ρλ²) and P₁ (… − p₂) follow Ξ; eq. (1) as printed gives A₁₃ = +ρλ².
    let as_printed_in_1 = variant(["1", "0", "rho"], "dot(chi3)^2");
    assert_eq!(as_printed_in_1.mass_matrix()[(0, 2)], f("rho*lambda^2"));
    assert_ne!(as_printed_in_1.mass_matrix(), eq().mass_matrix());
}

#[test]
fn kinetic_energy_as_printed_is_not_the_one_of_the_printed_mass_matrix() {
    // The paper prints 2T = … + J(χ̇₁² + χ̇₂² + χ̇₃): the last velocity without its square. As
    // printed, T is not homogeneous quadratic and its mass matrix is not the printed
    // A = E + λ²ΞᵀΞ: A₂₂ becomes 1 + λ² (not 1 + 2λ²) and A₃₃ loses σ²λ². With the square, the
    // derivation reproduces the printed A (see `mass_matrix_as_printed`): omni's model squares it.
    claim_differs("S1.kinetic-energy", "exponent 2 added to `dot(chi3)`");
    let printed = variant(["-1", "0", "rho"], "dot(chi3)");
    assert_ne!(printed.mass_matrix(), eq().mass_matrix());
    assert_eq!(printed.mass_matrix()[(1, 1)], f("1 + lambda^2"));
    assert_eq!(
        printed.mass_matrix()[(2, 2)],
        f("1 + (sigma^2 + rho^2)*lambda^2")
    );
}

#[test]
fn tatarinov_and_lagrange_multipliers_agree() {
    let spec = &eq().spec();
    let (a, rhs) = lagrange::mass_matrix_and_rhs(spec);
    assert_eq!(&a, eq().mass_matrix());
    assert_eq!(rhs, eq().rhs());
}
