//! The small dense linear algebra of the allocators, on fixed-size nalgebra matrices (no
//! heap): panic-free element access ([`At`]), the basis normal to a direction, the
//! Cholesky factorisation and solve that the active-set QP (`super::qp`) and its hot start
//! (`super::hot_start`) share, the hot start's weighted least-norm solve and the polish's
//! regularised least-norm step (`super::polish`).
//!
//! Loop bounds keep every index inside the fixed dimensions; should one not be, a read
//! gives the scalar's default (zero) and a write does nothing, instead of a panic in
//! flight code.
//!
//! Two Cholesky codes remain, on purpose: [`cholesky_in_place`] (the QP's factor, which
//! went row by row, and the hot start's, which went column by column: both computed every
//! entry with the same operations in the same order, `L_ik = (A_ik - sum_{p<k} L_ip L_kp)
//! / L_kk` with the sum subtracted term by term, from entries already final, so the order
//! of the entries does not change a bit) and
//! nalgebra's in [`least_norm_step`], whose back substitution forms each dot product
//! before subtracting it: a different rounding, kept so that every result stays bit for
//! bit what it was.

use nalgebra::{Matrix4, SMatrix, SVector, Scalar, Vector3, Vector4};

/// Sorts `v` in the order of `f64::total_cmp`, by insertion: the lists sorted on the step
/// path are short (at most `MAX_GRID_POINTS` + `MAX_BREAKPOINTS` points) and mostly in
/// order. Two values equal under `total_cmp` have the same bits, so the result is that of
/// `sort_unstable_by(f64::total_cmp)` bit for bit, without core's sort and its panic on an
/// inconsistent order, which the optimiser cannot remove.
pub(crate) fn sort_total(v: &mut [f64]) {
    for i in 1..v.len() {
        let mut j = i;
        // 0 < j <= i < v.len(): both indices are in range (the `get`s always succeed).
        while let (Some(a), Some(b)) = (j.checked_sub(1).and_then(|k| v.get(k)), v.get(j)) {
            if !a.total_cmp(b).is_gt() {
                break;
            }
            v.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// `x` limited to `[lo, hi]`: the operations of `f64::clamp` (`lo` when `x < lo`, then
/// `hi` when above, else `x`, NaN kept), without its panic when `lo > hi` or either is NaN
/// (then `hi` when `x` is beyond it), so the same bits wherever `f64::clamp` returns.
#[inline]
pub(crate) fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let mut x = x;
    if x < lo {
        x = lo;
    }
    if x > hi {
        x = hi;
    }
    x
}

/// Column `j` of `m`, copied; zeros out of range (the [`At`] convention).
#[inline]
pub(crate) fn column<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    j: usize,
) -> SVector<f64, R> {
    let mut out = SVector::<f64, R>::zeros();
    if let Some(c) = m.column_iter().nth(j) {
        out.copy_from(&c);
    }
    out
}

/// `m[:, ..n] x[..n]` (3-vector), with the operations and order of nalgebra's product of
/// the views `m.columns(0, n) * x.rows(0, n)` (its `gemv`: the first column's term, then
/// each further column's term added to the sum so far; zero for `n = 0`), so the same
/// bits, without the product's dimension check, which the optimiser cannot see through
/// (columns beyond `C` or `L` count as absent).
#[inline]
pub(crate) fn columns_times<const C: usize, const L: usize>(
    m: &SMatrix<f64, 3, C>,
    x: &SVector<f64, L>,
    n: usize,
) -> Vector3<f64> {
    let mut y = Vector3::zeros();
    for (j, (column, &xj)) in m.column_iter().zip(x.iter()).take(n).enumerate() {
        for (yi, &mij) in y.iter_mut().zip(column.iter()) {
            let term = mij * xj;
            *yi = if j == 0 { term } else { term + *yi };
        }
    }
    y
}

/// Element access by `(row, column)`; vectors use column 0.
pub(crate) trait At<T> {
    /// Element `(i, j)`, or `T::default()` out of range.
    fn at(&self, i: usize, j: usize) -> T;
    /// Sets element `(i, j)`; nothing out of range.
    fn put(&mut self, i: usize, j: usize, value: T);
}

impl<T: Scalar + Copy + Default, const R: usize, const C: usize> At<T> for SMatrix<T, R, C> {
    #[inline]
    fn at(&self, i: usize, j: usize) -> T {
        self.get((i, j)).copied().unwrap_or_default()
    }

    #[inline]
    fn put(&mut self, i: usize, j: usize, value: T) {
        if let Some(entry) = self.get_mut((i, j)) {
            *entry = value;
        }
    }
}

/// Two unit vectors completing the unit vector `u` to an orthonormal basis `(e1, e2, u)`
/// (right-handed: `e2 = u x e1`).
pub(crate) fn normal_basis(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (seed - u * seed.dot(u)).normalize();
    (e1, u.cross(&e1))
}

/// Factors the leading `n x n` block of the symmetric matrix whose lower triangle `m`
/// holds as `L L^T`, in place, column by column (`L` in the lower triangle; the upper one
/// is neither read nor written). `false` when it is not positive definite (a pivot not
/// `> 0`, NaN included).
#[inline(always)]
pub(crate) fn cholesky_in_place<const N: usize>(m: &mut SMatrix<f64, N, N>, n: usize) -> bool {
    for j in 0..n {
        let mut d = m.at(j, j);
        for k in 0..j {
            d -= m.at(j, k) * m.at(j, k);
        }
        if !(d > 0.0) {
            return false;
        }
        let d = crate::math::sqrt(d);
        m.put(j, j, d);
        for i in j + 1..n {
            let mut s = m.at(i, j);
            for k in 0..j {
                s -= m.at(i, k) * m.at(j, k);
            }
            m.put(i, j, s / d);
        }
    }
    true
}

/// `(L L^T)^-1 b` for the factor `L` of [`cholesky_in_place`] (leading `n x n` block),
/// by forward and back substitution; entries from `n` on are zero.
#[inline(always)]
pub(crate) fn cholesky_solve<const N: usize>(
    l: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    n: usize,
) -> SVector<f64, N> {
    let mut y = SVector::<f64, N>::zeros();
    for i in 0..n {
        let mut s = b.at(i, 0);
        for k in 0..i {
            s -= l.at(i, k) * y.at(k, 0);
        }
        y.put(i, 0, s / l.at(i, i));
    }
    for i in (0..n).rev() {
        let mut s = y.at(i, 0);
        for k in i + 1..n {
            s -= l.at(k, i) * y.at(k, 0);
        }
        y.put(i, 0, s / l.at(i, i));
    }
    y
}

/// The least-norm solution of `A x = b` in the metric of the positive diagonal `h`
/// (`min 1/2 x^T diag(h) x` subject to the leading `rows` rows): `x = H^-1 A^T mu` with
/// `(A H^-1 A^T) mu = b`, over the columns `k < n` with `free(k)` (the others are zero).
/// Returns `x` and `mu`; `None` when the Gram matrix is not positive definite (dependent
/// rows).
#[inline(always)]
pub(crate) fn weighted_least_norm<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    h: &SVector<f64, C>,
    b: &SVector<f64, R>,
    rows: usize,
    n: usize,
    free: impl Fn(usize) -> bool,
) -> Option<(SVector<f64, C>, SVector<f64, R>)> {
    // The Gram matrix of the used rows over the free columns, factored in place (loops
    // over the used block only).
    let mut gram = SMatrix::<f64, R, R>::zeros();
    for i in 0..rows {
        for j in 0..=i {
            let mut sum = 0.0;
            for k in (0..n).filter(|&k| free(k)) {
                sum += a.at(i, k) * a.at(j, k) / h.at(k, 0);
            }
            gram.put(i, j, sum);
        }
    }
    if !cholesky_in_place(&mut gram, rows) {
        return None;
    }
    let mu = cholesky_solve(&gram, b, rows);
    let mut x = SVector::<f64, C>::zeros();
    for k in (0..n).filter(|&k| free(k)) {
        let mut sum = 0.0;
        for i in 0..rows {
            sum += a.at(i, k) * mu.at(i, 0);
        }
        x.put(k, 0, sum / h.at(k, 0));
    }
    Some((x, mu))
}

