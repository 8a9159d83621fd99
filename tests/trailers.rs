//! The constraint structure of the sleigh with a chain of trailers (issue 8): the closure rank
//! of a 20-coordinate chain, certified at a point mod p, and what proves the other models'.

use crate::trailers_fixture::source;
use omni::core::mechanics::ModelSpec;
use omni::NonholonomicModel;
use omni_core::mechanics::constraints::{self, ClosureProof};

fn spec(trailers: usize) -> ModelSpec {
    let input: syn::DeriveInput = syn::parse_str(&source(trailers)).expect("the model parses");
    omni::core::syntax::parse_model(&input)
        .expect("the model is valid")
        .spec
}

#[test]
fn twenty_coordinates_are_bracket_generating() {
    // 17 trailers: brackets up to length 19, certified at a point mod p.
    let spec = spec(17);
    assert_eq!(spec.n(), 20);
    let c = constraints::analyze(&spec);
    assert_eq!(
        (
            c.distribution_rank,
            c.closure_rank,
            c.holonomic,
            c.nonholonomic
        ),
        (2, 20, 0, 18)
    );
    assert_eq!(c.closure_proof, ClosureProof::FullAtPoint);
}

#[test]
fn every_chain_derives_with_a_closure_of_full_rank() {
    for trailers in 0..=4 {
        let eq = omni::core::syntax::equations_from_source(&source(trailers)).expect("derives");
        let c = eq.constraints();
        assert_eq!(c.closure_rank, trailers + 3, "{trailers} trailers");
        assert_eq!((c.holonomic, c.nonholonomic), (0, trailers + 1));
    }
}

#[test]
fn what_proves_the_closure_ranks_of_the_other_models() {
    // The sleigh: rank 3 = n at a point. The omniwheel: rank 5 of 6, the lower bound at a point
    // and the upper bound by an exact rank of the frame with the brackets that close it.
    let sleigh = crate::sleigh_fixture::Sleigh::equations();
    assert_eq!(
        sleigh.constraints().closure_proof,
        ClosureProof::FullAtPoint
    );
    let omni = omni::models::OmniVehicle::equations();
    assert_eq!(omni.constraints().closure_rank, 5);
    assert_eq!(
        omni.constraints().closure_proof,
        ClosureProof::ExactlyClosed
    );
}

/// The built-in trains (`sleigh-train-n`, off-axle hitching): their equations, the straight
/// motion, and the steady turning at a constant hitch angle, a relative equilibrium in the
/// shape coordinate ψ₁.
mod sleigh_train {
    use crate::common::{formula, oracle_agrees, part, snapshot};
    use omni::core::algebra::{Format, RatFunc};
    use omni::core::analysis::{linearize, steady::steady};
    use omni::core::mechanics::{AccelerationOmitted, IntegralKind};
    use omni::models::trains;

    #[test]
    fn one_trailer_agrees_with_the_lagrange_derivation() {
        let eq = trains::one_trailer();
        oracle_agrees(eq);
        // A and F depend on the hitch angle only (the plane's motions are symmetries).
        let shape = omni::core::analysis::shape::closed_shape(eq).expect("closed");
        assert_eq!(shape, [3]);
        snapshot!(
            "family-sleigh-train-1",
            omni::report::text(trains::one_trailer())
        );
    }

    #[test]
    fn straight_motion_of_one_trailer() {
        let eq = trains::one_trailer();
        let lin = linearize(eq, "v = V, omega = 0, psi1 = 0").expect("a steady motion");
        let s = &lin.symbols;
        // State (ψ₁, v, ω): the zero root of the family of straight motions (any V), and a
        // quadratic whose constant term vanishes where steady turning appears (m·a·l = b·m_t·c).
        assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
        let mu = lin.mu;
        let coefficient = |k| RatFunc::from(lin.reduced.coefficient(mu, k));
        assert_eq!(
            &coefficient(0) / &coefficient(2),
            formula(
                s,
                "V^2*(m*a*l - b*m_t*c)/l^2/(I + m*a^2 + b^2*(J + m_t*c^2)/l^2)"
            )
        );
        // Without the trailer's mass and offset (m_t, J, b → 0) the roots are the sleigh's
        // −maV/(I + ma²) and the trailer's kinematic −V/l: the product of the two factors.
        let limit = without(&lin, &["m_t", "J", "b"]);
        assert_eq!(limit, formula(s, "((I + m*a^2)*mu + m*a*V)*(mu + V/l)"));
        snapshot!(
            "family-sleigh-train-1-linearization",
            omni::report::text_linearization(eq, &lin, Format::Unicode, None)
        );
    }

