//! Square roots of rational constants as products of prime atoms: √n = s·√p₁·…·√p_k with
//! n = s²·p₁⋯p_k and distinct primes p_i.
//!
//! The square roots of distinct primes are linearly independent over ℚ together with all their
//! products, so a polynomial in the atoms √p (each at exponent 0 or 1) has one normal form, and a
//! product of radicals never needs a radicand larger than its primes: √65537·√65539 is two atoms,
//! not a 33-bit number. Each atom's prime is stored in the variable's index, so a prime must be
//! below 2³² (the documented bound); a larger prime factor is refused with [`RadicandError`].
//!
//! Factorization: a radicand of 64 bits or less is factored completely by Pollard's rho with a
//! deterministic Miller–Rabin test (exact for every 64-bit integer with the first twelve prime
//! bases). A larger one is first divided by the integers below [`TRIAL_DIVISION_BOUND`] until its
//! cofactor fits 64 bits; if it never does, it is refused: its square-free part is not decided.

use super::poly::{Monomial, Poly, Q};
use super::ratfunc::RatFunc;
use super::var::{Role, Var};
use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_traits::{One, ToPrimitive, Zero};

/// Radicands beyond 64 bits are divided by the integers below this bound, until the cofactor
/// fits the 64-bit methods.
pub const TRIAL_DIVISION_BOUND: u32 = 1 << 16;

/// Why a square root could not be represented.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum RadicandError {
    /// A prime factor of the square-free part is 2³² or larger.
    PrimeTooLarge {
        /// The radicand.
        radicand: BigUint,
        /// The prime factor.
        prime: u64,
    },
    /// After trial division a cofactor of 2⁶⁴ or more remains, which omni does not factor.
    Unfactored {
        /// The radicand.
        radicand: BigUint,
    },
}

impl std::fmt::Display for RadicandError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RadicandError::PrimeTooLarge { radicand, prime } => write!(
                f,
                "the radicand {radicand} has the prime factor {prime}; omni represents square \
                 roots of primes below 2^32 only"
            ),
            RadicandError::Unfactored { radicand } => write!(
                f,
                "the radicand {radicand} has a factor of 2^64 or more with no prime factor below \
                 {TRIAL_DIVISION_BOUND}; omni does not factor it, so its square-free part is unknown"
            ),
        }
    }
}

impl std::error::Error for RadicandError {}

/// `n = s²·∏ primes` with distinct primes in increasing order: returns `(s, primes)`.
///
/// # Panics
/// If `n` is zero.
pub fn square_free_split(n: &BigUint) -> Result<(BigUint, Vec<u32>), RadicandError> {
    assert!(!n.is_zero(), "square_free_split: zero radicand");
    let mut rest = n.clone();
    let mut counts: Vec<(u64, u32)> = Vec::new();
    // Trial division only while the cofactor does not fit the 64-bit methods.
    let mut d: u32 = 2;
    while rest.to_u64().is_none() {
        if d >= TRIAL_DIVISION_BOUND {
            return Err(RadicandError::Unfactored {
                radicand: n.clone(),
            });
        }
        let dd = BigUint::from(d);
        let mut k = 0;
        loop {
            let (quo, rem) = rest.div_rem(&dd);
            if !rem.is_zero() {
                break;
            }
            rest = quo;
            k += 1;
        }
        if k > 0 {
            counts.push((u64::from(d), k));
        }
        d += if d == 2 { 1 } else { 2 };
    }
    let mut primes = Vec::new();
    factor_u64(rest.to_u64().unwrap_or(1), &mut primes);
    primes.sort_unstable();
    for p in primes {
        match counts.last_mut() {
            Some((q, k)) if *q == p => *k += 1,
            _ => counts.push((p, 1)),
        }
    }
    let mut s = BigUint::one();
    let mut out = Vec::new();
    for (p, k) in counts {
        s *= BigUint::from(p).pow(k / 2);
        if k % 2 == 1 {
            let small = u32::try_from(p).map_err(|_| RadicandError::PrimeTooLarge {
                radicand: n.clone(),
                prime: p,
            })?;
            out.push(small);
        }
    }
    Ok((s, out))
}

