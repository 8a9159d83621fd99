//! Resource limits on the input of the expression parser.
//!
//! A model description is small: a few dozen symbols, terms of low degree. These bounds are far
//! above any real model, and they make every input end quickly: a hostile or mistyped expression
//! (`x^2147483647`, `1e999999999`, ten thousand nested parentheses, `(x+y+a)^100`) is refused
//! with an error naming the bound, before any work of the size it asks for. Past the parser,
//! exponent arithmetic is checked (an overflow panics, it never wraps), which the bounds here
//! make unreachable.

/// Nesting depth of an expression: parentheses, function arguments and unary signs.
pub const MAX_NESTING: usize = 128;

/// Digits in one numeric literal (integer or decimal mantissa). syn reads a literal's value in
/// time quadratic in its length (10⁴ digits take milliseconds, 10⁵ seconds).
pub const MAX_LITERAL_DIGITS: usize = 10_000;

/// Absolute value of the exponent of a decimal literal (`1e300`).
pub const MAX_DECIMAL_EXPONENT: u32 = 1000;

/// Absolute value of an integer exponent (`x^n`): the degree bound, so that every result the
/// parser forms (whose degrees are within [`MAX_DEGREE`]) prints in a form it reads back; the
/// work of a power is bounded by the degree, term and product bounds of each step.
pub const MAX_EXPONENT: u32 = 1000;

/// Absolute value of the integer multiple k in `sin(k·q)`, `cos(k·q)`, `tan(k·q)`, expanded
/// exactly by the multiple-angle formulas.
pub const MAX_MULTIPLE_ANGLE: u32 = 100;

/// Degree of any variable in an intermediate result of the parser (`(x^100)^100` is refused).
pub const MAX_DEGREE: i64 = 1000;

/// Terms in an intermediate result of the parser (numerator and denominator together). A sum
/// is measured by the terms it changes, so a long sum costs its length; the largest real
/// description is the kinetic energy of the on-axle train with eight trailers
/// (`omni::models::trains::sleigh_train_on_axle(8)`, about 3·10⁴ terms: its cos(ψ₁ + ⋯ + ψ₈)
/// expands into 2⁷ monomials), which the bound of 10⁴ it had before refused.
pub const MAX_TERMS: usize = 100_000;

/// Term products one multiplication, division or power of the parser may form in all.
pub const MAX_PRODUCTS: usize = 100_000;

/// Limb products (64-bit word products) one multiplication, division, power or
/// rationalization of the parser may form in all. The product of polynomials p·q costs
/// `p.product_limbs(q)` ([`crate::algebra::Poly::product_limbs`]): over the term pairs,
/// (limbs(a) + limbs(b))², the words of the coefficients' numerators and denominators
/// ([`crate::algebra::Q::limbs`], weighted 8 for a non-integer, whose sums are reduced by a
/// binary gcd), so it counts the size of the coefficients where [`MAX_PRODUCTS`] counts only
/// the terms. Small integer coefficients weigh 2, so products of them meet [`MAX_PRODUCTS`]
/// first; rationals of thousands of bits multiplied term by term (nested reciprocals with roots
/// and literals like `3E333/23`) meet this bound, where they took seconds. The largest step the
/// tests accept (a rationalization in `hostile::what_the_parser_accepts_prints_in_a_form_that_parses_back`)
/// is 4.8·10⁷ (about 0.1 s in release); this bound is about 0.5 s of products (docs/fuzzing.md).
pub const MAX_LIMB_PRODUCTS: u64 = 200_000_000;

/// Work all the gcds of one normal form of the parser (a quotient's cancellation) may do
/// together: operations mod p, words of coefficients reduced mod a prime and words of the
/// candidate's exact divisions in the modular gcd ([`crate::algebra::gcd::gcd_within`]), an
/// upper estimate of each. The modular gcd's own bound (2·10⁸ terms) counts terms evaluated,
/// which does not see a univariate gcd of degree 300 (10⁵ operations per image) nor
/// coefficients of 1000 bits, and it applied to each gcd alone, not to the many gcds of one
/// content. The largest accepted normal form of the tests charges 1.2·10⁸ (about 0.4 s in
/// release); this bound is about 0.7 s.
pub const MAX_GCD_WORK: u64 = 200_000_000;

/// Bits of the numerator and of the denominator of any coefficient of a literal, a product, a
/// quotient or a power in the parser (a sum adds at most a bit per term, and only its number of
/// terms is checked): 3322 bits hold every 1000-digit integer, so a coefficient prints as literals well
/// within [`MAX_LITERAL_DIGITS`] and the ASCII form of what the parser accepts parses back
/// (clearing the denominators of many terms into one can still pass it; see docs/fuzzing.md).
pub const MAX_COEFFICIENT_BITS: u64 = 3322;

/// Bytes of a model file read by the command line, and of an attribute's source text.
pub const MAX_SOURCE_BYTES: u64 = 4 << 20;