    /// The reduced characteristic polynomial with the named parameters set to zero (the
    /// trailers' masses and offsets: the kinematic limit of a train).
    fn without(lin: &omni::core::analysis::Linearization, names: &[&str]) -> RatFunc {
        let s = &lin.symbols;
        RatFunc::from(lin.reduced.clone())
            .subs(&|v| {
                names
                    .iter()
                    .any(|n| s.var_named(n) == Some(v))
                    .then(RatFunc::zero)
            })
            .expect("a polynomial")
    }

    #[test]
    fn two_trailers_agree_with_the_lagrange_derivation() {
        let eq = trains::two_trailers();
        oracle_agrees(eq);
        let shape = omni::core::analysis::shape::closed_shape(eq).expect("closed");
        assert_eq!(shape, [3, 4]);
        // ν̇ over det A (Cramer) and canonical ν̇ are the same functions: N_k·D = ν̇_k·D·det A
        // with D the canonical denominator (a product of polynomials, no gcd).
        let (nums, den) = eq.acceleration_common().expect("Cramer's form");
        for (n, acc) in nums.iter().zip(eq.acceleration().expect("ν̇ is formed")) {
            assert_eq!(n * acc.denom(), acc.numer() * den);
        }
        // det A has sin ψ₁ sin ψ₂ terms, so the canonical denominator is its norm under
        // sin ↦ −sin (959 terms), not det A (69 terms).
        assert!(den.contains_where(|v| v.role() == omni::core::algebra::Role::Sin));
        assert!(!eq.acceleration().expect("ν̇ is formed")[0]
            .denom()
            .contains_where(|v| v.is_algebraic()));
    }

    /// The mass matrix as the derivation report prints it (the report's search for a measure in
    /// the shape coordinates stops at its size bound on this ν̇: tests/measures.rs). A is the
    /// one the Lagrange derivation gives (`two_trailers_agree_with_the_lagrange_derivation`).
    #[test]
    fn two_trailers_mass_matrix_in_the_report() {
        let eq = trains::two_trailers();
        snapshot!("family-sleigh-train-2-mass-matrix", part(eq, "mass_matrix"));
    }

    /// Two trailers on the tape: without the Jacobian (what `omni simulate` builds for a file
    /// model) the tape is built in well under a second and integrates with the energy kept;
    /// with it, the exact Jacobian of a ν̇ of about 22 000 terms a component (minutes and
    /// gigabytes, once) is refused at the tape's work budget with a typed error.
    #[test]
    fn two_trailers_on_the_tape_without_and_with_the_jacobian() {
        use omni::core::numeric::{Quantity, Tape, TapeError};
        let eq = trains::two_trailers();
        let tape = Tape::without_jacobian(eq).expect("the tape without the Jacobian");
        let bound = tape
            .bind(&[1.0, 0.5, 0.8, 0.3, 1.0, 0.5, 0.2, 0.3])
            .expect("valid parameters");
        let y = [0.0, 0.0, 0.1, 0.2, -0.1, 1.0, 0.3];
        let mut dy = [0.0; 7];
        bound.derivative(&y, &mut dy).expect("finite");
        let mut jac = [0.0; 49];
        assert_eq!(
            bound.eval(Quantity::Jacobian, &y, &mut jac),
            Err(TapeError::NoJacobian)
        );
        match Tape::new(eq) {
            Err(TapeError::Exhausted(e)) => {
                assert!(e.to_string().contains("budget"), "{e}");
            }
            other => panic!(
                "the Jacobian within the budget: {:?}",
                other.map(|t| t.step_count())
            ),
        }
    }

    #[test]
    fn straight_motion_of_two_trailers() {
        let eq = trains::two_trailers();
        let lin = linearize(eq, "v = V, omega = 0, psi1 = 0, psi2 = 0").expect("a steady motion");
        let s = &lin.symbols;
        // State (ψ₁, ψ₂, v, ω): the zero root of the family of straight motions.
        assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
        // Without the trailers' masses and the offsets (m_t, J, b → 0): the sleigh's root and
        // each trailer's kinematic −V/l (ψ̇₁ = ω − Vψ₁/l, ψ̇₂ = Vψ₁/l − Vψ₂/l: triangular).
        let limit = without(&lin, &["m_t", "J", "b"]);
        assert_eq!(limit, formula(s, "((I + m*a^2)*mu + m*a*V)*(mu + V/l)^2"));
        snapshot!(
            "family-sleigh-train-2-linearization",
            omni::report::text_linearization(eq, &lin, Format::Unicode, None)
        );
    }

