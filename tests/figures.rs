//! Sweeps (domains I and II of Fig. 4), the paper's figures and `omni figures`.

use omni::core::algebra::Q;
use omni::core::analysis::steady::steady;
use omni::core::analysis::taylor::TaylorData;
use omni::figures::{bifurcation_diagram, domains, phase_curves, write_figures, Detail};
use omni::models::OmniVehicleControlled;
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
