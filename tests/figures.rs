//! Sweeps (domains I and II of Fig. 4), the paper's figures, `omni figures`, and the
//! amplitude law of the unstable cycles near the subcritical Hopf points of §3.

use nalgebra::DMatrix;
use omni::core::algebra::Q;
use omni::core::analysis::steady::steady;
use omni::core::analysis::taylor::TaylorData;
use omni::figures::{bifurcation_diagram, domains, phase_curves, write_figures, Detail};
use omni::models::OmniVehicleControlled;
use omni::numeric::cycle::{find_cycle, power_fit, CycleSetup};
use omni::numeric::eigen::eigenvalues;
use omni::numeric::family::PreparedFamily;
use omni::numeric::sweep::{
    boundary_r, sweep, Certificate, Domain, DomainConditions, Progress, Section, SweepError,
};
use omni::NonholonomicModel;

fn q(n: i64, d: i64) -> Q {
    Q::from_i128(n as i128, d as i128)
}

fn cond() -> &'static DomainConditions {
    DomainConditions::get().expect("f derives")
}

/// The exact family analysis at (λ, Λ, ρ, σ), u₁ = u₃ = 0.
fn hopf_points(values: &[(&str, Q)]) -> omni::numeric::family::FamilyAnalysis {
    let eq = OmniVehicleControlled::equations();
    let st = steady(
        eq,
        "nu1 = p, nu2 = r, nu3 = Lambda*omega",
        "u3 = -rho*u1, u1 = 0",
    )
    .expect("solved");
    let taylor = TaylorData::new(eq).expect("closed in ν");
    let k = st
        .families
        .iter()
        .position(|f| f.curve.is_some())
        .expect("rotary");
    let prep = PreparedFamily::new(eq, &taylor, &st, k).expect("curve");
    prep.analyse(values, false).expect("analysed")
}

#[test]
fn the_float_sign_agrees_with_the_exact_sign() {
    // On a scattered set of points (some near f = 0), each float-certified sign is the exact
    // sign; points on the boundary fall back to the exact evaluation.
    let c = cond();
    let mut floats = 0;
    for i in 1..=40u32 {
        for j in 1..=25u32 {
            let lambda = 0.3 * f64::from(i) / 40.0;
            let r = 0.5 * f64::from(j);
            let (rho, sigma) = (r / 1.25f64.sqrt(), 0.5 * r / 1.25f64.sqrt());
            let (d, how) = c.classify(lambda, rho, sigma).expect("valid");
            let exact = c.eval_exact(lambda, rho, sigma).expect("finite");
            assert_eq!(
                d == Domain::II,
                exact.is_negative(),
                "at {lambda}, {rho}, {sigma}"
            );
            floats += usize::from(how == Certificate::Float);
        }
    }
    assert!(floats > 900, "{floats}");
    // On the boundary: a root of the quadratic along the ray, where the float bound cannot
    // decide, the exact evaluation still classifies.
    let l = 0.2;
    let rs = boundary_r(c, 0.5, l);
    assert_eq!(rs.len(), 2, "two boundary radii at λ = 0.2");
    let (v, bound) = c.eval_f64(l, rs[0] / 1.25f64.sqrt(), 0.5 * rs[0] / 1.25f64.sqrt());
    assert!(v.abs() < 1e-9, "f ≈ 0 on the boundary: {v} (bound {bound})");
}

#[test]
fn domain_ii_is_where_the_exact_analysis_finds_hopf_points() {
    // Two independent computations: the sign of f, and the critical points of the exact
    // stability analysis along the family (roots of R = M₁M₂ − M₀M₃ on the parabola).
    let c = cond();
    for (l, rho, sigma) in [
        (q(1, 10), q(2, 1), q(0, 1)),
        (q(1, 10), q(2, 1), q(1, 5)),
        (q(1, 20), q(4, 1), q(2, 1)),
        (q(1, 4), q(3, 1), q(3, 2)),
        (q(1, 2), q(1, 1), q(1, 1)),
        (q(1, 10), q(1, 2), q(1, 4)),
    ] {
        let f = |x: &Q| num_traits::ToPrimitive::to_f64(x).expect("finite");
        let (d, _) = c.classify(f(&l), f(&rho), f(&sigma)).expect("valid");
        let a = hopf_points(&[
            ("lambda", l.clone()),
            ("Lambda", q(1, 1)),
            ("rho", rho.clone()),
            ("sigma", sigma.clone()),
        ]);
        assert_eq!(
            d == Domain::II,
            !a.hopf.is_empty(),
            "at λ = {l}, ρ = {rho}, σ = {sigma}"
        );
    }
}

