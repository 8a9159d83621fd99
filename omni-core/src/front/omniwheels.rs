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

use super::ast::{Attrs, Entry, Expr, Key, List, Name, Param, Xi};
use super::builder::{SpecBuilder, SpecError};
use super::expr::{parse_expr, Scope};
use super::Ctxt;
use crate::algebra::{RatFunc, Sign, Symbols, Q};
use crate::mechanics::ModelSpec;
use num_bigint::BigInt;
use num_traits::ToPrimitive;
use proc_macro2::{Delimiter, Group, Span, TokenStream, TokenTree};
use quote::quote_spanned;
use syn::parse::Parser;

/// The pseudovelocities of every layout: the body-frame components of v_S over R, and Λθ̇.
const PSEUDOVELOCITIES: [&str; 3] = ["nu1", "nu2", "nu3"];

/// The rows of q̇ = V(q)ν for x, y, θ (the wheels' rows are Ξ).
const KINEMATICS: [(&str, &str); 3] = [
    ("x", "R*cos(theta)*nu1 - R*sin(theta)*nu2"),
    ("y", "R*sin(theta)*nu1 + R*cos(theta)*nu2"),
    ("theta", "nu3/Lambda"),
];

/// The equations are divided by MR², as the paper's.
const NORMALIZE: &str = "M*R^2";

/// The parameters the layout's kinetic energy and kinematics use: (symbol, what it is).
const PARAMETERS: [(&str, &str); 4] = [
    ("lambda", "λ, the wheel's axial moment of inertia J = λ²MR²"),
    ("Lambda", "Λ, the body's moment of inertia I_S = Λ²MR²"),
    ("M", "M, the total mass"),
    ("R", "R, the wheel radius"),
];

/// 2T = M(ẋ² + ẏ²) + Λ²MR²θ̇² + λ²MR² Σ χ̇ᵢ² for n wheels.
fn kinetic_energy(n: usize) -> String {
    let wheels = (1..=n)
        .map(|i| format!("dot(chi{i})^2"))
        .collect::<Vec<_>>()
        .join(" + ");
    format!("(M*(dot(x)^2 + dot(y)^2) + Lambda^2*M*R^2*dot(theta)^2 + lambda^2*M*R^2*({wheels}))/2")
}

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
            .pseudovelocities(&PSEUDOVELOCITIES)
            .kinematics(KINEMATICS[0].0, KINEMATICS[0].1)
            .kinematics(KINEMATICS[1].0, KINEMATICS[1].1)
            .kinematics(KINEMATICS[2].0, KINEMATICS[2].1)
            .constraint_matrix(&chi_refs, &entries)
            .kinetic_energy(&kinetic_energy(n))
            .normalize(NORMALIZE);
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

/// One wheel of `omniwheels(...)` as written: its position's tokens, and its rolling direction
/// as tokens of exact numbers (from an angle, or the unit vector written).
#[derive(Clone, Debug)]
pub(crate) struct WrittenWheel {
    position: [TokenStream; 2],
    direction: [TokenStream; 2],
    span: Span,
}

/// cos(15°·j) for j = 0 … 6, exactly.
const COS_15: [&str; 7] = [
    "1",
    "(sqrt(6) + sqrt(2))/4",
    "sqrt(3)/2",
    "sqrt(2)/2",
    "1/2",
    "(sqrt(6) - sqrt(2))/4",
    "0",
];

/// (cos, sin) of k·15°, exactly, as expressions.
fn direction_of(k: usize) -> [String; 2] {
    let cos = |k: usize| -> String {
        let k = k % 24;
        match k {
            0..=6 => COS_15[k].to_string(),
            7..=12 => format!("-({})", COS_15[12 - k]),
            13..=18 => format!("-({})", COS_15[k - 12]),
            _ => COS_15[24 - k].to_string(),
        }
    };
    [cos(k), cos(k + 18)]
}

/// Tokens of generated text, placed at `at` (so that an error in them points at the key).
fn tokens(text: &str, at: Span) -> TokenStream {
    fn respan(ts: TokenStream, at: Span) -> TokenStream {
        ts.into_iter()
            .map(|tt| match tt {
                TokenTree::Group(g) => {
                    let mut n = Group::new(g.delimiter(), respan(g.stream(), at));
                    n.set_span(at);
                    TokenTree::Group(n)
                }
                mut other => {
                    other.set_span(at);
                    other
                }
            })
            .collect()
    }
    respan(text.parse().expect("generated text is valid tokens"), at)
}

/// An exact constant: an expression of numbers and `sqrt` of rationals (no symbol).
fn constant(ts: &TokenStream, what: &str, at: Span) -> syn::Result<RatFunc> {
    let symbols = Symbols::new();
    let scope = Scope {
        what,
        ..Scope::everything(&symbols)
    };
    let parser = |input: syn::parse::ParseStream| {
        let e = parse_expr(input, &scope)?;
        if !input.is_empty() {
            return Err(input.error("unexpected token after the end of the expression"));
        }
        Ok(e)
    };
    parser.parse2(ts.clone()).map_err(|e| {
        syn::Error::new(
            super::items::span_of(ts, at),
            format!(
                "the rolling direction of an omniwheel is a fixed angle in degrees (a multiple \
                 of 15) or a unit vector of numbers such as `(3/5, 4/5)`: {e}"
            ),
        )
    })
}

