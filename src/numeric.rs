//! Numbers from the exact derivation: eigenvalues and stability labels at a numeric steady
//! motion, Hopf points with their first Lyapunov coefficient, the limit cycles near them
//! (omni-core's numeric layer, [`omni_core::numeric`], where the tape and the ODE driver are
//! too), and the parameter sweeps of the paper's figures.

#[cfg(feature = "figures")]
pub use crate::figures::sweep;
pub use omni_core::numeric::{cycle, eigen, family, hopf};
