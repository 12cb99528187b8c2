//! Panic-free element access for the fixed-size nalgebra matrices of the allocators'
//! dense linear algebra. Loop bounds keep every index inside the fixed dimensions; should
//! one not be, a read gives the scalar's default (zero) and a write does nothing, instead
//! of a panic in flight code.

use nalgebra::{SMatrix, Scalar};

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
