//! Vehicles on N ideal omniwheels, from the layout of the wheels on the body.
//!
//! An ideal omniwheel rolls without slipping in its own plane and slides freely across it (its
//! rollers have no inertia and no friction). Wheel i sits at the point Pᵢ of the body, with
//! coordinates pᵢ = (pᵢₓ, pᵢᵧ) in the body axes of the centre of mass S, measured in wheel
//! radii R, and its plane is spanned by the unit vector eᵢ (the direction in which it rolls
//! forward). Rolling without slip in that direction is
//!
//! ```text
//! R χ̇ᵢ = eᵢ · v_{Pᵢ} = eᵢ · (v_S + θ̇ k × R pᵢ),
//! ```
//!
//! and with the paper's pseudovelocities (ν₁, ν₂ the body-frame components of v_S divided by R,
//! ν₃ = Λθ̇) this is row i of the constraint matrix:
//!
//! ```text
//! χ̇ᵢ = eᵢₓ ν₁ + eᵢᵧ ν₂ + (pᵢₓ eᵢᵧ − pᵢᵧ eᵢₓ)/Λ · ν₃.
//! ```
//!
//! The paper's vehicle is the layout p₁ = (Λσ, ·), e₁ = (0, 1); e₂ = (−1, 0) with p₂ᵧ = Λρ;
//! p₃ = (−Λσ, ·), e₃ = (0, −1): its Ξ is ((0, 1, σ), (−1, 0, ρ), (0, −1, σ)).
//!
//! The kinetic energy is the paper's: 2T = M(ẋ² + ẏ²) + Λ²MR²θ̇² + λ²MR² Σ χ̇ᵢ², and the
//! equations are divided by MR². Positions and directions are exact expressions in the
//! expression language (rationals, `sqrt(3)/2`, symbols declared with
//! [`OmniwheelLayout::parameter`]); each direction is checked to be a unit vector exactly.

use super::ast::Key;
use super::builder::{SpecBuilder, SpecError};
use crate::algebra::{RatFunc, Sign};
use crate::mechanics::ModelSpec;

/// One ideal omniwheel: its position on the body and its rolling direction, as expressions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Omniwheel {
    /// (pₓ, pᵧ): the wheel's centre in the body axes of S, in wheel radii.
    pub position: [String; 2],
    /// (eₓ, eᵧ): the unit vector along which the wheel rolls forward.
    pub direction: [String; 2],
}

/// A vehicle on ideal omniwheels, described by the layout of its wheels: builds the same
/// [`ModelSpec`] as a derive description with the constraint matrix written out.
///
/// ```
/// use omni_core::mechanics::OmniwheelLayout;
/// use omni_core::algebra::Sign;
/// // Three wheels at the vertices of a regular triangle, rolling along its circumcircle.
/// let spec = OmniwheelLayout::new("triangle")
///     .parameter("d", Sign::Positive)
///     .wheel(["0", "d"], ["-1", "0"])
///     .wheel(["-sqrt(3)/2*d", "-d/2"], ["1/2", "-sqrt(3)/2"])
///     .wheel(["sqrt(3)/2*d", "-d/2"], ["1/2", "sqrt(3)/2"])
///     .build()
///     .unwrap();
/// assert_eq!(spec.m(), 3);
/// ```
#[derive(Clone, Debug, Default)]
pub struct OmniwheelLayout {
    name: String,
    params: Vec<(String, Sign)>,
    wheels: Vec<Omniwheel>,
    friction: Option<String>,
}

/// At most this many wheels (the coordinates are x, y, θ and one angle per wheel).
pub const MAX_WHEELS: usize = 64;

impl OmniwheelLayout {
    /// Starts a layout with the model's name and no wheels.
    pub fn new(name: &str) -> Self {
        OmniwheelLayout {
            name: name.to_string(),
            ..Default::default()
        }
    }

    /// Declares a parameter of the layout (a distance, an angle's cosine) with its sign.
    /// λ, Λ, M and R are always declared (positive).
    pub fn parameter(mut self, name: &str, sign: Sign) -> Self {
        self.params.push((name.to_string(), sign));
        self
    }

    /// Adds a wheel at `position` (body axes of S, in wheel radii) rolling along the unit
    /// vector `direction`.
    pub fn wheel(mut self, position: [&str; 2], direction: [&str; 2]) -> Self {
        self.wheels.push(Omniwheel {
            position: position.map(str::to_string),
            direction: direction.map(str::to_string),
        });
        self
    }

