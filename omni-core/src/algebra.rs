//! Exact algebra: rational coefficients, sparse (Laurent) polynomials with trigonometric and
//! algebraic atoms in normal form, canonical rational functions, matrices and printing. (The
//! parser of the ASCII form reads tokens, so it lives in the front end: `front::expr`.)

pub mod budget;
pub mod gcd;
pub mod graph;
pub mod matrix;
pub mod modp;
pub mod parse_limits;
pub mod poly;
pub mod print;
pub mod radical;
pub mod ratfunc;
pub mod rational;
pub mod sign;
pub mod univariate;
pub mod var;

pub use gcd::{div_exact, divide, gcd, lcm};
pub use matrix::Matrix;
pub use poly::{q, Monomial, Poly, Q};
pub use print::{Format, Printer};
pub use ratfunc::{Budget, RatFunc, TooLarge};
pub use var::{Role, Sign, Symbol, SymbolId, SymbolKind, Symbols, Var};
