//! Numbers from the exact derivation: eigenvalues and stability labels at a numeric steady
//! motion, and Hopf points with their first Lyapunov coefficient.

pub mod eigen;
pub mod family;
pub mod hopf;
