//! Fig. 3: the bifurcation diagram (u₂, ω) of the steady motions of `omniwheel-controlled`
//! under u₃ = −ρu₁: the rotary motions on the parabola u₂ = g(ω), ω ≠ 0, with the exact
//! stability of every interval between the exact critical values (`omni hopf`'s analysis),
//! its vertex (u₂)₀, ω₀, the Hopf points ω± with their l₁, and the rectilinear motions ω = 0,
//! stable for u₂ < 4Λσ²/ρ.

use super::{draw_err, padded, text, Detail, Drawable, FigureError};
use crate::core::algebra::{RatFunc, Role, Q};
use crate::core::analysis::critical::CriticalKind;
use crate::core::analysis::steady::steady;
use crate::core::analysis::taylor::TaylorData;
use crate::models::OmniVehicleControlled;
use crate::numeric::family::PreparedFamily;
use crate::NonholonomicModel;
use num_traits::ToPrimitive;
use plotters::prelude::*;

/// A piece of the parabola between two critical values (ends as floats, ±∞ as such).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The ω interval.
    pub omega: (f64, f64),
    /// Asymptotically stable (exactly decided).
    pub stable: bool,
}

/// A marked point: (u₂, ω), what it is.
#[derive(Clone, Debug, PartialEq)]
pub struct Marked {
    /// u₂.
    pub u2: f64,
    /// ω.
    pub omega: f64,
    /// The label.
    pub label: String,
}

/// The data of Fig. 3.
#[derive(Clone, Debug, PartialEq)]
pub struct BifurcationDiagram {
    /// The exact parameter values (name, value).
    pub params: Vec<(String, Q)>,
    /// The parabola, piece by piece.
    pub branches: Vec<Branch>,
    /// u₂ = a ω² + b ω + c on the parabola: (a, b, c).
    pub parabola: (f64, f64, f64),
    /// The ω range of the main plot.
    pub omega_range: (f64, f64),
    /// Samples per branch.
    pub samples: usize,
    /// The vertex ((u₂)₀, ω₀).
    pub vertex: (f64, f64),
    /// The Hopf points ω± with l₁.
    pub hopf: Vec<(Marked, f64)>,
    /// Other critical points (zero eigenvalue, e.g. the vertex).
    pub zero: Vec<Marked>,
    /// u₂ where the rectilinear motions ω = 0 lose stability (4Λσ²/ρ).
    pub rectilinear_limit: f64,
}

/// The figure's parameters: λ, Λ, ρ, σ (a point of domain II, where ω± exist) and u₁.
pub const PARAMS: [(&str, i64, i64); 5] = [
    ("lambda", 1, 10),
    ("Lambda", 1, 1),
    ("rho", 2, 1),
    ("sigma", 1, 5),
    ("u1", 4, 1),
];

fn f64_of(q: &Q) -> f64 {
    q.to_f64().unwrap_or(f64::NAN)
}

