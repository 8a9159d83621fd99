//! Fig. 2: phase curves of the free vehicle projected on the plane ν₁ = 0.
//!
//! On the level k of the linear integral, A₃ν₃ − κA₃ν₁ = k gives ν₁ = (A₃ν₃ − k)/(κA₃), and
//! the motion projects to curves in (ν₂, ν₃): concentric ellipses A₂ν₂² + (C/κ)(ν₃ − k/A₃)² =
//! const (C = A₁/κ − κA₃, `docs/paper.md`) about the steady rotation (0, k/A₃). Those that
//! meet the singular line ν₃ = 0 (rectilinear motions) split into arcs from an unstable
//! rectilinear motion (ν₂ > 0) to a stable one (ν₂ < 0). Each curve is integrated from its
//! point on ν₂ = 0, forward and backward, by omni's ODE layer on the generated code of
//! `omniwheel`.

use super::{arrowhead, draw_err, padded, text, Detail, Drawable, FigureError};
use crate::NonholonomicModel;
use omni_core::numeric::ode::{FnSystem, Options, Output, Problem};
use plotters::prelude::*;

/// One projected phase curve.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseCurve {
    /// (ν₂, ν₃) along the motion, in time order.
    pub points: Vec<(f64, f64)>,
    /// Whether it is a closed curve (periodic ν); otherwise an arc between two points of
    /// ν₃ = 0, approached as t → ±∞.
    pub closed: bool,
    /// The full state ν = (ν₁, ν₂, ν₃) at the points.
    pub nu: Vec<[f64; 3]>,
}

/// The data of Fig. 2.
#[derive(Clone, Debug, PartialEq)]
pub struct PhasePortrait {
    /// (λ, Λ, ρ, σ).
    pub params: [f64; 4],
    /// The level k of the linear integral ∂T*/∂ν₃ / (MR²) = A₃ν₃ − κA₃ν₁.
    pub k: f64,
    /// ν₃ of the steady rotation, k/A₃.
    pub centre: f64,
    /// The curves.
    pub curves: Vec<PhaseCurve>,
    /// The ellipse constants: A₂ and C/κ, in A₂ν₂² + (C/κ)(ν₃ − centre)² = const.
    pub ellipse: (f64, f64),
}

/// The parameters of the figure: (λ, Λ, ρ, σ) with ρ > 0, as the paper assumes.
pub const PARAMS: [f64; 4] = [0.5, 1.0, 1.0, 0.5];

/// Computes Fig. 2's curves.
pub fn phase_curves(detail: Detail) -> Result<PhasePortrait, FigureError> {
    let [l, big_l, rho, sigma] = PARAMS;
    let model =
        crate::models::OmniVehicle::from_parameter_values(&[l, big_l, rho, sigma, 1.0, 1.0]);
    let l2 = l * l;
    let (a1, a2, a3) = (
        1.0 + l2,
        1.0 + 2.0 * l2,
        1.0 + (2.0 * sigma * sigma + rho * rho) * l2,
    );
    let ka3 = rho * l2;
    let kappa = ka3 / a3;
    let c = a1 / kappa - kappa * a3;
    // k = A₃ puts the steady rotation at ν₃ = 1.
    let k = a3;
    let centre = k / a3;
    let (closed, open): (&[f64], &[f64]) = match detail {
        Detail::Full => (&[0.2, 0.4, 0.6, 0.8], &[1.2, 1.45, 1.75]),
        Detail::Draft => (&[0.5], &[1.4]),
    };
    let samples = match detail {
        Detail::Full => 600,
        Detail::Draft => 120,
    };
    let nu1 = |nu3: f64| (a3 * nu3 - k) / ka3;
    let mut curves = Vec::new();
    // Linear frequency about the centre: ω² = centre²/(Λ²A₂κC); one period and a little.
    let period = std::f64::consts::TAU * (big_l * big_l * a2 * kappa * c).sqrt() / centre;
    for &d in closed {
        let start = [nu1(centre + d), 0.0, centre + d];
        let fwd = integrate(&model, start, 1.02 * period * (1.0 + d), samples, false)?;
        let pts = close_once(&fwd, centre);
        curves.push(curve(pts, true));
    }
    for &d in open {
        for s in [centre + d, centre - d] {
            let start = [nu1(s), 0.0, s];
            let t = 6.0 * period;
            let back = integrate(&model, start, t, samples, true)?;
            let fwd = integrate(&model, start, t, samples, false)?;
            let mut pts: Vec<[f64; 3]> = back.into_iter().rev().collect();
            pts.pop();
            pts.extend(fwd);
            curves.push(curve(pts, false));
        }
    }
    Ok(PhasePortrait {
        params: PARAMS,
        k,
        centre,
        curves,
        ellipse: (a2, c / kappa),
    })
}

fn curve(nu: Vec<[f64; 3]>, closed: bool) -> PhaseCurve {
    PhaseCurve {
        points: nu.iter().map(|v| (v[1], v[2])).collect(),
        closed,
        nu,
    }
}

