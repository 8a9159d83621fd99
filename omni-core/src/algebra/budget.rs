//! One work budget for a whole exact computation: an analysis (a steady-motion system, a
//! linearization, a Lyapunov coefficient) runs [`within`] a budget, and the polynomial
//! arithmetic it does on the way — every gcd, every product of polynomials — takes its work
//! from it. When the budget runs out the computation stops where it is and [`within`] returns
//! [`Exhausted`], which the analysis reports as a typed "too large" error.
//!
//! The arithmetic is written with operators (`&a * &b`, `&r + &s` on rational functions), which
//! cannot return an error, so the budget lives with the thread: [`within`] installs it, the
//! arithmetic charges it through [`charge`], and a charge past the end unwinds to [`within`]
//! with a private payload (without the panic hook: nothing is printed). Nothing computed under
//! an exhausted budget is returned: the closure's result is dropped with the unwinding, and a
//! panic that is not the budget's passes through unchanged.
//!
//! Outside [`within`] nothing is charged and the arithmetic is unbounded, as it is when a model
//! is derived (the derivation has its own bounds). Scopes nest: an inner budget is at most what
//! is left of the outer one, and what it spends is taken from the outer one.
//!
//! Work is counted in units of about one arithmetic operation on a machine word: a modular
//! gcd charges its operations mod p and the words of the coefficients it reduces; a product
//! of polynomials with m and n terms charges [`PRODUCT_WEIGHT`]·m·n (a product of two terms
//! multiplies two rationals and two monomials).

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};

thread_local! {
    /// What is left of the innermost budget of this thread, or `None` outside every budget.
    static LEFT: Cell<Option<u64>> = const { Cell::new(None) };
}

/// The units a product of two terms (or a term of a sum, or of a gcd's cheap proofs) charges:
/// a product of two rationals and of two monomials, its share of the sort that collects the
/// terms, and the allocations, against one operation mod p for the modular gcd's units. With
/// it a unit costs 10–20 ns of CPU on the machines omni is built on, in the products and in
/// the gcds alike.
pub const PRODUCT_WEIGHT: u64 = 64;

/// The budget of one analysis: 10–20 seconds of polynomial arithmetic on the 2-core machines
/// omni is built on. The paper's largest analysis uses about 10⁵ units, the steady motions of
/// the built-in `sleigh-train-1` at a given ω about 4.6·10⁸ (5.5 s), the rest of the test suite at
/// most about 10⁷.
pub const ANALYSIS: u64 = 1_000_000_000;

/// A computation ran out of its budget of work.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Exhausted {
    /// The budget it was given (units, see the module's documentation).
    pub budget: u64,
}

impl std::fmt::Display for Exhausted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the exact computation is too large: it used up its budget of {} units of work \
             (about one machine operation each) in its polynomial arithmetic",
            self.budget
        )
    }
}

impl std::error::Error for Exhausted {}

/// The payload of the unwinding from an exhausted budget to its [`within`].
struct Unwind;

/// Runs `f` with a budget of `work` units (at most what is left of an enclosing budget);
/// `Err` when its arithmetic runs out of it. When what the enclosing budget left is the
/// smaller, running out of it ends the enclosing computation (its [`within`] returns the
/// `Err`). A panic inside `f` that is not the budget's unwinds on through.
pub fn within<T>(work: u64, f: impl FnOnce() -> T) -> Result<T, Exhausted> {
    let outer = LEFT.with(Cell::get);
    let limit = outer.map_or(work, |o| o.min(work));
    LEFT.with(|c| c.set(Some(limit)));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    let used = limit - LEFT.with(Cell::get).unwrap_or(0).min(limit);
    LEFT.with(|c| c.set(outer.map(|o| o.saturating_sub(used))));
    match result {
        Ok(t) => Ok(t),
        // Run out of what the enclosing budget left it: the enclosing computation ran out.
        Err(payload) if payload.is::<Unwind>() && limit < work => {
            LEFT.with(|c| c.set(Some(0)));
            panic::resume_unwind(payload)
        }
        Err(payload) if payload.is::<Unwind>() => Err(Exhausted { budget: work }),
        Err(payload) => panic::resume_unwind(payload),
    }
}

