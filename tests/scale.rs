//! Scale-free numerical tests (issue 21, item 3): every comparison of a float with zero — the
//! stability label, the singularity of A, the Hopf point's steady check and its eigenvalue on
//! the axis, the cycle's section and tolerances, the ODE driver's end and event times — is
//! relative to the size of the quantities involved. The same problem written in another unit
//! (of mass, of length, of time: a factor Λ from 10⁻³⁰⁰ to 10³⁰⁰ where f64 represents the
//! state) gets the same verdict; where f64 cannot represent a quantity the answer is a clear
//! refusal, never a verdict of the rounding.

use omni::core::analysis::taylor::TaylorAt;
use omni::core::numeric::ode::{Event, FnSystem, Options, Output, Problem};
use omni::models::ChaplyginSleigh;
use omni::nalgebra::{Complex, DMatrix, Vector2, Vector3};
use omni::numeric::cycle::{find_cycle, CycleSetup};
use omni::numeric::eigen::{eigenvalues, generalized_eigenvalues, stability, Stability};
use omni::numeric::hopf::{first_lyapunov, HopfError};
use omni::simulate::{simulate, MethodName, SimulateRequest};
use omni::NonholonomicModel;

/// Factors from 10⁻³⁰⁰ to 10³⁰⁰.
const SCALES: [f64; 7] = [1e-300, 1e-150, 1e-6, 1.0, 1e6, 1e150, 1e300];

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

#[test]
fn stability_labels_do_not_depend_on_the_unit_of_time() {
    let c = |re: f64, im: f64| Complex::new(re, im);
    let spectra = [
        (
            vec![c(-1.0, 2.0), c(-1.0, -2.0), c(-3.0, 0.0)],
            Stability::AsymptoticallyStable,
        ),
        (vec![c(0.5, 0.0), c(-1.0, 0.0)], Stability::Unstable),
        (
            vec![c(0.0, 1.0), c(0.0, -1.0), c(-1.0, 0.0)],
            Stability::Critical,
        ),
        // A slow stable mode beside a fast one: 10⁻⁶ of the fast one's size is well off the
        // axis (the tolerance is 10⁻⁹ of the spectrum).
        (
            vec![c(-1e-6, 0.0), c(-1.0, 0.0)],
            Stability::AsymptoticallyStable,
        ),
    ];
    for (spectrum, label) in &spectra {
        for s in SCALES {
            let scaled: Vec<_> = spectrum.iter().map(|z| z * s).collect();
            assert_eq!(stability(&scaled), *label, "{spectrum:?} × {s:e}");
        }
    }
}

#[test]
fn eigenvalues_scale_with_the_matrix() {
    let m = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.5, -2.0, -1.0, 0.0, 0.3, 0.1, -3.0]);
    let unit = eigenvalues(&m).expect("eigenvalues");
    for s in SCALES {
        let scaled = eigenvalues(&(&m * s)).expect("eigenvalues of the scaled matrix");
        for (a, b) in unit.iter().zip(&scaled) {
            assert!(
                close(a.re * s, b.re, 1e-12) && close(a.im * s, b.im, 1e-12),
                "{a} × {s:e} against {b}"
            );
        }
        assert_eq!(stability(&scaled), Stability::AsymptoticallyStable);
    }
}

/// A of any size: A and B in one unit of mass (both × Λ) have the eigenvalues of A⁻¹B, and
/// A = diag(m, I sin²θ) at θ = 10⁻⁸ is well conditioned, not singular.
#[test]
fn the_mass_matrix_is_singular_only_relative_to_its_rows() {
    let a = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 3.0]);
    let b = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, -2.0, -0.5]);
    let unit = generalized_eigenvalues(&a, &b).expect("unit scale");
    for s in SCALES {
        let scaled = generalized_eigenvalues(&(&a * s), &(&b * s))
            .unwrap_or_else(|e| panic!("A, B × {s:e}: {e}"));
        for (x, y) in unit.iter().zip(&scaled) {
            assert!(close(x.re, y.re, 1e-12) && close(x.im, y.im, 1e-12));
        }
    }
    let sin2 = 1e-8_f64.sin().powi(2);
    let diag = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, sin2]);
    let got = generalized_eigenvalues(&diag, &DMatrix::identity(2, 2)).expect("not singular");
    assert!(got.iter().any(|z| close(z.re, 1.0 / sin2, 1e-12)));
    // Dependent rows are singular at every scale.
    let dependent = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    for s in SCALES {
        assert!(
            generalized_eigenvalues(&(&dependent * s), &b).is_err(),
            "{s:e}"
        );
    }
}