/// The parts of a token stream between top-level commas (a trailing comma ends the last).
fn split_commas(ts: TokenStream) -> Vec<TokenStream> {
    let mut parts = vec![TokenStream::new()];
    for tt in ts {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => parts.push(TokenStream::new()),
            _ => parts
                .last_mut()
                .expect("nonempty")
                .extend(std::iter::once(tt)),
        }
    }
    if parts.last().is_some_and(TokenStream::is_empty) {
        parts.pop();
    }
    parts
}

/// The one parenthesized group a token stream is, if it is one.
fn parenthesized(ts: &TokenStream) -> Option<Group> {
    let mut it = ts.clone().into_iter();
    match (it.next(), it.next()) {
        (Some(TokenTree::Group(g)), None) if g.delimiter() == Delimiter::Parenthesis => Some(g),
        _ => None,
    }
}

/// The rolling direction: `angle` in degrees, a multiple of 15 (so that cos and sin are exact
/// in square roots), or `(e_x, e_y)`, numbers whose squares add up to 1 exactly.
fn direction(ts: &TokenStream, at: Span) -> syn::Result<[TokenStream; 2]> {
    let here = super::items::span_of(ts, at);
    if let Some(g) = parenthesized(ts) {
        let parts = split_commas(g.stream());
        let [ex, ey] = <[TokenStream; 2]>::try_from(parts)
            .map_err(|_| syn::Error::new(g.span(), "a rolling direction vector is `(e_x, e_y)`"))?;
        let (cx, cy) = (
            constant(&ex, "the rolling direction", g.span())?,
            constant(&ey, "the rolling direction", g.span())?,
        );
        if &(&cx * &cx) + &(&cy * &cy) != RatFunc::one() {
            return Err(syn::Error::new(
                g.span(),
                "the rolling direction is not a unit vector: the squares of its components \
                 must add up to 1 exactly",
            ));
        }
        return Ok([ex, ey]);
    }
    let angle = constant(ts, "the rolling direction's angle", at)?;
    let k = angle
        .as_constant()
        .and_then(|a| {
            let k = &a / &Q::int(15);
            k.is_integer().then(|| k.numer())
        })
        .and_then(|k| (k % BigInt::from(24)).to_i64())
        .ok_or_else(|| {
            syn::Error::new(
                here,
                "the rolling direction's angle is in degrees, a multiple of 15 (cos and sin \
                 are then exact in square roots); write another direction as a unit vector \
                 `(e_x, e_y)`",
            )
        })?;
    let k = usize::try_from(k.rem_euclid(24)).expect("in 0..24");
    Ok(direction_of(k).map(|t| tokens(&t, here)))
}

/// `omniwheels((x, y, angle), ...)`: each wheel's position in the body axes of S (in wheel
/// radii) and its rolling direction. `None` when a wheel cannot be read (reported).
pub(crate) fn wheels((ts, span): &(TokenStream, Span), cx: &mut Ctxt) -> Option<Vec<WrittenWheel>> {
    let key = Key::Omniwheels;
    let mut out = Vec::new();
    let mut ok = true;
    for part in split_commas(ts.clone()) {
        let at = super::items::span_of(&part, *span);
        let Some(g) = parenthesized(&part) else {
            let msg = format!("each omniwheel is `(x, y, angle)`: `{}`", key.example());
            cx.over(key, &part, at, msg);
            ok = false;
            continue;
        };
        let Ok([px, py, dir]) = <[TokenStream; 3]>::try_from(split_commas(g.stream())) else {
            let msg = format!(
                "an omniwheel is `(x, y, angle)` or `(x, y, (e_x, e_y))`: its position in the \
                 body axes of the centre of mass, in wheel radii, and its rolling direction: `{}`",
                key.example()
            );
            cx.at(key, g.span(), msg);
            ok = false;
            continue;
        };
        match direction(&dir, g.span()) {
            Ok(direction) => out.push(WrittenWheel {
                position: [px, py],
                direction,
                span: g.span(),
            }),
            Err(e) => {
                cx.push(key, e);
                ok = false;
            }
        }
    }
    if out.is_empty() && ok {
        cx.at(key, *span, "`omniwheels(...)` lists at least one wheel");
        return None;
    }
    if out.len() > MAX_WHEELS {
        let msg = format!("at most {MAX_WHEELS} omniwheels, not {}", out.len());
        cx.at(key, *span, msg);
        return None;
    }
    ok.then_some(out)
}

