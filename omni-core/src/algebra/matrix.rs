//! Dense matrices over the field of rational functions: determinant, solve, inverse, rank,
//! null space. Small sizes (the mechanics of a vehicle has a handful of pseudovelocities), so
//! plain Gaussian elimination with exact pivots.

use super::gcd::divide;
use super::poly::{Monomial, Poly};
use super::ratfunc::{RatFunc, TooLarge};
use super::var::Var;

/// A dense matrix of rational functions, row major.
///
/// Invariant: every row has `cols` entries.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<RatFunc>,
}

impl Matrix {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Matrix {
            rows,
            cols,
            data: vec![RatFunc::zero(); rows * cols],
        }
    }

    /// The identity matrix.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = RatFunc::one();
        }
        m
    }

    /// Builds a matrix from rows.
    ///
    /// # Panics
    /// If the rows have different lengths.
    pub fn from_rows(rows: Vec<Vec<RatFunc>>) -> Self {
        let r = rows.len();
        let c = rows.first().map(|x| x.len()).unwrap_or(0);
        assert!(rows.iter().all(|x| x.len() == c), "ragged matrix rows");
        Matrix {
            rows: r,
            cols: c,
            data: rows.into_iter().flatten().collect(),
        }
    }

    /// A matrix whose entries are computed from their position.
    pub fn from_fn(rows: usize, cols: usize, f: impl FnMut(usize, usize) -> RatFunc) -> Self {
        let mut f = f;
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Matrix { rows, cols, data }
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[RatFunc] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// Column `j`, copied.
    pub fn column(&self, j: usize) -> Vec<RatFunc> {
        (0..self.rows).map(|i| self[(i, j)].clone()).collect()
    }

    /// The rows, copied.
    pub fn to_rows(&self) -> Vec<Vec<RatFunc>> {
        (0..self.rows).map(|i| self.row(i).to_vec()).collect()
    }

    /// The transpose.
    pub fn transpose(&self) -> Matrix {
        Matrix::from_fn(self.cols, self.rows, |i, j| self[(j, i)].clone())
    }

    /// The matrix product.
    ///
    /// # Panics
    /// If the inner dimensions differ.
    pub fn mul(&self, o: &Matrix) -> Matrix {
        assert_eq!(self.cols, o.rows, "matrix product of incompatible shapes");
        Matrix::from_fn(self.rows, o.cols, |i, j| {
            let mut acc = RatFunc::zero();
            for k in 0..self.cols {
                if !self[(i, k)].is_zero() && !o[(k, j)].is_zero() {
                    acc = &acc + &(&self[(i, k)] * &o[(k, j)]);
                }
            }
            acc
        })
    }

    /// Matrix times vector.
    ///
    /// # Panics
    /// If the dimensions differ.
    pub fn mul_vec(&self, v: &[RatFunc]) -> Vec<RatFunc> {
        assert_eq!(
            self.cols,
            v.len(),
            "matrix-vector product of incompatible shapes"
        );
        (0..self.rows)
            .map(|i| {
                let mut acc = RatFunc::zero();
                for k in 0..self.cols {
                    if !self[(i, k)].is_zero() && !v[k].is_zero() {
                        acc = &acc + &(&self[(i, k)] * &v[k]);
                    }
                }
                acc
            })
            .collect()
    }

    /// Applies a function to every entry.
    pub fn map(&self, f: impl Fn(&RatFunc) -> RatFunc) -> Matrix {
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect(),
        }
    }

    /// Whether the matrix is symmetric.
    pub fn is_symmetric(&self) -> bool {
        self.rows == self.cols
            && (0..self.rows).all(|i| (0..i).all(|j| self[(i, j)] == self[(j, i)]))
    }

    /// Reduced row echelon form by exact elimination over the field; returns the pivot columns.
    fn echelon(&mut self) -> Vec<usize> {
        let mut pivots = Vec::new();
        let mut r = 0;
        for c in 0..self.cols {
            if r == self.rows {
                break;
            }
            // Choose the simplest nonzero pivot for smaller intermediate expressions.
            let Some(p) = (r..self.rows)
                .filter(|&i| !self[(i, c)].is_zero())
                .min_by_key(|&i| self[(i, c)].numer().len() + self[(i, c)].denom().len())
            else {
                continue;
            };
            if p != r {
                for j in 0..self.cols {
                    self.data.swap(p * self.cols + j, r * self.cols + j);
                }
            }
            let piv = self[(r, c)].clone();
            let inv = piv.recip().expect("pivot is nonzero");
            for i in 0..self.rows {
                if i == r || self[(i, c)].is_zero() {
                    continue;
                }
                let f = &self[(i, c)] * &inv;
                for j in c..self.cols {
                    if !self[(r, j)].is_zero() {
                        let v = &self[(i, j)] - &(&f * &self[(r, j)]);
                        self[(i, j)] = v;
                    }
                }
            }
            for j in c..self.cols {
                let v = &self[(r, j)] * &inv;
                self[(r, j)] = v;
            }
            pivots.push(c);
            r += 1;
        }
        pivots
    }

    /// The determinant, by fraction-free (Bareiss) elimination: every division is exact in the
    /// polynomial ring, so no GCD is computed until the final quotient.
    ///
    /// # Panics
    /// If the matrix is not square.
    pub fn determinant(&self) -> RatFunc {
        assert_eq!(self.rows, self.cols, "determinant of a non-square matrix");
        match self.rows {
            0 => RatFunc::one(),
            1 => self[(0, 0)].clone(),
            2 => &(&self[(0, 0)] * &self[(1, 1)]) - &(&self[(0, 1)] * &self[(1, 0)]),
            _ => {
                let (rows, scale) = self.polynomial_rows();
                let det = poly_det(rows);
                let mut den = Poly::one();
                for d in &scale {
                    den = &den * d;
                }
                RatFunc::new(det, den)
            }
        }
    }

    /// [`Matrix::determinant`] within a budget of `work` term products of the elimination
    /// (see [`Matrix::determinant`]; a product of polynomials of a and b terms costs a·b),
    /// decreased by what it spends: `None` when it would need more. For callers that must end
    /// quickly on any input, such as the steady-motion solver's resultants, whose Sylvester
    /// determinants can take hours.
    ///
    /// # Panics
    /// If the matrix is not square.
    pub fn determinant_within(&self, work: &mut u64) -> Option<RatFunc> {
        assert_eq!(self.rows, self.cols, "determinant of a non-square matrix");
        if self.rows <= 2 {
            return Some(self.determinant());
        }
        let (rows, scale) = self.polynomial_rows();
        let det = bareiss_within(rows, self.cols, work)?.0;
        let mut den = Poly::one();
        for d in &scale {
            den = &den * d;
        }
        Some(RatFunc::new(det, den))
    }

    /// The characteristic polynomial det(x·I − M) by Berkowitz's algorithm: division-free,
    /// O(n⁴) ring operations, and x never enters the arithmetic. Entries with denominators are
    /// brought over one common denominator D first (χ_M(x) = χ_{DM}(Dx)/Dⁿ).
    ///
    /// # Panics
    /// If the matrix is not square.
    pub fn charpoly(&self, x: Var) -> RatFunc {
        assert_eq!(
            self.rows, self.cols,
            "characteristic polynomial of a non-square matrix"
        );
        let n = self.rows;
        let mut d = Poly::one();
        for e in &self.data {
            if !e.denom().is_one() {
                d = super::gcd::lcm(&d, e.denom());
            }
        }
        let dr = RatFunc::from(d.clone());
        let m: Vec<Vec<Poly>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let e = &self[(i, j)];
                        if d.is_one() {
                            e.numer().clone()
                        } else {
                            (e * &dr).numer().clone()
                        }
                    })
                    .collect()
            })
            .collect();
        let c = berkowitz(&m);
        // Σ c_k (D x)^{n−k} / Dⁿ = Σ c_k x^{n−k} / D^k.
        let mut num = Poly::zero();
        let mut dpow = vec![Poly::one()];
        for k in 0..n {
            let next = &dpow[k] * &d;
            dpow.push(next);
        }
        for (k, ck) in c.iter().enumerate() {
            if ck.is_zero() {
                continue;
            }
            // Over the common denominator Dⁿ: c_k x^{n−k} D^{n−k}.
            let term = &ck.mul_monomial(&Monomial::var(x, (n - k) as i32)) * &dpow[n - k];
            num = &num + &term;
        }
        RatFunc::new(num, dpow[n].clone())
    }

    /// det(μA − B) for square A, B of one size: Berkowitz on B when A is the identity and
    /// n ≥ 4, otherwise fraction-free elimination of the pencil (see docs/benchmarks.md for the
    /// measurements behind the choice).
    ///
    /// # Panics
    /// If the sizes differ or the matrices are not square.
    pub fn pencil_determinant(a: &Matrix, b: &Matrix, mu: Var) -> RatFunc {
        assert!(
            a.rows == a.cols && b.rows == b.cols && a.rows == b.rows,
            "a pencil of square matrices of one size"
        );
        // Measured (benches/charpoly.rs): Berkowitz wins from n = 4 on (3.6× at 4, 14× at 8
        // for dense entries in two symbols); elimination is faster at n ≤ 3.
        if a.rows >= 4 && *a == Matrix::identity(a.rows) {
            return b.charpoly(mu);
        }
        let mu_r = RatFunc::var(mu);
        Matrix::from_fn(a.rows, a.cols, |i, j| &(&mu_r * &a[(i, j)]) - &b[(i, j)]).determinant()
    }

    /// The rank over the field of rational functions (the generic rank), by fraction-free
    /// elimination.
    pub fn rank(&self) -> usize {
        if self.rows == 0 || self.cols == 0 {
            return 0;
        }
        // A full rank at a sample point mod p proves full generic rank.
        let full = self.rows.min(self.cols);
        if super::modp::rank_lower_bound(&self.to_rows(), 0) == Some(full) {
            return full;
        }
        let (rows, _) = self.polynomial_rows();
        bareiss(rows, self.cols).1
    }

    /// Each row multiplied by the product of its distinct denominators, which makes every entry
    /// a polynomial; returns the rows and the factors.
    fn polynomial_rows(&self) -> (Vec<Vec<Poly>>, Vec<Poly>) {
        let mut out = Vec::with_capacity(self.rows);
        let mut scale = Vec::with_capacity(self.rows);
        for i in 0..self.rows {
            let row = self.row(i);
            let mut dens: Vec<&Poly> = Vec::new();
            for e in row {
                if !e.denom().is_one() && !dens.contains(&e.denom()) {
                    dens.push(e.denom());
                }
            }
            let polys: Vec<Poly> = row
                .iter()
                .map(|e| {
                    let mut p = e.numer().clone();
                    for &d in &dens {
                        if d != e.denom() {
                            p = &p * d;
                        }
                    }
                    p
                })
                .collect();
            let mut f = Poly::one();
            for d in dens {
                f = &f * d;
            }
            out.push(polys);
            scale.push(f);
        }
        (out, scale)
    }

    /// Solves `self · x = b` for a square nonsingular matrix by Cramer's rule with
    /// fraction-free determinants; `None` when singular.
    pub fn solve(&self, b: &[RatFunc]) -> Option<Vec<RatFunc>> {
        let (nums, den) = self.solve_common(b)?;
        Some(
            nums.into_iter()
                .map(|n| RatFunc::new(n, den.clone()))
                .collect(),
        )
    }

    /// Solves `self · x = b` over a common denominator: `x_k = N_k / D` with polynomials `N_k`
    /// and `D` (not reduced; `D` is the determinant of the row-scaled system). `None` when
    /// singular.
    pub fn solve_common(&self, b: &[RatFunc]) -> Option<(Vec<Poly>, Poly)> {
        self.solve_common_within(b, &mut u64::MAX.clone())
            .expect("an unbounded solve ends")
    }

    /// [`Matrix::solve_common`] within a budget of `work` term products (a product of
    /// polynomials of a and b terms costs a·b), decreased by what it spends: `Err` with the
    /// work asked for when it would need more, `Ok(None)` when the matrix is singular.
    ///
    /// # Panics
    /// If the matrix is not square or `b` has the wrong length.
    pub fn solve_common_within(
        &self,
        b: &[RatFunc],
        work: &mut u64,
    ) -> Result<Option<(Vec<Poly>, Poly)>, TooLarge> {
        assert_eq!(self.rows, self.cols, "solve with a non-square matrix");
        assert_eq!(
            self.rows,
            b.len(),
            "solve with a right-hand side of the wrong length"
        );
        let n = self.rows;
        let aug = Matrix::from_fn(n, n + 1, |i, j| {
            if j < n {
                self[(i, j)].clone()
            } else {
                b[i].clone()
            }
        });
        let (rows, _) = aug.polynomial_rows();
        let a: Vec<Vec<Poly>> = rows.iter().map(|r| r[..n].to_vec()).collect();
        let den = poly_det_within(a.clone(), work)?;
        if den.is_zero() {
            return Ok(None);
        }
        let nums = (0..n)
            .map(|k| {
                if rows.iter().all(|r| r[n].is_zero()) {
                    return Ok(Poly::zero());
                }
                let mut ak = a.clone();
                for (i, r) in ak.iter_mut().enumerate() {
                    r[k] = rows[i][n].clone();
                }
                poly_det_within(ak, work)
            })
            .collect::<Result<_, _>>()?;
        Ok(Some((nums, den)))
    }

    /// The inverse of a square matrix (column by column, [`Matrix::solve`]); `None` when
    /// singular.
    pub fn inverse(&self) -> Option<Matrix> {
        assert_eq!(self.rows, self.cols, "inverse of a non-square matrix");
        let n = self.rows;
        let mut cols = Vec::with_capacity(n);
        for j in 0..n {
            let e: Vec<RatFunc> = (0..n)
                .map(|i| {
                    if i == j {
                        RatFunc::one()
                    } else {
                        RatFunc::zero()
                    }
                })
                .collect();
            cols.push(self.solve(&e)?);
        }
        Some(Matrix::from_fn(n, n, |i, j| cols[j][i].clone()))
    }

    /// A basis of the right null space {x : self · x = 0}, each vector with its free entry 1.
    pub fn null_space(&self) -> Vec<Vec<RatFunc>> {
        let mut m = self.clone();
        let piv = m.echelon();
        let free: Vec<usize> = (0..self.cols).filter(|c| !piv.contains(c)).collect();
        free.iter()
            .map(|&f| {
                let mut x = vec![RatFunc::zero(); self.cols];
                x[f] = RatFunc::one();
                for (r, &pc) in piv.iter().enumerate() {
                    x[pc] = -&m[(r, f)];
                }
                x
            })
            .collect()
    }

    /// The leading principal minor of order `k`.
    pub fn leading_minor(&self, k: usize) -> RatFunc {
        Matrix::from_fn(k, k, |i, j| self[(i, j)].clone()).determinant()
    }
}