/// The generated code's checked path: the sleigh with its masses in any unit has the same ν̇
/// (ν̇ does not depend on the unit of mass), where det A = m(I + ma²) overflows or underflows
/// f64 at m, I of order 10²⁰⁰ or 10⁻²⁰⁰.
#[test]
fn the_checked_path_accepts_masses_in_any_unit() {
    let (q, nu) = (Vector3::new(0.1, -0.2, 0.3), Vector2::new(0.7, -0.4));
    let sleigh = |s: f64| ChaplyginSleigh {
        m: 2.0 * s,
        a: 0.5,
        inertia: 3.0 * s,
    };
    let unit = sleigh(1.0).try_acceleration(&q, &nu).expect("unit masses");
    for s in [1e-200, 1e-100, 1e100, 1e200] {
        let got = sleigh(s)
            .try_acceleration(&q, &nu)
            .unwrap_or_else(|e| panic!("masses × {s:e}: {e}"));
        for (x, y) in unit.iter().zip(got.iter()) {
            assert!(close(*x, *y, 1e-12), "masses × {s:e}: {x} against {y}");
        }
    }
}

/// `omni simulate` on the tape: the initial singularity check of A at masses of 10²⁰⁰ and
/// 10⁻²⁰⁰ (row norms formed without squaring), and the same trajectory as in unit masses.
#[test]
fn simulate_accepts_masses_in_any_unit() {
    let eq = (omni::models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let run = |m: &str, i: &str| {
        let req = SimulateRequest {
            params: format!("m={m}, a=0.5, I={i}"),
            init: "v=0.7, omega=-0.4".into(),
            t_end: 2.0,
            rtol: 1e-10,
            atol: 1e-12,
            method: MethodName::Verner,
            project: false,
            max_steps: 100_000,
            keep_steps: false,
        };
        simulate(eq, None, &req).unwrap_or_else(|e| panic!("m = {m}: {e}"))
    };
    let unit = run("2", "3");
    for (m, i) in [("2e200", "3e200"), ("2e-200", "3e-200")] {
        let got = run(m, i);
        let (a, b) = (&unit.solution.final_state, &got.solution.final_state);
        for (x, y) in a.iter().zip(b) {
            assert!(close(*x, *y, 1e-9), "m = {m}: {x} against {y}");
        }
    }
}

/// Taylor data at x₀ = Λc of ẋ = Λk·g((x − Λc)/Λ), the state in a unit Λ times smaller and
/// time in a unit k times larger than those of u̇ = g(u), with
/// g = (βu₁ − u₂ + b·u₁² + σu₁|u|², u₁ + βu₂ + b·u₁u₂ + σu₂|u|²) and f(x₀) = Λk·offset.
fn normal_form(lambda: f64, k: f64, beta: f64, offset: f64) -> (TaylorAt, Vec<f64>) {
    let (b, sigma) = (0.3, -1.0);
    let n = 2;
    let jacobian = vec![k * beta, -k, k, k * beta];
    let mut second = vec![0.0; 8];
    let mut third = vec![0.0; 16];
    let s2 = |i: usize, j: usize, l: usize| (i * n + j) * n + l;
    let s3 = |i: usize, j: usize, l: usize, m: usize| ((i * n + j) * n + l) * n + m;
    let q2 = k / lambda;
    second[s2(0, 0, 0)] = 2.0 * b * q2;
    second[s2(1, 0, 1)] = b * q2;
    second[s2(1, 1, 0)] = b * q2;
    let q3 = k / lambda / lambda;
    third[s3(0, 0, 0, 0)] = 6.0 * sigma * q3;
    third[s3(1, 1, 1, 1)] = 6.0 * sigma * q3;
    for (i, a, c) in [(0usize, 0usize, 1usize), (1, 1, 0)] {
        // ∂³/∂u_a∂u_c∂u_c of σu_a·u_c² (i = a) in every order: 2σ.
        for (x, y, z) in [(a, c, c), (c, a, c), (c, c, a)] {
            third[s3(i, x, y, z)] = 2.0 * sigma * q3;
        }
    }
    let state = vec![0.3 * lambda, -0.2 * lambda];
    let value = vec![lambda * k * offset, 0.0];
    let t = TaylorAt {
        n,
        value,
        jacobian,
        second,
        third,
    };
    (t, state)
}

#[test]
fn hopf_points_do_not_depend_on_the_units() {
    let (t, x0) = normal_form(1.0, 1.0, 0.0, 0.0);
    let unit = first_lyapunov(&t, &x0).expect("a Hopf point");
    assert!(unit.l1 < 0.0, "σ < 0 is supercritical: {}", unit.l1);
    // The state's unit (l₁ ∝ 1/Λ², kept within f64's range) and time's (ω₀ ∝ k).
    let units = [1e-150, 1e-6, 1e6, 1e150]
        .map(|l| (l, 1.0))
        .into_iter()
        .chain(SCALES.map(|k| (1.0, k)));
    for (lambda, k) in units {
        let (t, x0) = normal_form(lambda, k, 0.0, 0.0);
        let p =
            first_lyapunov(&t, &x0).unwrap_or_else(|e| panic!("Λ = {lambda:e}, k = {k:e}: {e}"));
        assert!(close(p.omega0, k, 1e-12), "ω₀ = {} at k = {k:e}", p.omega0);
        let l1 = p.l1 * lambda * lambda;
        assert!(close(l1, unit.l1, 1e-9), "l₁Λ² = {l1} at Λ = {lambda:e}");
        // Off the equilibrium by 10⁻⁶ of the state's scale: not steady in any unit; by
        // 10⁻¹³: steady in every unit.
        let (t, x0) = normal_form(lambda, k, 0.0, 1e-6);
        assert!(
            matches!(first_lyapunov(&t, &x0), Err(HopfError::NotSteady { .. })),
            "Λ = {lambda:e}, k = {k:e}"
        );
        let (t, x0) = normal_form(lambda, k, 0.0, 1e-13);
        assert!(first_lyapunov(&t, &x0).is_ok(), "Λ = {lambda:e}, k = {k:e}");
        // β ≠ 0 moves the pair off the axis, relative to ω₀ in any unit of time.
        let (t, x0) = normal_form(lambda, k, 1e-6, 0.0);
        assert!(
            matches!(
                first_lyapunov(&t, &x0),
                Err(HopfError::NoImaginaryPair { .. })
            ),
            "Λ = {lambda:e}, k = {k:e}"
        );
    }
}

/// The cycle of the normal form at β = 10⁻², |u| = √(β/−σ) = 0.1 with period 2π, found in
/// any unit of the state and of time: amplitude × Λ, period / k.
#[test]
fn limit_cycles_do_not_depend_on_the_units() {
    let cycle = |lambda: f64, k: f64| {
        let beta = 1e-2;
        let g = move |y: &[f64], dy: &mut [f64]| {
            let (u1, u2) = (
                (y[0] - 0.3 * lambda) / lambda,
                (y[1] + 0.2 * lambda) / lambda,
            );
            let r2 = u1 * u1 + u2 * u2;
            dy[0] = lambda * k * (beta * u1 - u2 + 0.3 * u1 * u1 - u1 * r2);
            dy[1] = lambda * k * (u1 + beta * u2 + 0.3 * u1 * u2 - u2 * r2);
        };
        let (t, x0) = normal_form(lambda, k, 0.0, 0.0);
        let hopf = first_lyapunov(&t, &x0).expect("the Hopf point at β = 0");
        let setup = CycleSetup {
            equilibrium: x0,
            q: hopf.q.clone(),
            p: hopf.p.clone(),
            guess: 0.1 * lambda,
            period: std::f64::consts::TAU / k,
            max_period: 4.0 * std::f64::consts::TAU / k,
        };
        find_cycle(g, &setup).unwrap_or_else(|e| panic!("Λ = {lambda:e}, k = {k:e}: {e}"))
    };
    let unit = cycle(1.0, 1.0);
    for (lambda, k) in [
        (1e-150, 1.0),
        (1e150, 1.0),
        (1.0, 1e-6),
        (1.0, 1e6),
        (1e-6, 1e6),
    ] {
        let c = cycle(lambda, k);
        assert!(
            close(c.amplitude / lambda, unit.amplitude, 1e-7),
            "Λ = {lambda:e}, k = {k:e}"
        );
        assert!(
            close(c.period * k, unit.period, 1e-7),
            "Λ = {lambda:e}, k = {k:e}"
        );
    }
}

/// y' = −1/T from y = 1 over [0, 2T]: the run reaches its end and the event y = 1/2 is at
/// t = T/2, located alike for T from 10⁻²⁰ to 10²⁰ (a run over [0, 10⁻²⁰] was "already at
/// its end" when times were compared with a floor of 1).
#[test]
fn runs_and_events_do_not_depend_on_the_unit_of_time() {
    for span in [1e-20, 1e-6, 1.0, 1e6, 1e20] {
        let sys = FnSystem::new(1, move |_t, _y: &[f64], dy: &mut [f64]| dy[0] = -1.0 / span);
        let opts = Options {
            output: Output::Final,
            ..Options::default()
        };
        let sol = Problem::new(sys, 0.0, 2.0 * span, &[1.0])
            .options(opts)
            .event(Event::new(|_t, y: &[f64]| y[0] - 0.5))
            .solve()
            .unwrap_or_else(|e| panic!("T = {span:e}: {e}"));
        assert!(
            close(sol.final_state[0], -1.0, 1e-12),
            "T = {span:e}: {:?}",
            sol.final_state
        );
        let hit = sol
            .events
            .first()
            .unwrap_or_else(|| panic!("T = {span:e}: no event"));
        assert!(
            close(hit.t, 0.5 * span, 1e-12),
            "T = {span:e}: event at {}",
            hit.t
        );
    }
}