/// Computes Fig. 3's data, exactly where the analysis is exact.
pub fn bifurcation_diagram(detail: Detail) -> Result<BifurcationDiagram, FigureError> {
    let err = |e: String| FigureError::Compute(e);
    let eq = OmniVehicleControlled::equations();
    let st = steady(eq, "nu1 = p, nu2 = r, nu3 = Lambda*omega", "u3 = -rho*u1")
        .map_err(|e| err(e.to_string()))?;
    let index = st
        .families
        .iter()
        .position(|f| f.curve.is_some())
        .ok_or_else(|| err("no rotary family".into()))?;
    let taylor = TaylorData::new(eq).map_err(|e| err(e.to_string()))?;
    let prep = PreparedFamily::new(eq, &taylor, &st, index).map_err(|e| err(e.to_string()))?;
    let params: Vec<(String, Q)> = PARAMS
        .iter()
        .map(|(n, a, b)| (n.to_string(), Q::from_i128(*a as i128, *b as i128)))
        .collect();
    let refs: Vec<(&str, Q)> = params
        .iter()
        .map(|(n, q)| (n.as_str(), q.clone()))
        .collect();
    let analysis = prep.analyse(&refs, false).map_err(|e| err(e.to_string()))?;
    let curve = st.families[index]
        .curve
        .as_ref()
        .ok_or_else(|| err("no curve".into()))?;
    let x = curve.parameter;
    let value = |name: &str| -> Option<f64> {
        params
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, q)| f64_of(q))
    };
    let g = |e: &RatFunc, w: f64| -> f64 {
        e.eval_f64(&|v| {
            if v == x {
                w
            } else if v.role() == Role::Sqrt {
                f64::NAN
            } else {
                value(&st.symbols.get_var(v).name).unwrap_or(f64::NAN)
            }
        })
    };
    let u2_of = |w: f64| g(&curve.input_value, w);
    let vertex_omega = curve
        .folds
        .first()
        .map(|v| g(&v.parameter, 0.0))
        .ok_or_else(|| err("no vertex".into()))?;
    let vertex = (u2_of(vertex_omega), vertex_omega);
    let hopf: Vec<(Marked, f64)> = analysis
        .hopf
        .iter()
        .filter_map(|h| {
            let l1 = h.hopf.as_ref().ok()?.l1;
            Some((
                Marked {
                    u2: u2_of(h.parameter),
                    omega: h.parameter,
                    label: String::new(),
                },
                l1,
            ))
        })
        .collect();
    let mut hopf = hopf;
    hopf.sort_by(|a, b| a.0.omega.total_cmp(&b.0.omega));
    let n = hopf.len();
    for (i, (m, l1)) in hopf.iter_mut().enumerate() {
        let sign = if n == 2 {
            if i == 0 {
                "₋"
            } else {
                "₊"
            }
        } else {
            ""
        };
        m.label = format!("ω{sign} = {:.4}: Hopf, l₁ = {:.2e}", m.omega, l1);
    }
    let zero: Vec<Marked> = analysis
        .stability
        .points
        .iter()
        .filter(|c| c.kind == CriticalKind::ZeroEigenvalue)
        .map(|c| {
            let (lo, hi) = (f64_of(&c.value.lo), f64_of(&c.value.hi));
            let w = 0.5 * (lo + hi);
            Marked {
                u2: u2_of(w),
                omega: w,
                label: format!("ω₀ = {w:.4}: a real root crosses 0"),
            }
        })
        .collect();
    // The ω range: the critical values with a margin on both sides.
    let mut lo = vertex_omega.min(0.0);
    let mut hi = vertex_omega.max(0.0);
    for (m, _) in &hopf {
        lo = lo.min(m.omega);
        hi = hi.max(m.omega);
    }
    let span = (hi - lo).max(1e-3);
    let (lo, hi) = (lo - 0.35 * span, hi + 0.35 * span);
    let samples = match detail {
        Detail::Full => 400,
        Detail::Draft => 60,
    };
    let branches = analysis
        .stability
        .intervals
        .iter()
        .map(|iv| Branch {
            omega: (
                iv.from.as_ref().map(f64_of).unwrap_or(f64::NEG_INFINITY),
                iv.to.as_ref().map(f64_of).unwrap_or(f64::INFINITY),
            ),
            stable: iv.stable,
        })
        .collect();
    // g is a quadratic in ω: its coefficients from three values.
    let (gm, g0, gp) = (u2_of(-1.0), u2_of(0.0), u2_of(1.0));
    let parabola = ((gp + gm) / 2.0 - g0, (gp - gm) / 2.0, g0);
    let (rho, sigma, big_l) = (
        value("rho").unwrap_or(f64::NAN),
        value("sigma").unwrap_or(f64::NAN),
        value("Lambda").unwrap_or(f64::NAN),
    );
    Ok(BifurcationDiagram {
        params,
        branches,
        parabola,
        omega_range: (lo, hi),
        samples,
        vertex,
        hopf,
        zero,
        rectilinear_limit: 4.0 * big_l * sigma * sigma / rho,
    })
}