/// ν at `samples + 1` equally spaced times on [0, t] (backward in time when `back`).
fn integrate<M: NonholonomicModel>(
    model: &M,
    nu0: [f64; 3],
    t: f64,
    samples: usize,
    back: bool,
) -> Result<Vec<[f64; 3]>, FigureError> {
    let dim = 9;
    let mut y0 = vec![0.0; dim];
    y0[6..9].copy_from_slice(&nu0);
    let sign = if back { -1.0 } else { 1.0 };
    let sys = FnSystem::new(dim, |_t, y: &[f64], dy: &mut [f64]| {
        model.state_derivative(y, dy);
        for v in dy.iter_mut() {
            *v *= sign;
        }
    });
    let times: Vec<f64> = (0..=samples)
        .map(|i| (t * i as f64 / samples as f64).min(t))
        .collect();
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-12,
        output: Output::Times(times),
        ..Options::default()
    };
    let sol = Problem::new(sys, 0.0, t, &y0)
        .options(opts)
        .solve()
        .map_err(|e| FigureError::Compute(e.to_string()))?;
    Ok(sol.samples().map(|(_, y)| [y[6], y[7], y[8]]).collect())
}

/// The samples up to one turn about (0, centre) in the (ν₂, ν₃) plane, closed at the start.
fn close_once(pts: &[[f64; 3]], centre: f64) -> Vec<[f64; 3]> {
    let angle = |v: &[f64; 3]| (v[2] - centre).atan2(v[1]);
    let mut total = 0.0;
    let mut out = vec![pts[0]];
    for w in pts.windows(2) {
        let mut d = angle(&w[1]) - angle(&w[0]);
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        } else if d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        total += d;
        if total.abs() >= std::f64::consts::TAU {
            break;
        }
        out.push(w[1]);
    }
    out.push(pts[0]);
    out
}

impl Drawable for PhasePortrait {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for c in &self.curves {
            for &(x, y) in &c.points {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        let [l, big_l, rho, sigma] = self.params;
        let title = format!(
            "Free vehicle on the plane ν₁ = 0 (λ = {l}, Λ = {big_l}, ρ = {rho}, σ = {sigma}, k = {:.4})",
            self.k
        );
        let mut chart = ChartBuilder::on(root)
            .caption(title, text(22))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(70)
            .build_cartesian_2d(
                padded(x0, x1, 0.04),
                (y0 - 0.05 * (y1 - y0))..(y1 + 0.42 * (y1 - y0)),
            )
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("ν₂")
            .y_desc("ν₃")
            .axis_desc_style(text(24))
            .label_style(text(18))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(draw_err)?;
        let closed_style = ShapeStyle::from(&RGBColor(31, 94, 168)).stroke_width(2);
        let open_style = ShapeStyle::from(&RGBColor(200, 90, 20)).stroke_width(2);
        let mut first_closed = true;
        let mut first_open = true;
        for c in &self.curves {
            let style = if c.closed { closed_style } else { open_style };
            let s = chart
                .draw_series(LineSeries::new(c.points.iter().copied(), style))
                .map_err(draw_err)?;
            if c.closed && first_closed {
                first_closed = false;
                s.label("closed curves: periodic ν₁, ν₂, ν₃")
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], closed_style)
                    });
            } else if !c.closed && first_open {
                first_open = false;
                s.label("curves from ν₂ > 0 to ν₂ < 0 on ν₃ = 0")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], open_style));
            }
        }
        // The singular line ν₃ = 0: rectilinear motions, stable for ν₂ < 0, unstable for ν₂ > 0.
        let (xa, xb) = (padded(x0, x1, 0.04).start, padded(x0, x1, 0.04).end);
        let line = ShapeStyle::from(&BLACK).stroke_width(4);
        chart
            .draw_series(LineSeries::new([(xa, 0.0), (0.0, 0.0)], line))
            .map_err(draw_err)?
            .label("ν₃ = 0, ν₂ < 0: stable rectilinear motions")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], line));
        let dashed = ShapeStyle::from(&BLACK).stroke_width(3);
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, 0.0), (xb, 0.0)],
                10,
                7,
                dashed,
            ))
            .map_err(draw_err)?
            .label("ν₃ = 0, ν₂ > 0: unstable rectilinear motions")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], dashed));
        chart
            .draw_series([Circle::new((0.0, self.centre), 6, BLACK.filled())])
            .map_err(draw_err)?
            .label("steady rotation ν = (0, 0, k/A₃)")
            .legend(|(x, y)| Circle::new((x + 12, y), 5, BLACK.filled()));
        // Arrows: on each closed curve at its two points on ν₂ = 0, on each arc at its start
        // (on ν₂ = 0), pointing along the motion.
        let mut heads = Vec::new();
        for c in &self.curves {
            let idx: Vec<usize> = if c.closed {
                let far = (0..c.points.len())
                    .max_by(|&a, &b| {
                        let d = |i: usize| (c.points[i].1 - c.points[0].1).abs();
                        d(a).total_cmp(&d(b))
                    })
                    .unwrap_or(0);
                vec![0, far]
            } else {
                vec![c.points.len() / 2]
            };
            for i in idx {
                // A few samples on: consecutive ones can share a pixel.
                let j = (i + 4).min(c.points.len() - 1);
                let i0 = if j == i { i.saturating_sub(1) } else { i };
                let p = chart.backend_coord(&c.points[i0]);
                let q = chart.backend_coord(&c.points[j]);
                let dir = ((q.0 - p.0) as f64, (q.1 - p.1) as f64);
                if dir.0 != 0.0 || dir.1 != 0.0 {
                    let color = if c.closed {
                        RGBColor(31, 94, 168)
                    } else {
                        RGBColor(200, 90, 20)
                    };
                    heads.push((
                        arrowhead(chart.backend_coord(&c.points[i]), dir, 16.0),
                        color,
                    ));
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(text(17))
            .draw()
            .map_err(draw_err)?;
        for (h, color) in heads {
            root.draw(&Polygon::new(h, color.filled()))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}
