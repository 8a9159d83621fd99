//! `omni simulate` end to end: eq. (3) through the binary against an in-process integration
//! of the same problem, the drift of the exact integrals with and without projection, a file
//! model on the tape against its compiled derive, the CSV, and every bad input with its message.

use crate::common::omni;
use omni::models::{OmniVehicle, OmniVehicleControlled, OmniVehicleFriction};
use omni::NonholonomicModel;
use omni_core::numeric::ode::{FnSystem, Options, Output, Problem};
use serde_json::Value;

const PARAMS: &str = "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8";
const INIT: &str = "nu1=0.3, nu2=-0.4, nu3=0.5";

fn simulate_json(args: &[&str]) -> Value {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let (code, out, err) = omni(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("valid JSON")
}

fn drift(v: &Value, name: &str) -> (f64, f64) {
    let inv = v["invariants"]
        .as_array()
        .expect("invariants")
        .iter()
        .find(|i| i["name"] == name)
        .unwrap_or_else(|| panic!("no invariant {name}: {v}"));
    let d = &inv["relative_drift"];
    (
        d["max"].as_f64().expect("max"),
        d["final"].as_f64().expect("final"),
    )
}

fn final_state(v: &Value, names: &[&str]) -> Vec<f64> {
    names
        .iter()
        .map(|n| v["final_state"][n].as_f64().expect("a number"))
        .collect()
}

/// The same problem integrated in process with the generated code and the default options.
fn in_process<M: NonholonomicModel>(model: &M, y0: &[f64], t_end: f64) -> Vec<f64> {
    let sys = FnSystem::new(M::STATE_DIMENSION, |_t, y: &[f64], dy: &mut [f64]| {
        model.state_derivative(y, dy)
    });
    let options = Options {
        output: Output::Final,
        ..Options::default()
    };
    Problem::new(sys, 0.0, t_end, y0)
        .options(options)
        .solve()
        .expect("the integration completes")
        .final_state
}

const OMNI_STATE: [&str; 9] = [
    "x", "y", "theta", "chi1", "chi2", "chi3", "nu1", "nu2", "nu3",
];

#[test]
fn eq3_through_the_cli_conserves_the_integrals_and_matches_in_process() {
    let v = simulate_json(&[
        "omniwheel",
        "--params",
        PARAMS,
        "--init",
        INIT,
        "--t-end",
        "1000",
    ]);
    assert_eq!(v["evaluator"], "generated");
    assert!(v["steps"].as_u64().expect("steps") > 0);
    assert!(v["rhs_evaluations"].as_u64().expect("evaluations") > v["steps"].as_u64().unwrap());
    assert_eq!(v["t_end"].as_f64(), Some(1000.0));
    assert_eq!(v["defaulted"], serde_json::json!(["M", "R"]));
    let (emax, efinal) = drift(&v, "energy");
    assert!(emax <= 1e-9 && efinal <= emax, "energy drift {emax:e}");
    let (lmax, _) = drift(&v, "linear_1");
    assert!(lmax <= 1e-12, "linear integral drift {lmax:e}");
    let model = OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 1.0,
        radius: 1.0,
    };
    let mut y0 = [0.0; 9];
    y0[6..].copy_from_slice(&[0.3, -0.4, 0.5]);
    // The same method, steps and generated code; the binary and the test are separate
    // compilations, so allow a few ulps (measured: one ulp in y).
    let expected = in_process(&model, &y0, 1000.0);
    for (a, b) in final_state(&v, &OMNI_STATE).iter().zip(&expected) {
        assert!((a - b).abs() <= 1e-13 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn projection_keeps_the_energy_to_rounding() {
    let v = simulate_json(&[
        "omniwheel",
        "--params",
        PARAMS,
        "--init",
        INIT,
        "--t-end",
        "1000",
        "--project",
    ]);
    assert_eq!(v["projected"], true);
    let (emax, _) = drift(&v, "energy");
    let (lmax, _) = drift(&v, "linear_1");
    assert!(emax <= 1e-12 && lmax <= 1e-12, "{emax:e} {lmax:e}");
}

#[test]
fn the_methods_agree_on_eq3() {
    let run = |method: &str| {
        let v = simulate_json(&[
            "omniwheel",
            "--params",
            PARAMS,
            "--init",
            INIT,
            "--t-end",
            "20",
            "--method",
            method,
        ]);
        assert_eq!(v["method"], method);
        final_state(&v, &OMNI_STATE)
    };
    let verner = run("verner");
    for other in [run("dop853"), run("esdirk")] {
        for (a, b) in verner.iter().zip(&other) {
            assert!(
                (a - b).abs() <= 1e-6 * (1.0 + a.abs()),
                "{verner:?} vs {other:?}"
            );
        }
    }
}

#[test]
fn a_file_model_runs_on_the_tape_like_its_compiled_derive() {
    let v = simulate_json(&[
        "tests/fixtures/sleigh.rs",
        "--params",
        "m=1, a=0.5, I=0.2",
        "--init",
        "v=1, omega=0.3",
        "--t-end",
        "20",
    ]);
    assert_eq!(v["evaluator"], "tape");
    let (emax, _) = drift(&v, "energy");
    assert!(emax <= 1e-9, "{emax:e}");
    let model = crate::sleigh_fixture::Sleigh {
        m: 1.0,
        a: 0.5,
        inertia: 0.2,
    };
    // The tape computes the generated code's values bit for bit.
    assert_eq!(
        final_state(&v, &["x", "y", "theta", "v", "omega"]),
        in_process(&model, &[0.0, 0.0, 0.0, 1.0, 0.3], 20.0)
    );
}

#[test]
fn csv_has_every_accepted_step() {
    let path = std::env::temp_dir().join(format!("omni-simulate-{}.csv", std::process::id()));
    let p = path.to_str().expect("UTF-8 path");
    let v = simulate_json(&[
        "omniwheel",
        "--params",
        PARAMS,
        "--init",
        INIT,
        "--t-end",
        "50",
        "--csv",
        p,
    ]);
    let text = std::fs::read_to_string(&path).expect("the CSV is written");
    let _ = std::fs::remove_file(&path);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,theta,chi1,chi2,chi3,nu1,nu2,nu3"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    assert_eq!(rows.len() as u64, v["steps"].as_u64().unwrap() + 1);
    assert_eq!(rows[0][7..], [0.3, -0.4, 0.5]);
    let last = rows.last().expect("rows");
    assert_eq!(last[0], 50.0);
    assert_eq!(last[1..], final_state(&v, &OMNI_STATE)[..]);
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
}

#[test]
fn generated_constructors_follow_the_declaration_order() {
    let pv = |v: &dyn AsRef<[f64]>| v.as_ref().to_vec();
    let p: Vec<f64> = (1..=OmniVehicle::PARAMETERS).map(|k| k as f64).collect();
    assert_eq!(
        pv(&OmniVehicle::from_parameter_values(&p).parameter_values()),
        p
    );
    let p: Vec<f64> = (1..=OmniVehicleFriction::PARAMETERS)
        .map(|k| k as f64)
        .collect();
    assert_eq!(
        pv(&OmniVehicleFriction::from_parameter_values(&p).parameter_values()),
        p
    );
    let p: Vec<f64> = (1..=OmniVehicleControlled::PARAMETERS)
        .map(|k| k as f64)
        .collect();
    assert_eq!(
        pv(&OmniVehicleControlled::from_parameter_values(&p).parameter_values()),
        p
    );
}

/// Runs a bad command: exit code 1, nothing on stdout, the message on stderr.
fn refused(args: &[&str], message: &str) -> String {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    let (code, out, err) = omni(&all);
    assert_eq!(code, 1, "{args:?}: {err}");
    assert!(out.is_empty(), "{args:?} printed {out}");
    assert!(err.contains(message), "{args:?}: `{err}` lacks `{message}`");
    err
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let run = |params: &str, message: &str| {
        let _ = refused(
            &[
                "omniwheel",
                "--params",
                params,
                "--init",
                INIT,
                "--t-end",
                "1",
            ],
            message,
        );
    };
    run(
        "lambda=nan, Lambda=1.2, rho=0.5, sigma=0.8",
        "`--params`: `lambda = nan` is not a finite number",
    );
    run(
        "lambda=0.1, Lambda=-inf, rho=0.5, sigma=0.8",
        "`Lambda = -inf` is not a finite number",
    );
    run(
        "lambda=0.1, Lambda=1e400, rho=0.5, sigma=0.8",
        "`Lambda = 1e400` is not finite in f64",
    );
    run(
        &format!("{PARAMS}, omega=1"),
        "`omega` is not a parameter of the model",
    );
    run(&format!("{PARAMS}, rho=1"), "`rho` is given twice");
    run(
        "lambda=0.1, Lambda=1.2",
        "no value for rho, sigma (the equations of motion depend on them)",
    );
    run(
        "lambda=-0.1, Lambda=1.2, rho=0.5, sigma=0.8",
        "(`lambda`) is declared positive but is -0.1",
    );
    run("lambda=0.1 Lambda=1.2", "the value of `lambda`");
}

#[test]
fn bad_initial_states_and_options_are_refused() {
    let run = |init: &str, extra: &[&str], message: &str| {
        let mut args = vec!["omniwheel", "--params", PARAMS, "--init", init];
        args.extend_from_slice(extra);
        let _ = refused(&args, message);
    };
    let t1 = ["--t-end", "1"];
    run(
        "nu1=inf",
        &t1,
        "`--init`: `nu1 = inf` is not a finite number",
    );
    run("nu1=NaN", &t1, "`nu1 = NaN` is not a finite number");
    run("nu1=1, nu1=2", &t1, "`nu1` is given twice");
    run(
        "w=1",
        &t1,
        "`w` is not a coordinate or pseudovelocity of the model",
    );
    for t in ["0", "-1", "inf", "nan"] {
        run(INIT, &["--t-end", t], "must be finite and positive");
    }
    run(
        INIT,
        &["--t-end", "1", "--rtol", "0"],
        "`--rtol 0`: must be finite and positive",
    );
    run(
        INIT,
        &["--t-end", "1", "--atol=-1e-12"],
        "`--atol -1e-12`: must be finite and positive",
    );
}

#[test]
fn a_singular_mass_matrix_at_the_start_is_refused() {
    let _ = refused(
        &[
            "tests/fixtures/degenerate.rs",
            "--params",
            "k=1",
            "--init",
            "v=1",
            "--t-end",
            "1",
        ],
        "the mass matrix is singular at the initial state",
    );
    let _ = refused(
        &[
            "tests/fixtures/degenerate.rs",
            "--params",
            "k=0",
            "--init",
            "x=1",
            "--t-end",
            "1",
        ],
        "declared positive but is 0",
    );
}

#[test]
fn a_stopped_run_names_the_time_and_keeps_the_trajectory() {
    let path = std::env::temp_dir().join(format!("omni-collapse-{}.csv", std::process::id()));
    let p = path.to_str().expect("UTF-8 path");
    // x² = 1 − 2t: the motion reaches the singular point x = 0 at t = 1/2, where ν̇ → ∞.
    let err = refused(
        &[
            "tests/fixtures/degenerate.rs",
            "--params",
            "k=1",
            "--init",
            "x=1, v=-1",
            "--t-end",
            "10",
            "--csv",
            p,
        ],
        "step size collapsed",
    );
    let t: f64 = err
        .split("at t = ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no time in `{err}`"));
    assert!((t - 0.5).abs() < 1e-6, "{err}");
    assert!(err.contains(&format!("the trajectory up to there is in `{p}`")));
    let text = std::fs::read_to_string(&path).expect("the partial CSV is written");
    let _ = std::fs::remove_file(&path);
    let last: Vec<f64> = text
        .lines()
        .last()
        .expect("rows")
        .split(',')
        .map(|x| x.parse().expect("a number"))
        .collect();
    assert_eq!(last[0], t);
    // On the exact solution x = √(1 − 2t).
    assert!((last[1] - (1.0 - 2.0 * last[0]).max(0.0).sqrt()).abs() < 1e-3);
    let _ = refused(
        &[
            "omniwheel",
            "--params",
            PARAMS,
            "--init",
            INIT,
            "--t-end",
            "1000",
            "--max-steps",
            "10",
        ],
        "10 steps reached only t = ",
    );
}

/// Hostile parameters and states on the generated code's path: each is refused with exactly
/// the tape's error (the checks are the tape's, in the tape's order), and a run that is
/// accepted is the tape's run. Denormal, huge and vanishing values, a singular A, a non-finite
/// ν̇ at the start.
#[test]
fn the_generated_path_refuses_what_the_tape_refuses_in_its_words() {
    use omni::simulate::{simulate, MethodName, SimulateRequest};
    let cases = [
        ("chaplygin-sleigh", "m=1, a=0.5, I=-1", "v=1"),
        ("chaplygin-sleigh", "m=1e-300, a=1e300, I=1e-300", "v=1"),
        ("two-wheeled", "m_b=1, l=0.3, I_b=0.5, m_w=0.2, J=0.05, K=0.02, b=0.4, r=0", "v=1"),
        ("rolling-disc", "m=1, R=0.5, K=0.25, J=0.125, g=9.8", "theta=pi/2, w_phi=1"),
        ("sleigh-section2", "lambda=0.1, Lambda=1.2, sigma=0.8, Delta=0.3", "nu2=1e308, nu3=1e308"),
        ("omniwheel", "lambda=1e200, Lambda=1e-200, rho=1e200, sigma=0.8", "nu1=1"),
        ("four-wheel", "lambda=0.1, Lambda=1e-320, a=0.6, b=0.4", "nu1=1"),
        ("four-wheel", "lambda=0.1, Lambda=1e-150, a=0.6, b=0.4", "nu1=1"),
        ("regular-triangle-friction", "lambda=1e-170, Lambda=1e170, d=1e-170, c=1", "nu1=1"),
        (
            "omniwheel-controlled",
            "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8, b=1, c=1e-200, M=1, R=0.5, U1=0.2, U2=-0.1, U3=0.3",
            "nu1=1",
        ),
    ];
    for (name, params, init) in cases {
        let b = omni::models::find(name).expect("a built-in");
        assert!(b.compiled.is_some(), "{name} has generated code");
        let eq = (b.equations)();
        let req = SimulateRequest {
            params: params.into(),
            init: init.into(),
            t_end: 1.0,
            rtol: 1e-10,
            atol: 1e-12,
            method: MethodName::Verner,
            project: false,
            max_steps: 10_000,
            keep_steps: false,
        };
        let generated = simulate(eq, Some(name), &req);
        let tape = simulate(eq, None, &req);
        match (generated, tape) {
            (Err(g), Err(t)) => assert_eq!(g.to_string(), t.to_string(), "{name}: {params}"),
            (Ok(g), Ok(t)) => {
                assert!(g.generated && !t.generated);
                assert_eq!(g.solution.final_state, t.solution.final_state, "{name}");
            }
            (g, t) => panic!("{name}: {params}: generated {g:?}, tape {t:?}"),
        }
    }
}
