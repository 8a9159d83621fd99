//! §1 of the paper: the free omniwheel vehicle. Every derived object is snapshotted in Unicode
//! and compared exactly with the printed formula, transcribed as printed. Where the print
//! differs from the derivation, the test asserts both the derived form and the difference.

use crate::common::{formula, matrix, part, snapshot};
use omni::core::algebra::Sign;
use omni::core::algebra::{Format, Matrix, Printer, RatFunc};
use omni::models::OmniVehicle;
use omni::{Equations, NonholonomicModel};
use omni_core::mechanics::{lagrange, IntegralKind, SpecBuilder};

fn eq() -> &'static Equations {
    OmniVehicle::equations()
}

fn u(e: &RatFunc) -> String {
    Printer::new(&eq().spec.symbols).print(e, Format::Unicode)
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec.symbols, text)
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
    let printed = matrix(
        &eq().spec.symbols,
        &[
            &["1 + lambda^2", "0", "-rho*lambda^2"],
            &["0", "1 + 2*lambda^2", "0"],
            &["-rho*lambda^2", "0", "1 + (2*sigma^2 + rho^2)*lambda^2"],
        ],
    );
    assert_eq!(eq().mass_matrix, printed);
}

#[test]
fn mass_matrix_is_identity_plus_lambda_squared_xi_transpose_xi() {
    // "the matrix A is equal to E + λ²ΞᵀΞ"
    let s = &eq().spec.symbols;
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
    assert_eq!(eq().mass_matrix, expected);
}

#[test]
fn p_functions_as_printed() {
    let printed = [
        "R*(p_x*cos(theta) + p_y*sin(theta)) - p_chi2",
        "R*(-p_x*sin(theta) + p_y*cos(theta)) + p_chi1 - p_chi3",
        "p_theta/Lambda + p_chi1*sigma + p_chi2*rho + p_chi3*sigma",
    ];
    for (a, t) in printed.iter().enumerate() {
        assert_eq!(eq().p_functions[a], f(t), "P{}", a + 1);
    }
}

#[test]
fn formal_brackets_as_printed() {
    let b = &eq().brackets;
    assert!(b[(0, 1)].is_zero(), "{{P1, P2}} = 0");
    assert_eq!(b[(0, 2)], f("R/Lambda*(-p_x*sin(theta) + p_y*cos(theta))"));
    assert_eq!(b[(1, 2)], f("R/Lambda*(-p_x*cos(theta) - p_y*sin(theta))"));
    for a in 0..3 {
        for c in 0..3 {
            assert_eq!(b[(a, c)], -&b[(c, a)], "antisymmetry");
        }
    }
}

#[test]
fn momenta_and_starred_brackets_as_printed() {
    let e = eq();
    assert_eq!(
        e.momenta[0],
        f("M*R*(cos(theta)*nu1 - sin(theta)*nu2)"),
        "p_x*"
    );
    assert_eq!(
        e.momenta[1],
        f("M*R*(sin(theta)*nu1 + cos(theta)*nu2)"),
        "p_y*"
    );
    assert_eq!(e.brackets_star[(0, 2)], f("M*R^2/Lambda*nu2"));
    assert_eq!(e.brackets_star[(1, 2)], f("-M*R^2/Lambda*nu1"));
    assert!(e.brackets_star[(0, 1)].is_zero());
}

#[test]
fn lagrangian_brackets_vanish() {
    // "Note that {P_α, L*} = 0."
    assert!(eq().lagrangian_brackets.iter().all(|e| e.is_zero()));
}

#[test]
fn dynamic_equations_as_printed() {
    // d/dt ∂T*/∂ν₁ = MR²/Λ ν₂ν₃, d/dt ∂T*/∂ν₂ = −MR²/Λ ν₁ν₃, d/dt ∂T*/∂ν₃ = 0.
    let e = eq();
    let printed = ["M*R^2/Lambda*nu2*nu3", "-M*R^2/Lambda*nu1*nu3", "0"];
    for (a, t) in printed.iter().enumerate() {
        let p = e.lagrangian.diff_var(e.spec.nu(a));
        assert_eq!(e.time_derivative(&p), f(t), "d/dt ∂T*/∂ν{}", a + 1);
    }
}

#[test]
fn equation_3_as_printed() {
    // A ν̇ = Λ⁻¹ a, a = (ν₂ν₃, −ν₁ν₃, 0)ᵀ.
    let printed = ["nu2*nu3/Lambda", "-nu1*nu3/Lambda", "0"];
    let got: Vec<RatFunc> = printed.iter().map(|t| f(t)).collect();
    assert_eq!(eq().rhs, got);
}

#[test]
fn first_integrals_and_invariant_measure_as_printed() {
    let e = eq();
    // Energy T* ≡ const, with MR² νᵀAν = 2h: the ellipsoid of the paper.
    let energy = e
        .first_integrals
        .iter()
        .find(|i| i.kind == IntegralKind::Energy)
        .expect("energy integral found");
    let nu: Vec<RatFunc> = (0..3).map(|a| RatFunc::var(e.spec.nu(a))).collect();
    let anu = e.mass_matrix.mul_vec(&nu);
    let quad = nu
        .iter()
        .zip(&anu)
        .fold(RatFunc::zero(), |acc, (x, y)| &acc + &(x * y));
    assert_eq!(&energy.expr * &RatFunc::int(2), &f("M*R^2") * &quad);
    // The linear integral ∂T*/∂ν₃ = MR²(A₃ν₃ − κA₃ν₁), κA₃ = ρλ².
    let linear: Vec<_> = e
        .first_integrals
        .iter()
        .filter(|i| i.kind == IntegralKind::Linear)
        .collect();
    assert_eq!(linear.len(), 1, "exactly one linear integral");
    let a3 = "(1 + (2*sigma^2 + rho^2)*lambda^2)";
    assert_eq!(
        linear[0].expr,
        f(&format!("M*R^2*({a3}*nu3 - rho*lambda^2*nu1)"))
    );
    assert!(linear[0].derivative.is_zero());
    // The invariant measure dν₁∧dν₂∧dν₃/|ν₃|.
    let m = e
        .invariant_measure
        .as_ref()
        .expect("invariant measure found");
    assert_eq!(
        m.exponents,
        vec![RatFunc::zero(), RatFunc::zero(), RatFunc::int(-1)]
    );
    assert_eq!(m.free_directions, 0);
    assert!(m.divergence.is_zero());
}