/// The determinant of a square polynomial matrix: cofactor formulas up to 3 × 3 (no division at
/// all), fraction-free elimination beyond.
/// Berkowitz: the coefficients c₀ = 1, c₁, …, cₙ of det(xI − M) = Σ c_k x^{n−k}, built up
/// over the leading principal submatrices by Toeplitz products.
fn berkowitz(m: &[Vec<Poly>]) -> Vec<Poly> {
    let n = m.len();
    if n == 0 {
        return vec![Poly::one()];
    }
    let mut c = vec![Poly::one(), -&m[0][0]];
    for r in 1..n {
        // The step from the leading r×r block A to r+1: row R = m[r][..r], column S = m[..r][r],
        // corner a = m[r][r]; q = (1, −a, −RS, −RAS, …, −RA^{r−1}S).
        let mut q = Vec::with_capacity(r + 2);
        q.push(Poly::one());
        q.push(-&m[r][r]);
        let mut v: Vec<Poly> = (0..r).map(|i| m[i][r].clone()).collect();
        for k in 0..r {
            let mut rv = Poly::zero();
            for (j, vj) in v.iter().enumerate() {
                if !vj.is_zero() && !m[r][j].is_zero() {
                    rv = &rv + &(&m[r][j] * vj);
                }
            }
            q.push(-&rv);
            if k + 1 < r {
                v = (0..r)
                    .map(|i| {
                        let mut acc = Poly::zero();
                        for (j, vj) in v.iter().enumerate() {
                            if !vj.is_zero() && !m[i][j].is_zero() {
                                acc = &acc + &(&m[i][j] * vj);
                            }
                        }
                        acc
                    })
                    .collect();
            }
        }
        let mut next = vec![Poly::zero(); r + 2];
        for (i, slot) in next.iter_mut().enumerate() {
            for (j, cj) in c.iter().enumerate().take(i.min(r) + 1) {
                if !cj.is_zero() && !q[i - j].is_zero() {
                    *slot = &*slot + &(&q[i - j] * cj);
                }
            }
        }
        c = next;
    }
    c
}

