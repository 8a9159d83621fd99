//! Dense matrices over the field of rational functions: determinant, solve, inverse, rank,
//! null space. Small sizes (the mechanics of a vehicle has a handful of pseudovelocities), so
//! plain Gaussian elimination with exact pivots.

use super::ratfunc::RatFunc;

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

    /// Row echelon form by exact elimination; returns the pivot columns and the determinant
    /// factor (product of pivots with row-swap signs) for square inputs.
    fn echelon(&mut self) -> (Vec<usize>, RatFunc) {
        let mut pivots = Vec::new();
        let mut det = RatFunc::one();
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
                det = RatFunc::zero();
                continue;
            };
            if p != r {
                for j in 0..self.cols {
                    self.data.swap(p * self.cols + j, r * self.cols + j);
                }
                det = -det;
            }
            let piv = self[(r, c)].clone();
            det = &det * &piv;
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
        (pivots, det)
    }

    /// The determinant.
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
                let mut m = self.clone();
                let (piv, det) = m.echelon();
                if piv.len() < self.rows {
                    RatFunc::zero()
                } else {
                    det
                }
            }
        }
    }

    /// The rank over the field of rational functions (the generic rank).
    pub fn rank(&self) -> usize {
        let mut m = self.clone();
        m.echelon().0.len()
    }

    /// Solves `self · x = b` for a square nonsingular matrix; `None` when singular.
    pub fn solve(&self, b: &[RatFunc]) -> Option<Vec<RatFunc>> {
        assert_eq!(self.rows, self.cols, "solve with a non-square matrix");
        assert_eq!(
            self.rows,
            b.len(),
            "solve with a right-hand side of the wrong length"
        );
        let n = self.rows;
        let mut aug = Matrix::from_fn(n, n + 1, |i, j| {
            if j < n {
                self[(i, j)].clone()
            } else {
                b[i].clone()
            }
        });
        let (piv, _) = aug.echelon();
        if piv.len() < n || piv.iter().any(|&c| c >= n) {
            return None;
        }
        Some((0..n).map(|i| aug[(i, n)].clone()).collect())
    }

    /// The inverse of a square matrix; `None` when singular.
    pub fn inverse(&self) -> Option<Matrix> {
        assert_eq!(self.rows, self.cols, "inverse of a non-square matrix");
        let n = self.rows;
        let mut aug = Matrix::from_fn(n, 2 * n, |i, j| {
            if j < n {
                self[(i, j)].clone()
            } else if j - n == i {
                RatFunc::one()
            } else {
                RatFunc::zero()
            }
        });
        let (piv, _) = aug.echelon();
        if piv.len() < n || piv[n - 1] >= n {
            return None;
        }
        Some(Matrix::from_fn(n, n, |i, j| aug[(i, j + n)].clone()))
    }

    /// A basis of the right null space {x : self · x = 0}, each vector with its free entry 1.
    pub fn null_space(&self) -> Vec<Vec<RatFunc>> {
        let mut m = self.clone();
        let (piv, _) = m.echelon();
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