#[test]
fn projection_on_the_plane_nu1_zero_differs_from_print() {
    // On the level k of the linear integral, ν₁ = (A₃ν₃ − k)/(κA₃). The paper prints
    //   A₂ν̇₂ = −Λ⁻¹ ((A₃ν₃ − k)/(κA₃)) ν₃,   (κA₃ + A₁/κ) ν̇₃ = Λ⁻¹ ν₂ν₃.
    // The first holds. For the second, the integral gives ν̇₁ = ν̇₃/κ, and the first row of
    // eq. (3), A₁ν̇₁ − κA₃ν̇₃ = Λ⁻¹ν₂ν₃, gives the coefficient A₁/κ − κA₃ (positive, a
    // principal minor over κA₃): the printed "+" is a sign error.
    let e = eq();
    let a = &e.mass_matrix;
    let (a1, a3, ka3) = (&a[(0, 0)], &a[(2, 2)], -&a[(0, 2)]);
    let kappa = &ka3 / a3;
    // ν̇₁ = ν̇₃/κ from the third row (−κA₃ν̇₁ + A₃ν̇₃ = 0).
    let third = &(&(-&ka3) / &kappa) + a3;
    assert!(third.is_zero(), "row 3 gives ν̇₁ = ν̇₃/κ");
    let derived = &(a1 / &kappa) + &a[(0, 2)];
    let printed = &ka3 + &(a1 / &kappa);
    assert_eq!(derived, &(a1 / &kappa) - &ka3);
    assert_ne!(
        derived, printed,
        "the printed coefficient κA₃ + A₁/κ is not the derived one"
    );
    snapshot!(
        "section1-projection-coefficient",
        format!("derived: {}\nprinted: {}", u(&derived), u(&printed))
    );
}

#[test]
fn constraint_structure_as_stated() {
    // "The sum of the first and third equations in (1) can be integrated ... The remaining two
    // constraints are nonholonomic."
    let c = &eq().constraints;
    assert_eq!(c.integrable.len(), 1);
    let ic = &c.integrable[0];
    assert_eq!(
        ic.coefficients,
        vec![RatFunc::one(), RatFunc::zero(), RatFunc::one()]
    );
    assert_eq!(
        ic.integral.clone().expect("constant coefficients"),
        f("chi1 + chi3 - 2*Lambda*sigma*theta")
    );
    assert_eq!((c.closure_rank, c.holonomic, c.nonholonomic), (5, 1, 2));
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
    assert_eq!(b.mass_matrix, eq().mass_matrix);
    assert_eq!(b.rhs, eq().rhs);
    assert_eq!(b.brackets_star, eq().brackets_star);
}

#[test]
fn equation_1_sign_of_nu1_differs_from_xi() {
    // Eq. (1) prints χ̇₂ = ν₁ + (δ₂ − Δ)θ̇, i.e. the row (1, 0, ρ); the printed Ξ has (−1, 0, ρ).
    // The printed A (A₁₃ = −ρλ²) and P₁ (… − p₂) follow Ξ; eq. (1) as printed gives A₁₃ = +ρλ².
    let as_printed_in_1 = variant(["1", "0", "rho"], "dot(chi3)^2");
    assert_eq!(as_printed_in_1.mass_matrix[(0, 2)], f("rho*lambda^2"));
    assert_ne!(as_printed_in_1.mass_matrix, eq().mass_matrix);
}

#[test]
fn kinetic_energy_as_printed_is_not_the_one_of_the_printed_mass_matrix() {
    // The paper prints 2T = … + J(χ̇₁² + χ̇₂² + χ̇₃): the last velocity without its square. As
    // printed, T is not homogeneous quadratic and its mass matrix is not the printed
    // A = E + λ²ΞᵀΞ: A₂₂ becomes 1 + λ² (not 1 + 2λ²) and A₃₃ loses σ²λ². With the square, the
    // derivation reproduces the printed A (see `mass_matrix_as_printed`): omni's model squares it.
    let printed = variant(["-1", "0", "rho"], "dot(chi3)");
    assert_ne!(printed.mass_matrix, eq().mass_matrix);
    assert_eq!(printed.mass_matrix[(1, 1)], f("1 + lambda^2"));
    assert_eq!(
        printed.mass_matrix[(2, 2)],
        f("1 + (sigma^2 + rho^2)*lambda^2")
    );
}

#[test]
fn tatarinov_and_lagrange_multipliers_agree() {
    let spec = &eq().spec;
    let (a, rhs) = lagrange::mass_matrix_and_rhs(spec);
    assert_eq!(a, eq().mass_matrix);
    assert_eq!(rhs, eq().rhs);
}
