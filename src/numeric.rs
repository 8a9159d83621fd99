//! Numbers from the exact derivation: eigenvalues and stability labels at a numeric steady
//! motion, Hopf points with their first Lyapunov coefficient, the limit cycles near them, and
//! parameter sweeps.

pub mod cycle;
pub mod eigen;
pub mod family;
pub mod hopf;
#[cfg(feature = "figures")]
pub mod sweep;