impl BifurcationDiagram {
    /// u₂ on the parabola.
    pub fn u2(&self, omega: f64) -> f64 {
        let (a, b, c) = self.parabola;
        (a * omega + b) * omega + c
    }

    /// The pieces of the parabola within [lo, hi] of ω, as (points, stable).
    pub fn pieces(&self, lo: f64, hi: f64) -> Vec<(Vec<(f64, f64)>, bool)> {
        let mut out = Vec::new();
        for b in &self.branches {
            let (a, c) = (b.omega.0.max(lo), b.omega.1.min(hi));
            if c <= a {
                continue;
            }
            let n = self.samples;
            let pts = (0..=n)
                .map(|i| {
                    let w = a + (c - a) * i as f64 / n as f64;
                    (self.u2(w), w)
                })
                .collect();
            out.push((pts, b.stable));
        }
        out
    }

    /// u₂ range of the parabola over [lo, hi] of ω.
    fn u2_range(&self, lo: f64, hi: f64) -> (f64, f64) {
        let mut r = (self.u2(lo).min(self.u2(hi)), self.u2(lo).max(self.u2(hi)));
        if (lo..=hi).contains(&self.vertex.1) {
            r.0 = r.0.min(self.vertex.0);
        }
        r
    }
}

const BLUE: RGBColor = RGBColor(31, 94, 168);
const RED: RGBColor = RGBColor(200, 40, 40);
const GREEN: RGBColor = RGBColor(20, 140, 60);