#[test]
fn sweep_grid_and_exact_boundary_agree() {
    let c = cond();
    let s = Section {
        ratio: 0.5,
        lambda: (0.0, 0.32),
        r: (0.0, 12.0),
        n_lambda: 64,
        n_r: 48,
    };
    let g = sweep(c, &s, Progress::Hidden).expect("sweeps");
    assert!(g.count_ii() > 0 && g.count_ii() < 64 * 48);
    for i in 0..s.n_lambda {
        let l = s.lambda_at(i);
        let rs = boundary_r(c, s.ratio, l);
        for j in 0..s.n_r {
            let r = s.r_at(j);
            let inside = matches!(rs[..], [a, b] if a < r && r < b);
            assert_eq!(g.at(i, j) == Domain::II, inside, "λ = {l}, r = {r}");
        }
    }
    // No point of domain II beyond the exact bound on λ: λ² < 3/2 − √2 (tests/section3.rs).
    let bound = (1.5 - 2f64.sqrt()).sqrt();
    for i in 0..s.n_lambda {
        if s.lambda_at(i) > bound {
            assert!((0..s.n_r).all(|j| g.at(i, j) == Domain::I));
        }
    }
}

#[test]
fn bad_sweep_inputs_are_typed_errors() {
    let c = cond();
    assert!(matches!(
        c.classify(f64::NAN, 1.0, 1.0),
        Err(SweepError::Value { what: "λ", .. })
    ));
    assert!(matches!(
        c.classify(0.1, -1.0, 1.0),
        Err(SweepError::Value { what: "ρ", .. })
    ));
    assert!(matches!(
        c.classify(0.1, 1.0, f64::INFINITY),
        Err(SweepError::Value { what: "σ", .. })
    ));
    let bad = Section {
        ratio: 0.5,
        lambda: (0.3, 0.1),
        r: (0.0, 1.0),
        n_lambda: 4,
        n_r: 4,
    };
    assert!(matches!(
        sweep(c, &bad, Progress::Hidden),
        Err(SweepError::Value { what: "λ₁", .. })
    ));
}

#[test]
fn fig2_curves_lie_on_the_exact_ellipses() {
    // A₂ν₂² + (C/κ)(ν₃ − k/A₃)² is constant along each projected curve, and the linear
    // integral holds: the integration agrees with the closed form of §1.
    let fig = phase_curves(Detail::Draft).expect("computes");
    let (a2, ck) = fig.ellipse;
    let [l, _, rho, sigma] = fig.params;
    let a3 = 1.0 + (2.0 * sigma * sigma + rho * rho) * l * l;
    let ka3 = rho * l * l;
    assert!(fig.curves.iter().any(|c| c.closed) && fig.curves.iter().any(|c| !c.closed));
    for c in &fig.curves {
        let e = |v: &[f64; 3]| a2 * v[1] * v[1] + ck * (v[2] - fig.centre).powi(2);
        let e0 = e(&c.nu[0]);
        for v in &c.nu {
            assert!((e(v) - e0).abs() < 1e-8 * e0, "{} vs {e0}", e(v));
            assert!((a3 * v[2] - ka3 * v[0] - fig.k).abs() < 1e-9);
        }
        // Arcs stay on their side of ν₃ = 0 (a line of equilibria), up to the absolute
        // tolerance once they are that close to it.
        let s = c.nu[0][2].signum();
        assert!(c.nu.iter().all(|v| v[2] * s > -1e-10));
    }
}

#[test]
fn fig3_marks_the_exact_critical_points() {
    let fig = bifurcation_diagram(Detail::Draft).expect("computes");
    // Unstable beyond ω₋, stable to ω₀ (the vertex), unstable on (ω₀, 0), stable to ω₊,
    // unstable beyond: the paper's "R < 0 on (−∞, ω₋) ∪ (ω₊, ∞)" with (ω₋, ω₊) ⊃ (ω₀, 0).
    let pattern: Vec<bool> = fig.branches.iter().map(|b| b.stable).collect();
    assert_eq!(pattern, vec![false, true, false, true, false]);
    assert_eq!(fig.hopf.len(), 2);
    let (wm, wp) = (fig.hopf[0].0.omega, fig.hopf[1].0.omega);
    assert!(wm < fig.vertex.1 && fig.vertex.1 < 0.0 && 0.0 < wp);
    assert!(fig.hopf.iter().all(|(_, l1)| *l1 > 0.0), "subcritical");
    // The vertex of u₂ = g(ω) is the zero-eigenvalue point ω₀ = −ρu₁/(2Λ(ρ² + 2σ²)).
    let w0 = -2.0 * 4.0 / (2.0 * (4.0 + 2.0 * 0.04));
    assert!((fig.vertex.1 - w0).abs() < 1e-12);
    assert!((fig.zero[0].omega - w0).abs() < 1e-9);
    // The branch ends are the exact critical values.
    assert!((fig.branches[1].omega.0 - wm).abs() < 1e-9);
    assert!((fig.branches[3].omega.1 - wp).abs() < 1e-9);
}