/// `√c` for a nonnegative rational, exactly: `√(p/q) = √(pq)/q` with the square part of `pq`
/// taken out and the rest as prime atoms (`√12 = 2√3`, `√(1/2) = √2/2`).
///
/// # Errors
/// When the square-free part of `pq` is beyond the documented bounds ([`RadicandError`]).
///
/// # Panics
/// If `c` is negative.
pub fn sqrt_rational(c: &Q) -> Result<RatFunc, RadicandError> {
    assert!(!c.is_negative(), "sqrt_rational: negative radicand");
    if c.is_zero() {
        return Ok(RatFunc::zero());
    }
    let n = (c.numer() * c.denom()).magnitude().clone();
    let (s, primes) = square_free_split(&n)?;
    let coeff = Q::new(BigInt::from(s), c.denom());
    let atoms = primes
        .into_iter()
        .map(|p| (Var::from_parts(p, Role::Sqrt), 1))
        .collect();
    Ok(RatFunc::from(Poly::term(
        Monomial::from_factors(atoms),
        coeff,
    )))
}

fn mul_mod(a: u64, b: u64, m: u64) -> u64 {
    ((u128::from(a) * u128::from(b)) % u128::from(m)) as u64
}

fn pow_mod(mut a: u64, mut e: u64, m: u64) -> u64 {
    let mut r = 1 % m;
    a %= m;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_mod(r, a, m);
        }
        a = mul_mod(a, a, m);
        e >>= 1;
    }
    r
}

/// Deterministic Miller–Rabin for 64-bit integers (the first twelve primes as bases suffice).
pub fn is_prime_u64(n: u64) -> bool {
    const BASES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    if n < 2 {
        return false;
    }
    for p in BASES {
        if n % p == 0 {
            return n == p;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    'bases: for a in BASES {
        let mut x = pow_mod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul_mod(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// One nontrivial factor of an odd composite `n` by Pollard's rho (Floyd's cycle, batched gcds),
/// trying the increments c = 1, 2, … in turn, so the result is deterministic.
fn rho(n: u64) -> u64 {
    for c in 1u64.. {
        let f = |x: u64| (mul_mod(x, x, n) + c) % n;
        let (mut x, mut y, mut d) = (2u64, 2u64, 1u64);
        while d == 1 {
            x = f(x);
            y = f(f(y));
            d = x.abs_diff(y).gcd(&n);
        }
        if d != n {
            return d;
        }
    }
    unreachable!("c runs through all of u64")
}

/// Pushes the prime factors of `n` (with multiplicity) onto `out`.
fn factor_u64(n: u64, out: &mut Vec<u64>) {
    if n == 1 {
        return;
    }
    if n % 2 == 0 {
        out.push(2);
        return factor_u64(n / 2, out);
    }
    if is_prime_u64(n) {
        out.push(n);
        return;
    }
    let d = rho(n);
    factor_u64(d, out);
    factor_u64(n / d, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(n: u128) -> (BigUint, Vec<u32>) {
        square_free_split(&BigUint::from(n)).expect("factors")
    }

    #[test]
    fn small_and_large_radicands() {
        assert_eq!(split(12), (BigUint::from(2u32), vec![3]));
        assert_eq!(split(1), (BigUint::one(), vec![]));
        assert_eq!(
            split(100_000_000_000),
            (BigUint::from(100_000u32), vec![2, 5])
        );
        // 65537 · 65539 is beyond u32 but each factor is an atom.
        assert_eq!(split(65537 * 65539), (BigUint::one(), vec![65537, 65539]));
        // 4294967291 is the largest prime below 2^32; its square times 6.
        let p = 4_294_967_291u128;
        assert_eq!(split(p * p * 6), (BigUint::from(p), vec![2, 3]));
        assert_eq!(
            split(p * 4_294_967_279),
            (BigUint::one(), vec![4_294_967_279, 4_294_967_291])
        );
    }

    #[test]
    fn refusals_name_the_reason() {
        let big_prime = 4_294_967_311u128; // the least prime above 2^32
        let e = square_free_split(&BigUint::from(big_prime * 3)).unwrap_err();
        assert!(matches!(
            e,
            RadicandError::PrimeTooLarge {
                prime: 4_294_967_311,
                ..
            }
        ));
        let huge = BigUint::from(u64::MAX - 58) * BigUint::from(u64::MAX - 82); // two large primes
        let e = square_free_split(&huge).unwrap_err();
        assert!(matches!(e, RadicandError::Unfactored { .. }), "{e}");
    }

    #[test]
    fn miller_rabin_agrees_with_trial_division() {
        for n in 0u64..20_000 {
            let slow = n >= 2 && (2..n).take_while(|d| d * d <= n).all(|d| n % d != 0);
            assert_eq!(is_prime_u64(n), slow, "{n}");
        }
        assert!(is_prime_u64(18_446_744_073_709_551_557)); // largest 64-bit prime
        assert!(!is_prime_u64(3_215_031_751)); // strong pseudoprime to bases 2, 3, 5, 7
    }
}
