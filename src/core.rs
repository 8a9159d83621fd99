//! The exact layer under the derive, as a user reaches it: the algebra (exact polynomials,
//! rational functions and matrices over ℚ, their printer and parser), the mechanics (a model's
//! specification, its builder, the derivation and its result [`mechanics::Equations`]), the
//! analyses of steady motions ([`analysis::linearize`], [`analysis::steady::steady`]) and the
//! description language ([`syntax`]).
//!
//! Everything here is exact: `BigRational` coefficients, checked machine integers, typed
//! errors. The building blocks behind these items (elimination, sign proofs, the front end,
//! the code generator) are omni-core's internals and not part of omni's interface.
//!
//! ```
//! use omni::core::algebra::{Format, Printer};
//! use omni::core::mechanics::{derive, SpecBuilder};
//! use omni::core::algebra::Sign;
//!
//! // A particle on a line, described without the derive.
//! let spec = SpecBuilder::new("particle")
//!     .parameter("m", Sign::Positive)
//!     .coordinates(&["x"])
//!     .pseudovelocities(&["v"])
//!     .kinematics("x", "v")
//!     .kinetic_energy("m*dot(x)^2/2")
//!     .build()
//!     .expect("valid");
//! let eq = derive(&spec).expect("derives");
//! let p = Printer::new(&eq.spec().symbols);
//! assert_eq!(p.print(&eq.mass_matrix()[(0, 0)], Format::Ascii), "m");
//! ```

/// Exact algebra over ℚ: polynomials, rational functions, matrices, symbols, the printer and
/// the ASCII parser.
pub mod algebra {
    // The functions of the gcd module, not the module (a path to `gcd` would bring both).
    pub use omni_core::algebra::gcd::{div_exact, divide, gcd, lcm};
    pub use omni_core::algebra::parse_limits;
    pub use omni_core::algebra::{
        q, Budget, Format, Matrix, Monomial, Poly, Printer, RatFunc, Role, Sign, Symbol, SymbolId,
        SymbolKind, Symbols, TooLarge, Var, Q,
    };
    // The parser reads tokens and lives in omni-core's front end; users find it here, beside
    // the printer whose ASCII form it reads back.
    pub use omni_core::front::{parse_str, ExprError, Scope};
}

/// A model's specification, its builder, and the derivation of its exact equations.
pub mod mechanics {
    pub use omni_core::mechanics::{
        derive, AccelerationOmitted, ConstraintStructure, DeriveError, Equations, ExprPlace,
        FirstIntegral, IntegrableCombination, IntegralKind, InvariantMeasure, ModelSpec, Omniwheel,
        OmniwheelLayout, Parameter, SpecBuilder, SpecError, CRAMER_WORK,
    };
}

/// Linearization at a steady motion, the Hurwitz and Liénard–Chipart conditions, limits, and
/// the steady motions in families, their critical points, Hopf points and L₁.
pub mod analysis {
    pub use omni_core::analysis::{
        conditions_at_infinity, hurwitz_determinants, limit_at_infinity, linearize, linearize_at,
        linearize_given, without_positive_factors, AnalysisError, InputError, Limit, Linearization,
        Point,
    };

    /// The steady motions: the exact solution of F(ν) = 0 in families, with their stability.
    pub mod steady {
        pub use omni_core::analysis::steady::{
            shape_unknowns, steady, steady_motions, Branch, Curve, Family, Fold, Opening,
            ShapeUnknown, SteadyMotions, SteadyProblem,
        };
    }

    /// Shape coordinates: the coordinates A and F depend on, taken into the state.
    pub use omni_core::analysis::shape;

    /// Critical points along a family of steady motions, as real algebraic numbers.
    pub use omni_core::analysis::critical;
    /// The exact first Lyapunov coefficient at an algebraic Hopf point.
    pub use omni_core::analysis::lyapunov;
    /// Exact second and third derivatives of the reduced vector field (for L₁).
    pub use omni_core::analysis::taylor;
}

/// The command line's text forms of a point (`--at`), of a steady-motion problem
/// (`--unknowns`, `--given`) and of an angle, read into the analyses' typed values
/// ([`analysis::Point`], [`analysis::steady::SteadyProblem`]).
pub mod point {
    pub use omni_core::front::point::{angle_value, read_point, read_steady, InputError};
}

pub use omni_core::syntax;

/// Numerics on the exact equations: adaptive integration with events, first integrals and
/// projection ([`numeric::ode`]); evaluation without a compiler ([`numeric::Tape`], for models
/// read at run time).
///
/// The program builder behind the tape and the derive's emitted code is omni-core's internal
/// and not part of omni's interface.
pub mod numeric {
    pub use omni_core::numeric::{Bound, Quantity, Tape, TapeError};

    /// An adaptive ODE driver over any system given on slices: the problem, its options and
    /// output, events, invariants, the solution and its errors.
    pub mod ode {
        pub use omni_core::numeric::ode::{
            Direction, Drift, Event, EventHit, Failure, FailureKind, FnSystem, Invariants, Method,
            OdeError, OdeSystem, Options, Output, Problem, Solution,
        };
    }
}