/// Writes the parts a layout stands for (coordinates x, y, θ, χ₁ … χₙ; pseudovelocities
/// ν₁, ν₂, ν₃; the kinematics; Ξ with rows (eₓ, eᵧ, (pₓeᵧ − pᵧeₓ)/Λ); the kinetic energy; the
/// normalization by MR²), exactly what [`OmniwheelLayout`] builds. A part given beside the
/// layout is an error. The key's span when a layout was expanded.
pub(crate) fn expand(a: &mut Attrs, cx: &mut Ctxt) -> Option<Span> {
    let layout = a.omniwheels.take()?;
    let at = layout.key;
    if clashes(a, cx) {
        return None;
    }
    let n = layout.value.len();
    let names = |list: Vec<String>| List {
        names: list.iter().map(|t| Name::new(t, at)).collect(),
        span: at,
    };
    let chis: Vec<String> = (1..=n).map(|i| format!("chi{i}")).collect();
    let coordinates = ["x", "y", "theta"]
        .into_iter()
        .map(str::to_string)
        .chain(chis.iter().cloned())
        .collect();
    let expr = |text: &str| Expr {
        tokens: tokens(text, at),
        span: at,
    };
    let entry = |value| Entry { key: at, value };
    a.coordinates = Some(entry(names(coordinates)));
    a.pseudovelocities = Some(entry(names(
        PSEUDOVELOCITIES.iter().map(|s| s.to_string()).collect(),
    )));
    a.kinematics = Some(Entry {
        key: at,
        value: KINEMATICS
            .iter()
            .map(|(q, row)| super::ast::Assign {
                name: Name::new(q, at),
                value: expr(row),
            })
            .collect(),
    });
    a.constraint_matrix = Some(Entry {
        key: at,
        value: Xi {
            rows_of: names(chis),
            rows: constraint_rows(&layout.value),
            span: at,
        },
    });
    a.kinetic_energy = Some(Entry {
        key: at,
        value: expr(&kinetic_energy(n)),
    });
    a.normalize = Some(Entry {
        key: at,
        value: expr(NORMALIZE),
    });
    Some(at)
}

/// Whether a part that a layout writes is also given beside it (each such part is an error).
fn clashes(a: &Attrs, cx: &mut Ctxt) -> bool {
    let given = [
        (Key::Coordinates, a.coordinates.as_ref().map(|e| e.key)),
        (
            Key::Pseudovelocities,
            a.pseudovelocities.as_ref().map(|e| e.key),
        ),
        (Key::Kinematics, a.kinematics.as_ref().map(|e| e.key)),
        (
            Key::ConstraintMatrix,
            a.constraint_matrix.as_ref().map(|e| e.key),
        ),
        (Key::KineticEnergy, a.kinetic_energy.as_ref().map(|e| e.key)),
        (Key::Normalize, a.normalize.as_ref().map(|e| e.key)),
    ];
    let mut clash = false;
    for (key, span) in given {
        if let Some(span) = span {
            let msg = format!(
                "`{key}` is given by `omniwheels(...)`: a layout writes the coordinates, \
                 pseudovelocities, kinematics, constraint matrix, kinetic energy and \
                 normalization of its vehicle (add forces, dissipation or a potential energy \
                 beside it)"
            );
            cx.at(key, span, msg);
            clash = true;
        }
    }
    clash
}

/// The rows (eₓ, eᵧ, (pₓeᵧ − pᵧeₓ)/Λ) of Ξ, one per wheel, spanned at the wheel.
fn constraint_rows(wheels: &[WrittenWheel]) -> Vec<(Vec<Expr>, Span)> {
    wheels
        .iter()
        .map(|w| {
            let ([px, py], [ex, ey]) = (&w.position, &w.direction);
            let lever = quote_spanned!(w.span=> ((#px)*(#ey) - (#py)*(#ex))/Lambda);
            let entry = |tokens: TokenStream| Expr {
                span: super::items::span_of(&tokens, w.span),
                tokens,
            };
            (
                vec![entry(ex.clone()), entry(ey.clone()), entry(lever)],
                w.span,
            )
        })
        .collect()
}

/// A layout's kinetic energy and kinematics are in λ, Λ, M and R: the struct declares them.
pub(crate) fn check_parameters(params: &[Param], at: Span, cx: &mut Ctxt) {
    let missing: Vec<&str> = PARAMETERS
        .iter()
        .filter(|(s, _)| !params.iter().any(|p| p.symbol.text == *s))
        .map(|(_, what)| *what)
        .collect();
    if !missing.is_empty() {
        let msg = format!(
            "`omniwheels(...)` writes the kinetic energy 2T = M(ẋ² + ẏ²) + Λ²MR²θ̇² + \
             λ²MR²Σχ̇ᵢ²: declare a field for each of {} (e.g. `#[param(symbol = \"Lambda\", \
             positive)] pub big_lambda: f64`)",
            missing.join("; ")
        );
        cx.at(Key::Omniwheels, at, msg);
    }
}