    /// Three trailers: Cramer's rule for ν̇ would pass its bound (numerators of about 8 000
    /// terms), so ν̇ is not formed, and the rest of the derivation is there: A and F agree with
    /// the Lagrange derivation, the energy integral is proved without A⁻¹, and the straight
    /// motion linearizes.
    #[test]
    fn three_trailers_derive_without_their_acceleration() {
        let spec = trains::sleigh_train(3).build().expect("valid");
        let eq = omni::core::mechanics::derive(&spec).expect("derives");
        assert!(eq.acceleration().is_none());
        assert!(eq.acceleration_common().is_none());
        let why = eq.acceleration_omitted().expect("a reason");
        assert!(matches!(why, AccelerationOmitted::Cramer { .. }), "{why:?}");
        assert!(
            why.to_string().contains("Cramer's rule over det A"),
            "{why}"
        );
        oracle_agrees(&eq);
        let energy = eq
            .first_integrals()
            .iter()
            .find(|i| i.kind == IntegralKind::Energy)
            .expect("the energy integral, proved without ν̇");
        assert!(energy.derivative.is_zero());
        assert_eq!(energy.expr, *eq.energy());
        let lin = linearize(&eq, "v = V, omega = 0, psi1 = 0, psi2 = 0, psi3 = 0")
            .expect("a steady motion");
        assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
        // The kinematic limit of each trailer, as for two: (μ + V/l)³ times the sleigh's root.
        let s = &lin.symbols;
        let limit = without(&lin, &["m_t", "J", "b"]);
        assert_eq!(limit, formula(s, "((I + m*a^2)*mu + m*a*V)*(mu + V/l)^3"));
        // What needs ν̇ says so: the tape and the report.
        let tape = omni::core::numeric::Tape::new(&eq).expect_err("no ν̇ to compile");
        assert!(tape.to_string().contains("ν̇ = A⁻¹F not formed"), "{tape}");
        let doc = omni::report::derivation::document(&eq);
        let section = doc
            .section("acceleration")
            .expect("the acceleration section");
        let text = omni::report::text::section(&doc, section);
        assert!(text.contains("ν̇ = A⁻¹F not formed"), "{text}");
    }

    /// Four trailers off the axle: the report is written, with L* = ½νᵀAν. The display's search
    /// for that form once divided two entries of about 10⁵ terms and asked for a product of
    /// 685 GB (an abort); it now sees c = 1 without the quotient and runs any quotient within a
    /// budget of its own (`report::display::QUADRATIC_WORK`), past which the expression is shown
    /// expanded.
    #[test]
    fn four_trailers_off_the_axle_are_reported() {
        let spec = trains::sleigh_train(4).build().expect("valid");
        let eq = omni::core::mechanics::derive(&spec).expect("derives");
        let text = omni::report::text(&eq);
        assert!(text.contains("\nL* = ½νᵀAν\n"), "L* as a quadratic form");
        assert!(
            text.contains("energy h = Σ q̇ ∂L/∂q̇ − L = ½νᵀAν"),
            "h as one"
        );
        let json = omni::report::json_model(&eq);
        let lagrangian = json["lagrangian"].as_str().expect("L* in the JSON");
        assert!(lagrangian.contains("psi4"), "L* in full");
    }

    /// Four trailers hitched on the axle (b = 0, the standard n-trailer system): the map has
    /// 2n + 3 terms (vᵢ = v cos ψ₁ ⋯ cos ψᵢ is one monomial), A is diagonal with n + 5 terms in
    /// A_vv (the trailers' inertia loads v only: ωᵢ = vᵢ₋₁ sin ψᵢ / l), ν̇ is formed, A and F
    /// agree with the Lagrange derivation, and without the trailers' masses the straight
    /// motion has the sleigh's root and each trailer's kinematic −V/l.
    #[test]
    fn four_trailers_on_the_axle() {
        let spec = trains::sleigh_train_on_axle(4).build().expect("valid");
        assert_eq!(spec.name, "sleigh-train-on-axle-4");
        let map_terms: usize = (0..spec.n())
            .flat_map(|i| (0..spec.m()).map(move |a| (i, a)))
            .map(|(i, a)| spec.map[(i, a)].numer().len())
            .sum();
        assert_eq!(map_terms, 2 * 4 + 3);
        let eq = omni::core::mechanics::derive(&spec).expect("derives");
        oracle_agrees(&eq);
        let a = eq.mass_matrix();
        assert!(a[(0, 1)].is_zero() && a[(1, 0)].is_zero());
        assert_eq!(a[(0, 0)].numer().len(), 4 + 5);
        assert_eq!(a[(1, 1)], formula(&eq.spec().symbols, "I + m*a^2"));
        assert!(eq.acceleration().is_some());
        let lin = linearize(
            &eq,
            "v = V, omega = 0, psi1 = 0, psi2 = 0, psi3 = 0, psi4 = 0",
        )
        .expect("a steady motion");
        assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
        let s = &lin.symbols;
        let limit = without(&lin, &["m_t", "J"]);
        assert_eq!(limit, formula(s, "((I + m*a^2)*mu + m*a*V)*(mu + V/l)^4"));
    }