impl Drawable for BifurcationDiagram {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let (lo, hi) = self.omega_range;
        let (u0, u1) = self.u2_range(lo, hi);
        let xr = padded(u0.min(self.rectilinear_limit), u1, 0.04);
        let yr = padded(lo, hi, 0.03);
        let show = |n: &str| {
            self.params
                .iter()
                .find(|(k, _)| k == n)
                .map(|(_, q)| q.to_string())
                .unwrap_or_default()
        };
        let title = format!(
            "Steady motions, u₃ = −ρu₁ (λ = {}, Λ = {}, ρ = {}, σ = {}, u₁ = {})",
            show("lambda"),
            show("Lambda"),
            show("rho"),
            show("sigma"),
            show("u1")
        );
        let mut chart = ChartBuilder::on(root)
            .caption(title, text(22))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.clone(), yr.clone())
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("u₂")
            .y_desc("ω")
            .axis_desc_style(text(24))
            .label_style(text(18))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(218, 218, 218))
            .draw()
            .map_err(draw_err)?;
        let stable = ShapeStyle::from(&BLUE).stroke_width(3);
        let unstable = ShapeStyle::from(&RED).stroke_width(3);
        let (mut s_done, mut u_done) = (false, false);
        for (pts, is_stable) in self.pieces(lo, hi) {
            if is_stable {
                let s = chart
                    .draw_series(LineSeries::new(pts, stable))
                    .map_err(draw_err)?;
                if !s_done {
                    s_done = true;
                    s.label("rotary motions, asymptotically stable (+)")
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], stable));
                }
            } else {
                let s = chart
                    .draw_series(DashedLineSeries::new(pts, 9, 6, unstable))
                    .map_err(draw_err)?;
                if !u_done {
                    u_done = true;
                    s.label("rotary motions, unstable (−)")
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 9, y)], unstable));
                }
            }
        }
        let lim = self.rectilinear_limit;
        let thin_s = ShapeStyle::from(&BLUE).stroke_width(1);
        let thin_u = ShapeStyle::from(&RED).stroke_width(1);
        chart
            .draw_series(LineSeries::new([(xr.start, 0.0), (lim, 0.0)], thin_s))
            .map_err(draw_err)?
            .label("rectilinear ω = 0: stable for u₂ < 4Λσ²/ρ, unstable beyond")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], thin_s));
        chart
            .draw_series(DashedLineSeries::new(
                [(lim, 0.0), (xr.end, 0.0)],
                6,
                5,
                thin_u,
            ))
            .map_err(draw_err)?;
        let (vu, vw) = self.vertex;
        chart
            .draw_series([TriangleMarker::new((vu, vw), 9, BLACK.filled())])
            .map_err(draw_err)?
            .label(format!(
                "vertex ((u₂)₀, ω₀) = ({vu:.3}, {vw:.4}): zero root"
            ))
            .legend(|(x, y)| TriangleMarker::new((x + 12, y), 7, BLACK.filled()));
        for (i, (m, _)) in self.hopf.iter().enumerate() {
            let s = chart
                .draw_series([Circle::new((m.u2, m.omega), 8, GREEN.filled())])
                .map_err(draw_err)?;
            if i == 0 {
                s.label("ω±: subcritical Hopf points (exact), unstable cycles")
                    .legend(move |(x, y)| Circle::new((x + 12, y), 6, GREEN.filled()));
            }
            let p = chart.backend_coord(&(m.u2, m.omega));
            // Beside the point, on the side away from the curve's continuation.
            let at = if m.omega > 0.0 {
                (p.0 + 16, p.1 + 6)
            } else {
                (p.0 + 16, p.1 - 26)
            };
            root.draw(&Text::new(m.label.clone(), at, text(18)))
                .map_err(draw_err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.92))
            .border_style(BLACK)
            .label_font(text(16))
            .draw()
            .map_err(draw_err)?;
        // An inset at the vertex: the interval (ω₀, 0) of unstable rotary motions and the
        // rectilinear threshold, invisible at the main scale.
        let (w_lo, w_hi) = (vw - 0.9 * vw.abs().max(0.5), 0.9 * vw.abs().max(0.5));
        let (iu0, iu1) = self.u2_range(w_lo, w_hi);
        let iu1 = iu1.max(lim);
        let (w, h) = root.dim_in_pixel();
        let inset = root.clone().shrink(
            (w as i32 * 56 / 100, h as i32 * 9 / 100),
            (w * 40 / 100, h * 36 / 100),
        );
        inset.fill(&WHITE).map_err(draw_err)?;
        let mut ic = ChartBuilder::on(&inset)
            .caption("near the vertex", text(16))
            .margin(6)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(padded(iu0, iu1, 0.05), padded(w_lo, w_hi, 0.02))
            .map_err(draw_err)?;
        ic.configure_mesh()
            .x_desc("u₂")
            .y_desc("ω")
            .axis_desc_style(text(15))
            .label_style(text(13))
            .x_labels(6)
            .y_labels(5)
            .light_line_style(RGBColor(242, 242, 242))
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(draw_err)?;
        for (pts, is_stable) in self.pieces(w_lo, w_hi) {
            if is_stable {
                ic.draw_series(LineSeries::new(pts, stable))
                    .map_err(draw_err)?;
            } else {
                ic.draw_series(DashedLineSeries::new(pts, 7, 5, unstable))
                    .map_err(draw_err)?;
            }
        }
        let (a, b) = (padded(iu0, iu1, 0.05).start, padded(iu0, iu1, 0.05).end);
        ic.draw_series(LineSeries::new([(a, 0.0), (lim, 0.0)], thin_s))
            .map_err(draw_err)?;
        ic.draw_series(DashedLineSeries::new([(lim, 0.0), (b, 0.0)], 6, 5, thin_u))
            .map_err(draw_err)?;
        ic.draw_series([TriangleMarker::new((vu, vw), 8, BLACK.filled())])
            .map_err(draw_err)?;
        ic.draw_series([Circle::new((lim, 0.0), 4, BLACK.filled())])
            .map_err(draw_err)?;
        inset
            .draw(&Rectangle::new(
                [(0, 0), (w as i32 * 40 / 100 - 1, h as i32 * 36 / 100 - 1)],
                ShapeStyle::from(&BLACK),
            ))
            .map_err(draw_err)?;
        Ok(())
    }
}