    /// Viscous friction on every wheel axle: the torque −cMR² χ̇ᵢ on wheel i, through the
    /// Rayleigh function Φ = −(c/2)MR² Σ χ̇ᵢ², so that c is the coefficient of the equations
    /// divided by MR² (the convention of the paper's §2).
    pub fn axle_friction(mut self, c: &str) -> Self {
        self.friction = Some(c.to_string());
        self
    }

    /// The wheels, in order.
    pub fn wheels(&self) -> &[Omniwheel] {
        &self.wheels
    }

    /// Row i of Ξ as expressions: (eₓ, eᵧ, (pₓeᵧ − pᵧeₓ)/Λ).
    fn row(w: &Omniwheel) -> [String; 3] {
        let [px, py] = &w.position;
        let [ex, ey] = &w.direction;
        [
            ex.clone(),
            ey.clone(),
            format!("(({px})*({ey}) - ({py})*({ex}))/Lambda"),
        ]
    }

    /// The description as a [`SpecBuilder`], to add forces, inputs or a potential energy
    /// before building.
    pub fn spec_builder(&self) -> Result<SpecBuilder, SpecError> {
        let n = self.wheels.len();
        if n == 0 || n > MAX_WHEELS {
            return Err(SpecError {
                key: Key::ConstraintMatrix,
                message: format!(
                    "an omniwheel layout needs between 1 and {MAX_WHEELS} wheels, not {n}"
                ),
            });
        }
        let chis: Vec<String> = (1..=n).map(|i| format!("chi{i}")).collect();
        let mut coords = vec!["x", "y", "theta"];
        coords.extend(chis.iter().map(String::as_str));
        let rows: Vec<[String; 3]> = self.wheels.iter().map(Self::row).collect();
        let entries: Vec<Vec<&str>> = rows
            .iter()
            .map(|r| r.iter().map(String::as_str).collect())
            .collect();
        let entries: Vec<&[&str]> = entries.iter().map(Vec::as_slice).collect();
        let chi_refs: Vec<&str> = chis.iter().map(String::as_str).collect();
        let wheel_energy = chis
            .iter()
            .map(|c| format!("dot({c})^2"))
            .collect::<Vec<_>>()
            .join(" + ");
        let mut b = SpecBuilder::new(&self.name)
            .parameter_display("lambda", Sign::Positive, "λ", "\\lambda")
            .parameter_display("Lambda", Sign::Positive, "Λ", "\\Lambda")
            .parameter("M", Sign::Positive)
            .parameter("R", Sign::Positive);
        for (name, sign) in &self.params {
            b = b.parameter(name, *sign);
        }
        if let Some(c) = &self.friction {
            b = b.parameter(c, Sign::Positive);
        }
        b = b
            .coordinates(&coords)
            .pseudovelocities(&["nu1", "nu2", "nu3"])
            .kinematics("x", "R*cos(theta)*nu1 - R*sin(theta)*nu2")
            .kinematics("y", "R*sin(theta)*nu1 + R*cos(theta)*nu2")
            .kinematics("theta", "nu3/Lambda")
            .constraint_matrix(&chi_refs, &entries)
            .kinetic_energy(&format!(
                "(M*(dot(x)^2 + dot(y)^2) + Lambda^2*M*R^2*dot(theta)^2 \
                 + lambda^2*M*R^2*({wheel_energy}))/2"
            ))
            .normalize("M*R^2");
        if let Some(c) = &self.friction {
            let squares = rows
                .iter()
                .map(|[a, b, k]| format!("(({a})*nu1 + ({b})*nu2 + ({k})*nu3)^2"))
                .collect::<Vec<_>>()
                .join(" + ");
            b = b.dissipation(&format!("-({c})*M*R^2/2*({squares})"));
        }
        Ok(b)
    }

    /// Validates the layout (each rolling direction a unit vector, exactly) and builds the
    /// spec.
    pub fn build(self) -> Result<ModelSpec, SpecError> {
        let spec = self.spec_builder()?.build()?;
        for (i, &row) in spec.constraint_rows.iter().enumerate() {
            let e = spec.map.row(row);
            let norm = &(&e[0] * &e[0]) + &(&e[1] * &e[1]);
            if norm != RatFunc::one() {
                let w = &self.wheels[i];
                return Err(SpecError {
                    key: Key::ConstraintMatrix,
                    message: format!(
                        "wheel {}: the rolling direction ({}, {}) is not a unit vector \
                         (the sum of the squares of its components must be 1)",
                        i + 1,
                        w.direction[0],
                        w.direction[1]
                    ),
                });
            }
        }
        Ok(spec)
    }
}