    #[test]
    fn steady_turning_at_a_constant_hitch_angle() {
        let eq = trains::one_trailer();
        // Steady turning needs the pin force that turns the tractor (ma/b) to be the one the
        // trailer needs (m_t c/l): m·a·l = b·m_t·c (the constant term above).
        let st = steady(eq, "", "a = b*m_t*c/(m*l)").expect("solved");
        let s = &st.symbols;
        let (omega, psi) = (s.var_named("omega").unwrap(), s.var_named("psi1").unwrap());
        let turning = st
            .families
            .iter()
            .find(|f| f.free.contains(&omega) && f.free.contains(&psi))
            .expect("a two-parameter family of turnings");
        // The instantaneous centre is on both blades' normals: v/ω = (l + b cos ψ)/sin ψ.
        let v = &turning.point[0];
        assert_eq!(
            v * &formula(s, "sin(psi1)"),
            formula(s, "omega*(l + b*cos(psi1))")
        );
        let lin = st.linearize(eq, turning).expect("a relative equilibrium");
        // The family is two-dimensional (ψ₁, ω): two zero roots, both from the kernel.
        assert_eq!((lin.zero_roots, lin.kernel_dimension), (2, 2));
        snapshot!(
            "family-sleigh-train-1-turning",
            omni::report::text_linearization(eq, &lin, Format::Unicode, None)
        );
        // Straight motion is a family of its own: ψ₁ = 0, ω = 0, v free.
        let v_var = s.var_named("v").unwrap();
        assert!(st.families.iter().any(|f| f.free == [v_var]
            && f.shape[0].cos == RatFunc::one()
            && f.shape[0].sin.is_zero()));
    }

    /// Without a relation among the parameters the system in (v, ω, cos ψ₁, sin ψ₁) needed
    /// resultants of equations of 29 and 22 terms in nine symbols (a 9 × 9 Sylvester matrix,
    /// minutes each), and then ended in `TooHard`: its equations had sin² ψ₁ where the circle
    /// makes them equations in cos ψ₁. The solver now keeps every equation modulo the circle,
    /// and divides a relation among the parameters by its factors known nonzero. The families:
    /// rest at every hitch angle, straight motion ahead and backwards with the trailer in line
    /// (ψ₁ = 0) or folded back (ψ₁ = π), and steady turning only where m·a·l = b·m_t·c.
    #[test]
    fn steady_motions_of_one_trailer_are_found_without_a_relation() {
        use std::time::Duration;
        // Generous for a debug build on a loaded machine; the release binary takes 0.1 s.
        const HANG: Duration = Duration::from_secs(120);
        let (send, receive) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = send.send(steady(trains::one_trailer(), "", ""));
        });
        let st = match receive.recv_timeout(HANG) {
            Ok(r) => r.expect("solved"),
            Err(_) => panic!("omni steady sleigh-train-1 did not end in {HANG:?}"),
        };
        let s = &st.symbols;
        let (v, omega) = (s.var_named("v").unwrap(), s.var_named("omega").unwrap());
        for cos in [RatFunc::one(), -&RatFunc::one()] {
            assert!(
                st.families.iter().any(|f| f.free == [v]
                    && f.relations.is_empty()
                    && f.shape[0].cos == cos
                    && f.shape[0].sin.is_zero()),
                "straight motion at cos ψ₁ = {cos:?}"
            );
        }
        // Turning needs the relation: a = b·m_t·c/(m·l).
        let a = s.var_named("a").unwrap();
        let turning = st
            .families
            .iter()
            .find(|f| f.free.contains(&omega) && f.implicit_relations.is_empty())
            .filter(|f| f.shape[0].sin != RatFunc::zero())
            .expect("a family of turnings");
        assert_eq!(turning.relations, [(a, formula(s, "b*m_t*c/(m*l)"))]);
        // Every family is a steady motion: F vanishes at its point, which `linearize` checks
        // (a family with an implicit relation is only a steady motion on it, unchecked there).
        for f in st
            .families
            .iter()
            .filter(|f| f.implicit_relations.is_empty())
        {
            st.linearize(trains::one_trailer(), f)
                .expect("a steady motion");
        }
    }
}