#[test]
fn fig4_sweep_is_certified() {
    let fig = domains(Detail::Draft).expect("computes");
    assert!(fig.grid.count_ii() > 0);
    assert!(!fig.lower.is_empty() && fig.lower.len() == fig.upper.len());
    assert!(fig.lower.iter().zip(&fig.upper).all(|(a, b)| a.1 < b.1));
    // Every cell's domain is the exact sign of f at the grid point (the floats themselves, as
    // rationals): the certificate of each cell, checked by exact evaluation.
    let cond = omni::numeric::sweep::DomainConditions::get().expect("f derived");
    let s = &fig.grid.section;
    let (mut one, mut two) = (0, 0);
    for i in 0..s.n_lambda {
        for j in 0..s.n_r {
            let (rho, sigma) = s.rho_sigma(s.r_at(j));
            let f = cond
                .eval_exact(s.lambda_at(i), rho, sigma)
                .expect("a finite point");
            let exact = if f.is_negative() {
                two += 1;
                omni::numeric::sweep::Domain::II
            } else {
                one += 1;
                omni::numeric::sweep::Domain::I
            };
            assert_eq!(fig.grid.at(i, j), exact, "cell ({i}, {j})");
        }
    }
    assert!(one > 0 && two > 0, "both domains on the grid: {one}, {two}");
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("omni-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A well-formed SVG document with these texts (plotters escapes nothing in them).
fn check_svg(path: &std::path::Path, labels: &[&str]) {
    let s = std::fs::read_to_string(path).expect("readable");
    assert!(
        s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
        "{}",
        path.display()
    );
    assert_eq!(s.matches("<svg").count(), 1);
    assert_eq!(s.matches("<text").count(), s.matches("</text>").count());
    for l in labels {
        assert!(s.contains(l), "{} lacks {l}", path.display());
    }
}

fn check_png(path: &std::path::Path) {
    let b = std::fs::read(path).expect("readable");
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height.
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    assert_eq!((w, h), omni::figures::SIZE);
}

const LABELS: [(&str, &[&str]); 3] = [
    ("fig2", &["ν₂", "ν₃", "ν₃ = 0", "steady rotation"]),
    ("fig3", &["u₂", "ω", "ω₊", "ω₋", "vertex", "Hopf"]),
    ("fig4", &["λ", "r = √(σ² + ρ²)", "II", "σ/ρ = 0.5"]),
];

#[test]
fn figures_write_svg_and_png() {
    let dir = temp_dir("figures-lib");
    let files = write_figures(&dir, Detail::Draft).expect("writes");
    assert_eq!(files.len(), 6);
    for (name, labels) in LABELS {
        check_svg(&dir.join(format!("{name}.svg")), labels);
        check_png(&dir.join(format!("{name}.png")));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn omni_figures_command() {
    let dir = temp_dir("figures-cli");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omni"))
        .args(["figures", "--draft", "--out"])
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // No progress bar when stderr is not a terminal.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let listed = String::from_utf8(out.stdout).expect("utf-8");
    assert_eq!(listed.lines().count(), 6);
    for (name, labels) in LABELS {
        check_svg(&dir.join(format!("{name}.svg")), labels);
        check_png(&dir.join(format!("{name}.png")));
    }
    let _ = std::fs::remove_dir_all(&dir);
    // An unwritable directory is an error with the path, not a panic.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omni"))
        .args([
            "figures",
            "--draft",
            "--out",
            "/proc/omni-cannot-write-here",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/proc/omni-cannot-write-here"));
}

#[test]
fn unstable_cycle_amplitude_follows_the_square_root_law() {
    // λ = 1/10, Λ = 1, ρ = 2, σ = 0, u₁ = u₃ = 0 (docs/paper.md, L₁): ω₊ is a subcritical Hopf
    // point. At ω = ω₊(1 − δ) (stable side, u₂ = g(ω) below its critical value) the unstable
    // cycle is located on the section Im z = 0; its amplitude √⟨|z|²⟩ must follow
    // r = √(−β/(ω₀l₁)) (β the real part of the critical pair there, module `numeric::cycle`),
    // and r ∝ ε^(1/2) with ε = |u₂ − u₂(ω₊)|.
    let a = hopf_points(&[
        ("lambda", q(1, 10)),
        ("Lambda", q(1, 1)),
        ("rho", q(2, 1)),
        ("sigma", q(0, 1)),
    ]);
    let h = a.hopf.iter().find(|h| h.parameter > 0.0).expect("ω₊");
    let hp = h.hopf.as_ref().expect("a Hopf point");
    assert!(hp.l1 > 0.0);
    eprintln!("ω₊ = {}, ω₀ = {}, l₁ = {:e}", h.parameter, hp.omega0, hp.l1);
    let (big_l, rho) = (1.0, 2.0);
    let value = |n: &str| h.values.iter().find(|(k, _)| k == n).map(|(_, v)| *v);
    let taylor = TaylorData::new(OmniVehicleControlled::equations()).expect("closed");
    let w_plus = h.parameter;
    // On the family (σ = 0, u₁ = 0; tests/section3.rs `steady_motions_as_printed`):
    // ν = (Λρω, 0, Λω), u₂ = Λρω².
    let u2_of = |w: f64| big_l * rho * w * w;
    assert!((value("u2").expect("u2") - u2_of(w_plus)).abs() < 1e-9 * u2_of(w_plus));
    let mut points = Vec::new();
    let mut ratios = Vec::new();
    for delta in [0.000625, 0.00125, 0.0025, 0.005] {
        let w = w_plus * (1.0 - delta);
        let u2 = u2_of(w);
        let state = [big_l * rho * w, 0.0, big_l * w];
        // The model's inputs are the voltages: with M = R = b = c = 1, u = (−U₂, U₁ − U₃,
        // σU₁ + ρU₂ + σU₃), so u₁ = u₃ = 0 and u₂ come from U = (u₂/2, 0, −u₂/2).
        let model = omni::models::OmniVehicleControlled::from_parameter_values(&[
            0.1,
            big_l,
            rho,
            0.0,
            1.0,
            1.0,
            1.0,
            1.0,
            u2 / 2.0,
            0.0,
            -u2 / 2.0,
        ]);
        let rhs = |nu: &[f64], out: &mut [f64]| {
            let mut y = [0.0; 9];
            y[6..].copy_from_slice(nu);
            let mut dy = [0.0; 9];
            model.state_derivative(&y, &mut dy);
            out.copy_from_slice(&dy[6..]);
        };
        let mut f0 = [0.0; 3];
        rhs(&state, &mut f0);
        assert!(f0.iter().all(|v| v.abs() < 1e-9), "steady: {f0:?}");
        let bound = taylor
            .bind(&|n| if n == "u2" { Some(u2) } else { value(n) })
            .expect("bound");
        let j = DMatrix::from_row_slice(3, 3, &bound.at(&state).jacobian);
        let beta = eigenvalues(&j)
            .expect("eigenvalues")
            .iter()
            .filter(|z| z.im > 0.0)
            .map(|z| z.re)
            .next()
            .expect("the pair");
        assert!(beta < 0.0, "stable side");
        let predicted = (-beta / (hp.omega0 * hp.l1)).sqrt();
        let cycle = find_cycle(
            rhs,
            &CycleSetup {
                equilibrium: state.to_vec(),
                q: hp.q.clone(),
                p: hp.p.clone(),
                guess: predicted,
                period: std::f64::consts::TAU / hp.omega0,
                max_period: 4.0 * std::f64::consts::TAU / hp.omega0,
            },
        )
        .expect("a cycle");
        let eps = u2_of(w_plus) - u2;
        eprintln!(
            "δ = {delta}: ε = {eps:.6e}, β = {beta:.6e}, r = {:.6e}, predicted {predicted:.6e}, \
             ratio {:.6}, period {:.6}, Newton {}, residual {:.1e}",
            cycle.amplitude,
            cycle.amplitude / predicted,
            cycle.period,
            cycle.iterations,
            cycle.residual
        );
        points.push((eps, cycle.amplitude));
        ratios.push(cycle.amplitude / predicted);
    }
    let (p, c) = power_fit(&points);
    eprintln!("fit: amplitude = {c:.6e}·ε^{p:.6}");
    assert!((p - 0.5).abs() < 0.005, "exponent {p}");
    // The prefactor: measured/predicted = 1 + O(r²) = 1 + O(ε), within 1% here, and its
    // extrapolation to ε = 0 (2·ratio(δ) − ratio(2δ)) is 1 to 1e-3.
    for r in &ratios {
        assert!((r - 1.0).abs() < 0.01, "measured/predicted {r}");
    }
    let extrapolated = 2.0 * ratios[0] - ratios[1];
    eprintln!("ratio extrapolated to ε = 0: {extrapolated:.6}");
    assert!((extrapolated - 1.0).abs() < 1e-3, "{extrapolated}");
}