fn poly_det(m: Vec<Vec<Poly>>) -> Poly {
    poly_det_within(m, &mut u64::MAX.clone()).expect("an unbounded determinant ends")
}

/// [`poly_det`] within a budget of `work` term products, each product charged before it is
/// formed: `Err(TooLarge::Products(asked))` when the budget would not cover one.
fn poly_det_within(m: Vec<Vec<Poly>>, work: &mut u64) -> Result<Poly, TooLarge> {
    let mut mul = |a: &Poly, b: &Poly| -> Result<Poly, TooLarge> {
        let cost = (a.len() as u64).saturating_mul(b.len() as u64);
        *work = work.checked_sub(cost).ok_or(TooLarge::Products(
            usize::try_from(cost).unwrap_or(usize::MAX),
        ))?;
        Ok(a * b)
    };
    let n = m.len();
    match n {
        0 => Ok(Poly::one()),
        1 => Ok(m[0][0].clone()),
        2 => Ok(&mul(&m[0][0], &m[1][1])? - &mul(&m[0][1], &m[1][0])?),
        3 => {
            let mut acc = Poly::zero();
            for j in 0..3 {
                if m[0][j].is_zero() {
                    continue;
                }
                let (k, l) = ((j + 1) % 3, (j + 2) % 3);
                let cof = &mul(&m[1][k], &m[2][l])? - &mul(&m[1][l], &m[2][k])?;
                acc = &acc + &mul(&m[0][j], &cof)?;
            }
            Ok(acc)
        }
        _ => {
            let before = *work;
            bareiss_within(m, n, work)
                .map(|(d, _)| d)
                .ok_or(TooLarge::Products(
                    usize::try_from(before).unwrap_or(usize::MAX),
                ))
        }
    }
}

