//! Nonholonomic mechanics: the model specification, Tatarinov's equations, the Lagrange
//! multiplier method used as an independent oracle, conservation laws and constraint structure.

pub mod constraints;
pub mod derive;
pub mod integrals;
pub mod lagrange;
pub mod measure;
pub mod on_graph;
pub mod spec;

pub use crate::front::{ExprPlace, Omniwheel, OmniwheelLayout, SpecBuilder, SpecError};
pub use constraints::{ConstraintStructure, IntegrableCombination};
pub use derive::{derive, AccelerationOmitted, DeriveError, Equations, CRAMER_WORK};
pub use integrals::{FirstIntegral, IntegralKind, InvariantMeasure};
pub use measure::{
    acceleration_terms, shape_measure, shape_measure_within, ShapeMeasure, ShapeMeasureSearch,
    SHAPE_MEASURE_TERMS,
};
pub use spec::{ModelSpec, Parameter, ScopeViolation};
