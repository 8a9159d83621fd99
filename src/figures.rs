//! The paper's three figures, computed by omni and drawn with plotters as SVG and PNG.
//!
//! - `fig2`: phase curves of the free vehicle (`omniwheel`) projected on the plane ν₁ = 0 at a
//!   level k of the linear integral, integrated with omni's ODE layer; the singular line ν₃ = 0
//!   with its stable (ν₂ < 0) and unstable (ν₂ > 0) halves; arrows for the direction of motion.
//! - `fig3`: the bifurcation diagram (u₂, ω) of the steady motions of `omniwheel-controlled`:
//!   the rotary parabola with its exact stability intervals (solid stable, dashed unstable),
//!   the vertex, the exact critical points ω± (Hopf points, with l₁), and the rectilinear
//!   motions ω = 0.
//! - `fig4`: the domains I (f ≥ 0) and II (f < 0) in a section σ/ρ = const, axes λ and
//!   r = √(σ² + ρ²), from the certified sweep ([`crate::numeric::sweep`]) with the exact
//!   boundary.
//!
//! Text is drawn with DejaVu Sans, embedded (`src/figures/DejaVuSans.ttf`, Bitstream Vera
//! licence with public-domain DejaVu changes, `DejaVuSans-LICENSE.txt`): the PNG needs no
//! system font; the SVG names the family `DejaVu Sans, sans-serif`.

mod fig2;
mod fig3;
mod fig4;
pub mod sweep;

pub use fig2::{phase_curves, PhaseCurve, PhasePortrait};
pub use fig3::{bifurcation_diagram, BifurcationDiagram, Branch};
pub use fig4::{domains, DomainFigure};

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// How finely the figures are computed: [`Detail::Full`] for `omni figures`, [`Detail::Draft`]
/// for quick checks (fewer curves and samples, a coarser sweep).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Detail {
    /// The published resolution.
    #[default]
    Full,
    /// A quick, coarse version (the tests).
    Draft,
}

/// Why a figure could not be made.
#[derive(Debug)]
pub enum FigureError {
    /// Computing the figure's data failed.
    Compute(String),
    /// Drawing failed.
    Draw(String),
    /// A file could not be written.
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        error: std::io::Error,
    },
}

impl std::fmt::Display for FigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FigureError::Compute(e) => write!(f, "computing a figure: {e}"),
            FigureError::Draw(e) => write!(f, "drawing a figure: {e}"),
            FigureError::Write { path, error } => write!(f, "{}: {error}", path.display()),
        }
    }
}

impl std::error::Error for FigureError {}

/// The pixel size of every figure.
pub const SIZE: (u32, u32) = (960, 720);

/// The font family the figures name.
pub(crate) const FONT: &str = "DejaVu Sans";

static FONT_BYTES: &[u8] = include_bytes!("figures/DejaVuSans.ttf");

fn register_font() -> Result<(), FigureError> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(FigureError::Draw("the embedded font does not load".into()))
    }
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError::Draw(e.to_string())
}

/// Something that draws itself on any plotters backend.
pub(crate) trait Drawable {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static;
}

/// Renders to an SVG string.
pub(crate) fn render_svg<F: Drawable>(fig: &F) -> Result<String, FigureError> {
    register_font()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        fig.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Renders to a PNG file.
pub(crate) fn render_png<F: Drawable>(fig: &F, path: &Path) -> Result<(), FigureError> {
    register_font()?;
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    fig.draw(&root)?;
    root.present().map_err(|e| FigureError::Write {
        path: path.to_path_buf(),
        error: std::io::Error::other(e.to_string()),
    })?;
    Ok(())
}

fn write_pair<F: Drawable>(fig: &F, dir: &Path, name: &str) -> Result<[PathBuf; 2], FigureError> {
    let svg_path = dir.join(format!("{name}.svg"));
    let png_path = dir.join(format!("{name}.png"));
    let svg = render_svg(fig)?;
    std::fs::write(&svg_path, svg).map_err(|error| FigureError::Write {
        path: svg_path.clone(),
        error,
    })?;
    render_png(fig, &png_path)?;
    Ok([svg_path, png_path])
}

/// Computes the three figures and writes `fig2`, `fig3`, `fig4` as `.svg` and `.png` into
/// `dir` (created if missing). Returns the files written, in order.
pub fn write_figures(dir: &Path, detail: Detail) -> Result<Vec<PathBuf>, FigureError> {
    std::fs::create_dir_all(dir).map_err(|error| FigureError::Write {
        path: dir.to_path_buf(),
        error,
    })?;
    let mut out = Vec::new();
    out.extend(write_pair(&phase_curves(detail)?, dir, "fig2")?);
    out.extend(write_pair(&bifurcation_diagram(detail)?, dir, "fig3")?);
    out.extend(write_pair(&domains(detail)?, dir, "fig4")?);
    Ok(out)
}

/// The text style of labels at `size` pixels.
pub(crate) fn text(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// Pads a data range by a fraction on each side: of its width, or, for a range of one value,
/// of that value's size (of 1 at 0), so that data of any scale keep their shape.
pub(crate) fn padded(lo: f64, hi: f64, frac: f64) -> std::ops::Range<f64> {
    let width = (hi - lo).abs();
    let size = lo.abs().max(hi.abs());
    let d = if width > 0.0 {
        width
    } else if size > 0.0 {
        size
    } else {
        1.0
    } * frac;
    (lo - d)..(hi + d)
}

/// A filled arrowhead at backend pixel `tip`, pointing along the pixel direction (dx, dy).
pub(crate) fn arrowhead(tip: (i32, i32), dir: (f64, f64), size: f64) -> Vec<(i32, i32)> {
    let n = (dir.0 * dir.0 + dir.1 * dir.1).sqrt().max(1e-12);
    let (ux, uy) = (dir.0 / n, dir.1 / n);
    let (px, py) = (-uy, ux);
    let base = (tip.0 as f64 - ux * size, tip.1 as f64 - uy * size);
    let w = size * 0.45;
    vec![
        tip,
        (
            (base.0 + px * w).round() as i32,
            (base.1 + py * w).round() as i32,
        ),
        (
            (base.0 - px * w).round() as i32,
            (base.1 - py * w).round() as i32,
        ),
    ]
}
