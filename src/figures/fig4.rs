//! Fig. 4: the domains I (f ≥ 0: no critical point, the rotary motions stable for every u₂)
//! and II (f < 0: critical points ω±, subcritical Hopf points with unstable cycles) in a
//! section σ/ρ = const, on the paper's axes λ and r = √(σ² + ρ²). The shading is the
//! certified sweep ([`crate::numeric::sweep`]) cell by cell; the boundary curve is the root of
//! the exact quadratic f along each ray.

use super::{draw_err, text, Detail, Drawable, FigureError};
use crate::numeric::sweep::{boundary_r, sweep, Domain, DomainConditions, Grid, Progress, Section};
use plotters::prelude::*;

/// The data of Fig. 4.
#[derive(Clone, Debug, PartialEq)]
pub struct DomainFigure {
    /// The classified grid.
    pub grid: Grid,
    /// The boundary of domain II: (λ, r) on its lower and upper branch.
    pub lower: Vec<(f64, f64)>,
    /// The upper branch.
    pub upper: Vec<(f64, f64)>,
}

/// σ/ρ of the section.
pub const RATIO: f64 = 0.5;

/// The section's ranges: λ ∈ [0, 0.32], r ∈ [0, 12].
pub const LAMBDA_RANGE: (f64, f64) = (0.0, 0.32);
/// See [`LAMBDA_RANGE`].
pub const R_RANGE: (f64, f64) = (0.0, 12.0);

/// Computes Fig. 4's data.
pub fn domains(detail: Detail) -> Result<DomainFigure, FigureError> {
    let cond = DomainConditions::get().map_err(|e| FigureError::Compute(e.to_string()))?;
    let (n_lambda, n_r) = match detail {
        Detail::Full => (320, 240),
        Detail::Draft => (64, 48),
    };
    let section = Section {
        ratio: RATIO,
        lambda: LAMBDA_RANGE,
        r: R_RANGE,
        n_lambda,
        n_r,
    };
    let grid =
        sweep(cond, &section, Progress::Auto).map_err(|e| FigureError::Compute(e.to_string()))?;
    let (mut lower, mut upper) = (Vec::new(), Vec::new());
    let steps = 4 * n_lambda;
    for i in 1..=steps {
        let l = LAMBDA_RANGE.0 + (LAMBDA_RANGE.1 - LAMBDA_RANGE.0) * i as f64 / steps as f64;
        let rs = boundary_r(cond, RATIO, l);
        if let [a, b] = rs[..] {
            lower.push((l, a));
            upper.push((l, b));
        }
    }
    Ok(DomainFigure { grid, lower, upper })
}

impl Drawable for DomainFigure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        let s = &self.grid.section;
        let title = format!("Domains I and II in the section σ/ρ = {}", s.ratio);
        let mut chart = ChartBuilder::on(root)
            .caption(title, text(24))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(70)
            .build_cartesian_2d(s.lambda.0..s.lambda.1, s.r.0..s.r.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("λ")
            .y_desc("r = √(σ² + ρ²)")
            .axis_desc_style(text(24))
            .label_style(text(18))
            .disable_mesh()
            .draw()
            .map_err(draw_err)?;
        // Domain II cells, merged into runs along λ (a few rectangles per row).
        let fill = RGBColor(250, 200, 150).filled();
        let (dl, dr) = (
            (s.lambda.1 - s.lambda.0) / s.n_lambda as f64,
            (s.r.1 - s.r.0) / s.n_r as f64,
        );
        let mut rects = Vec::new();
        for j in 0..s.n_r {
            let mut i = 0;
            while i < s.n_lambda {
                if self.grid.at(i, j) == Domain::II {
                    let start = i;
                    while i < s.n_lambda && self.grid.at(i, j) == Domain::II {
                        i += 1;
                    }
                    let y = s.r.0 + dr * j as f64;
                    rects.push(Rectangle::new(
                        [
                            (s.lambda.0 + dl * start as f64, y),
                            (s.lambda.0 + dl * i as f64, y + dr),
                        ],
                        fill,
                    ));
                } else {
                    i += 1;
                }
            }
        }
        chart
            .draw_series(rects)
            .map_err(draw_err)?
            .label("II: f(λ, ρ, σ) < 0, critical points ω±, unstable cycles")
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 24, y + 7)], fill));
        chart
            .draw_series([Rectangle::new([(0.0, 0.0), (0.0, 0.0)], WHITE.filled())])
            .map_err(draw_err)?
            .label("I: f ≥ 0, rotary motions stable for every u₂")
            .legend(|(x, y)| {
                Rectangle::new([(x, y - 7), (x + 24, y + 7)], ShapeStyle::from(&BLACK))
            });
        let edge = ShapeStyle::from(&BLACK).stroke_width(2);
        let mut boundary: Vec<(f64, f64)> = self.lower.clone();
        boundary.extend(self.upper.iter().rev().copied());
        // The runs of the boundary inside the plotted range: where the curve leaves through
        // the top of the plot it is cut there, not drawn along the plot's edge (which is no
        // part of f = 0).
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (l, r) in boundary {
            if r <= s.r.1 {
                runs.last_mut().expect("one run at least").push((l, r));
            } else if runs.last().is_some_and(|run| !run.is_empty()) {
                runs.push(Vec::new());
            }
        }
        runs.retain(|run| run.len() > 1);
        for (k, run) in runs.into_iter().enumerate() {
            let series = chart
                .draw_series(LineSeries::new(run, edge))
                .map_err(draw_err)?;
            if k == 0 {
                series
                    .label("f = 0 (exact, along each ray)")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], edge));
            }
        }
        // The region labels, at a point of each domain.
        let mut label_ii = None;
        let mut best = 0usize;
        for j in 0..s.n_r {
            let run = (0..s.n_lambda)
                .filter(|&i| self.grid.at(i, j) == Domain::II)
                .count();
            if run > best {
                best = run;
                let mid = (0..s.n_lambda)
                    .filter(|&i| self.grid.at(i, j) == Domain::II)
                    .nth(run / 2)
                    .unwrap_or(0);
                label_ii = Some((s.lambda_at(mid), s.r_at(j)));
            }
        }
        if let Some(p) = label_ii {
            chart
                .draw_series([Text::new("II", p, text(40))])
                .map_err(draw_err)?;
        }
        chart
            .draw_series([Text::new(
                "I",
                (
                    s.lambda.0 + 0.9 * (s.lambda.1 - s.lambda.0),
                    s.r.0 + 0.6 * (s.r.1 - s.r.0),
                ),
                text(40),
            )])
            .map_err(draw_err)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(text(17))
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}