/// The regularised least-norm step `A^T (A A^T + eps I)^-1 r` of the polish, for the first
/// `rows` of the four rows of `a` (the others are zero and get a unit diagonal so that the
/// factor exists), `eps = regularisation` times the Gram matrix's largest diagonal entry;
/// by nalgebra's Cholesky (see the module docs). `None` when the factor does not exist.
pub(crate) fn least_norm_step<const C: usize>(
    a: &SMatrix<f64, 4, C>,
    residual: &Vector4<f64>,
    rows: usize,
    regularisation: f64,
) -> Option<SVector<f64, C>> {
    // `A A^T` and `A^T mu` as nalgebra's products form them (`gemv` over the columns:
    // `y = a_0 x_0`, then `y = a_k x_k + y`), without the transposed copy of `A` on the
    // stack.
    let mut gram = Matrix4::<f64>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            let mut sum = a.at(i, 0) * a.at(j, 0);
            for k in 1..C {
                sum += a.at(i, k) * a.at(j, k);
            }
            gram.put(i, j, sum);
        }
    }
    for i in rows..4 {
        gram.put(i, i, 1.0);
    }
    let regularised = gram + Matrix4::identity() * (regularisation * gram.diagonal().amax());
    let cholesky = regularised.cholesky()?;
    let mu = cholesky.solve(residual);
    let mut step = SVector::<f64, C>::zeros();
    for k in 0..C {
        let mut sum = a.at(0, k) * mu.at(0, 0);
        for i in 1..4 {
            sum += a.at(i, k) * mu.at(i, 0);
        }
        step.put(k, 0, sum);
    }
    Some(step)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Awkward values: signed zeros, subnormals, large and small magnitudes, NaN.
    const AWKWARD: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -1.5,
        5e-324,
        -2.2e-308,
        1e300,
        -3.7e-5,
        0.1,
        2.5,
        -1e-300,
        f64::NAN,
    ];

    /// A value of [`AWKWARD`] or a pseudo-random one (a fixed LCG), by `k`.
    fn value(k: usize, state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        if k % 3 == 0 {
            AWKWARD[(*state >> 33) as usize % AWKWARD.len()]
        } else {
            ((*state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5) * 10f64.powi((k % 7) as i32 - 3)
        }
    }

    /// `columns_times` gives the bits of nalgebra's product of the views
    /// `m.columns(0, n) * x.rows(0, n)`, which it replaces, for every `n` from 0 to all
    /// columns (signed zeros included: a sum that starts from the first term, not from +0).
    #[test]
    fn columns_times_is_nalgebras_product_bit_for_bit() {
        let mut state = 7;
        for trial in 0..400 {
            let m = SMatrix::<f64, 3, 9>::from_fn(|i, j| value(trial + i + 3 * j, &mut state));
            let x = SVector::<f64, 11>::from_fn(|i, _| value(trial + 2 * i + 1, &mut state));
            for n in 0..=9 {
                let want = m.columns(0, n) * x.rows(0, n);
                let got = columns_times(&m, &x, n);
                for i in 0..3 {
                    assert_eq!(
                        got[i].to_bits(),
                        want[i].to_bits(),
                        "trial {trial}, n {n}, row {i}"
                    );
                }
            }
        }
        // -0.0 from the first column alone stays -0.0 (not +0 + -0 = +0).
        let m = SMatrix::<f64, 3, 2>::from_column_slice(&[-0.0, 1.0, 0.0, 5.0, 5.0, 5.0]);
        let x = SVector::<f64, 2>::new(1.0, 2.0);
        assert_eq!(columns_times(&m, &x, 1)[0].to_bits(), (-0.0_f64).to_bits());
        assert_eq!(columns_times(&m, &x, 0), Vector3::zeros());
    }

    /// `clamp` gives the bits of `f64::clamp` wherever that returns (`lo <= hi`, neither
    /// NaN), NaN `x` included, and `hi` instead of its panic for crossed bounds.
    #[test]
    fn clamp_is_f64_clamp_bit_for_bit() {
        let mut state = 11;
        for k in 0..3000 {
            let x = value(k, &mut state);
            let a = value(k + 1, &mut state);
            let b = value(k + 2, &mut state);
            if a.is_nan() || b.is_nan() {
                continue;
            }
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            assert_eq!(
                clamp(x, lo, hi).to_bits(),
                x.clamp(lo, hi).to_bits(),
                "{x} in [{lo}, {hi}]"
            );
        }
        assert_eq!(clamp(0.5, 1.0, -1.0), -1.0);
        assert_eq!(clamp(-0.0, 0.0, 1.0).to_bits(), (-0.0_f64).to_bits());
    }

    /// `sort_total` gives the bits of `sort_unstable_by(f64::total_cmp)`, on lists of
    /// every length up to 90 (core's sort changes method above 20), with duplicates,
    /// signed zeros and NaN.
    #[test]
    fn sort_total_is_cores_sort_bit_for_bit() {
        let mut state = 3;
        for len in 0..=90 {
            for trial in 0..8 {
                let mut v: Vec<f64> = (0..len).map(|k| value(k + trial, &mut state)).collect();
                if trial % 2 == 0 {
                    // Mostly in order, as the grid and its breakpoints are.
                    v.sort_unstable_by(f64::total_cmp);
                    v.truncate(len * 2 / 3);
                    v.extend((0..len - v.len()).map(|k| value(k, &mut state)));
                }
                let mut want = v.clone();
                want.sort_unstable_by(f64::total_cmp);
                sort_total(&mut v);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&v), bits(&want), "len {len}, trial {trial}");
            }
        }
    }

    /// `column` copies nalgebra's column, and gives zeros out of range.
    #[test]
    fn column_copies_the_column() {
        let m = SMatrix::<f64, 3, 4>::from_fn(|i, j| (10 * i + j) as f64);
        for j in 0..4 {
            assert_eq!(column(&m, j), m.column(j).clone_owned());
        }
        assert_eq!(column(&m, 4), Vector3::zeros());
    }

    /// The factor and solve against a hand computation: `A = [[4, 2], [2, 3]]` has
    /// `L = [[2, 0], [1, sqrt 2]]`, and `A x = (2, 1)` has `x = (1/2, 0)`; a matrix that
    /// is not positive definite is refused.
    #[test]
    fn cholesky_matches_a_hand_factor() {
        let mut m = SMatrix::<f64, 3, 3>::zeros();
        m.put(0, 0, 4.0);
        m.put(1, 0, 2.0);
        m.put(1, 1, 3.0);
        assert!(cholesky_in_place(&mut m, 2));
        assert_eq!((m.at(0, 0), m.at(1, 0)), (2.0, 1.0));
        assert!((m.at(1, 1) - 2f64.sqrt()).abs() < 1e-15);
        let b = SVector::<f64, 3>::new(2.0, 1.0, 7.0);
        let x = cholesky_solve(&m, &b, 2);
        assert!((x.x - 0.5).abs() < 1e-15 && x.y.abs() < 1e-15 && x.z == 0.0);
        let mut bad = SMatrix::<f64, 2, 2>::zeros();
        bad.put(0, 0, 1.0);
        bad.put(1, 0, 2.0);
        bad.put(1, 1, 1.0);
        assert!(!cholesky_in_place(&mut bad, 2));
    }

    /// The weighted least-norm solution against its closed form: `min 1/2 (x1^2 + 2 x2^2)`
    /// subject to `x1 + x2 = 3` is `x = (2, 1)` (`x_k = mu / h_k`, `mu = 3 / (1 + 1/2)`);
    /// a column left out stays zero.
    #[test]
    fn weighted_least_norm_matches_the_closed_form() {
        let mut a = SMatrix::<f64, 2, 3>::zeros();
        a.put(0, 0, 1.0);
        a.put(0, 1, 1.0);
        a.put(0, 2, 1.0);
        let h = SVector::<f64, 3>::new(1.0, 2.0, 1.0);
        let b = SVector::<f64, 2>::new(3.0, 0.0);
        let (x, mu) = weighted_least_norm(&a, &h, &b, 1, 3, |k| k != 2).unwrap();
        assert!((x.x - 2.0).abs() < 1e-14 && (x.y - 1.0).abs() < 1e-14 && x.z == 0.0);
        assert!((mu.x - 2.0).abs() < 1e-14);
    }

    /// The basis is orthonormal and right-handed for directions near and far from x.
    #[test]
    fn normal_basis_is_orthonormal() {
        for u in [
            Vector3::x(),
            Vector3::new(0.6, 0.8, 0.0),
            Vector3::new(-1.0, 2.0, 2.0) / 3.0,
        ] {
            let (e1, e2) = normal_basis(&u);
            for (a, b) in [(e1, e2), (e1, u), (e2, u)] {
                assert!(a.dot(&b).abs() < 1e-15);
            }
            assert!((e1.norm() - 1.0).abs() < 1e-15 && (e2.norm() - 1.0).abs() < 1e-15);
            assert!((e1.cross(&e2) - u).norm() < 1e-15);
        }
    }
}