/// How hard a pivot is to divide by: atoms force conjugate multiplications, then size.
fn pivot_cost(p: &Poly) -> (bool, usize, i32) {
    let atoms = p.contains_where(|v| v.is_algebraic());
    let degree = p
        .terms()
        .iter()
        .map(|t| t.0.total_degree())
        .max()
        .unwrap_or(0);
    (atoms, p.len(), degree)
}

/// Fraction-free (Bareiss) elimination of a polynomial matrix with full pivoting (the simplest
/// nonzero entry first): returns the determinant of a square matrix (zero when singular, and
/// for non-square input) and the rank. Every quotient is exact in the ring of normal forms
/// (Sylvester's identity), so no GCD is taken.
fn bareiss(m: Vec<Vec<Poly>>, cols: usize) -> (Poly, usize) {
    bareiss_within(m, cols, &mut u64::MAX.clone()).expect("an unbounded elimination ends")
}

/// [`bareiss`] within a budget of `work` term products (each product or exact quotient of two
/// polynomials counts the product of their numbers of terms), which it decreases by what it
/// spends: `None` when the elimination would need more. The count is deterministic, so a
/// refusal is the same on every machine.
fn bareiss_within(mut m: Vec<Vec<Poly>>, cols: usize, work: &mut u64) -> Option<(Poly, usize)> {
    let mut spend = |a: &Poly, b: &Poly| -> Option<()> {
        let cost = (a.len() as u64).saturating_mul(b.len() as u64);
        *work = work.checked_sub(cost)?;
        Some(())
    };
    let rows = m.len();
    let mut prev = Poly::one();
    let mut negative = false;
    let mut rank = 0;
    for r in 0..rows.min(cols) {
        let mut best: Option<(usize, usize, (bool, usize, i32))> = None;
        for (i, row) in m.iter().enumerate().skip(r) {
            for (j, e) in row.iter().enumerate().skip(r) {
                if e.is_zero() {
                    continue;
                }
                let c = pivot_cost(e);
                if best.as_ref().map(|b| c < b.2).unwrap_or(true) {
                    best = Some((i, j, c));
                }
            }
        }
        let Some((pi, pj, _)) = best else {
            break;
        };
        if pi != r {
            m.swap(pi, r);
            negative = !negative;
        }
        if pj != r {
            for row in m.iter_mut() {
                row.swap(pj, r);
            }
            negative = !negative;
        }
        let piv = m[r][r].clone();
        for i in r + 1..rows {
            let f = std::mem::take(&mut m[i][r]);
            if f.is_zero() {
                // Row i only scales: (piv·m_ij) / prev.
                for j in r + 1..cols {
                    if !m[i][j].is_zero() {
                        spend(&piv, &m[i][j])?;
                        let v = &piv * &m[i][j];
                        spend(&v, &prev)?;
                        m[i][j] = divide(&v, &prev).expect("Bareiss quotients are exact");
                    }
                }
                continue;
            }
            for j in r + 1..cols {
                spend(&piv, &m[i][j])?;
                spend(&f, &m[r][j])?;
                let v = &(&piv * &m[i][j]) - &(&f * &m[r][j]);
                m[i][j] = if prev.is_one() || v.is_zero() {
                    v
                } else {
                    spend(&v, &prev)?;
                    divide(&v, &prev).expect("Bareiss quotients are exact")
                };
            }
        }
        prev = piv;
        rank = r + 1;
    }
    let det = if rank == rows && rows == cols {
        if negative {
            -&prev
        } else {
            prev
        }
    } else {
        Poly::zero()
    };
    Some((det, rank))
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = RatFunc;
    fn index(&self, (i, j): (usize, usize)) -> &RatFunc {
        assert!(i < self.rows && j < self.cols, "matrix index out of range");
        &self.data[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut RatFunc {
        assert!(i < self.rows && j < self.cols, "matrix index out of range");
        &mut self.data[i * self.cols + j]
    }
}