/// Runs `f` outside every budget: what it computes is charged to none and never refused. For
/// the parts of a derivation computed on first request ([`crate::mechanics::Equations`]'s
/// cached accessors), whose value must not depend on whether an analysis asked for them first.
/// The enclosing budget is restored afterwards, also when `f` panics.
pub fn outside<T>(f: impl FnOnce() -> T) -> T {
    /// Puts the enclosing budget back on drop.
    struct Restore(Option<u64>);
    impl Drop for Restore {
        fn drop(&mut self) {
            LEFT.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(LEFT.with(|c| c.replace(None)));
    f()
}

/// Whether this thread runs under a budget.
pub fn active() -> bool {
    LEFT.with(Cell::get).is_some()
}

/// What is left of the innermost budget, `None` outside every budget.
pub fn left() -> Option<u64> {
    LEFT.with(Cell::get)
}

/// Takes `n` units from the innermost budget, if any; unwinds to its [`within`] when fewer
/// are left.
pub fn charge(n: u64) {
    if let Some(left) = LEFT.with(Cell::get) {
        match left.checked_sub(n) {
            Some(rest) => LEFT.with(|c| c.set(Some(rest))),
            None => exhaust(),
        }
    }
}

/// Charges `n` terms (of a product, a sum or a gcd's cheap proofs), [`PRODUCT_WEIGHT`] units
/// each: [`charge`].
pub fn charge_terms(n: u64) {
    charge(n.saturating_mul(PRODUCT_WEIGHT));
}

/// Sets what is left of the innermost budget to `rest` (at most what is left now), for a
/// computation that counted its own work against [`left`]; unwinds when `rest` is 0 and the
/// computation refused.
pub(crate) fn settle(rest: u64) {
    if let Some(left) = LEFT.with(Cell::get) {
        LEFT.with(|c| c.set(Some(rest.min(left))));
    }
}

/// Ends the computation under the innermost budget: unwinds to its [`within`].
///
/// # Panics
///
/// Outside every budget, where nothing catches it: callers check [`active`] first.
pub(crate) fn exhaust() -> ! {
    assert!(active(), "a budget exhausted outside every budget");
    LEFT.with(|c| c.set(Some(0)));
    panic::resume_unwind(Box::new(Unwind))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_ends_the_computation_and_returns_what_fits() {
        assert!(!active());
        assert_eq!(within(10, || 3), Ok(3));
        let mut reached = 0;
        let r = within(10, || {
            for i in 0..100 {
                charge(1);
                reached = i;
            }
        });
        assert_eq!(r, Err(Exhausted { budget: 10 }));
        assert_eq!(reached, 9);
        assert!(!active());
        // Outside a budget nothing is charged.
        charge(u64::MAX);
    }

    #[test]
    fn outside_a_budget_nothing_is_charged_and_the_budget_comes_back() {
        let r = within(10, || {
            charge(4);
            let inner = outside(|| {
                charge(1_000);
                active()
            });
            (inner, left())
        });
        assert_eq!(r, Ok((false, Some(6))));
        // Restored after a panic inside, too.
        let r = within(10, || {
            let caught = panic::catch_unwind(|| outside(|| panic!("inside")));
            (caught.is_err(), left())
        });
        assert_eq!(r, Ok((true, Some(10))));
        assert!(!active());
    }

    #[test]
    fn scopes_nest_and_share_the_outer_budget() {
        let r = within(100, || {
            // The inner scope gets at most what is left.
            let inner = within(1_000, || {
                charge(60);
                left()
            });
            assert_eq!(inner, Ok(Some(40)));
            assert_eq!(left(), Some(40));
            // An exhausted inner scope leaves the outer one running, charged with its work.
            assert_eq!(within(30, || charge(31)), Err(Exhausted { budget: 30 }));
            assert_eq!(left(), Some(10));
            7
        });
        assert_eq!(r, Ok(7));
        assert!(!active());
        // An inner scope that runs out of what the outer one left ends the outer one.
        let mut after = false;
        let r = within(50, || {
            let inner = within(100, || charge(60));
            after = true;
            inner
        });
        assert_eq!(r, Err(Exhausted { budget: 50 }));
        assert!(!after && !active());
    }

    #[test]
    fn other_panics_pass_through() {
        let r = panic::catch_unwind(|| within(10, || panic!("a bug")));
        assert!(r.is_err());
        assert!(!active(), "the budget is removed on the way out");
    }
}
