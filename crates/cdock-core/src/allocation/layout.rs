//! The chaser's thruster layout ([`ThrusterLayout`]: 1 to [`MAX_THRUSTERS`] electrosprays,
//! directions in the chaser body frame = chaser RTN) and what its geometry alone decides:
//! whether every push can be opposed ([`ThrusterLayout::one_sided_direction`]).

use nalgebra::Vector3;

use super::settings::Tolerances;
use super::{AllocationError, MAX_THRUSTERS};
use crate::thruster::Electrospray;

/// The chaser's electrospray thrusters: 1 to [`MAX_THRUSTERS`] of them in a fixed-capacity
/// array (no heap). Directions in the chaser body frame (= chaser RTN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrusterLayout {
    thrusters: [Electrospray; MAX_THRUSTERS],
    len: usize,
}

impl ThrusterLayout {
    /// A placeholder (not a valid layout: every field zero, no thrusters), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        thrusters: [Electrospray::PLACEHOLDER; MAX_THRUSTERS],
        len: 0,
    };

    /// A layout of the given (already validated) thrusters, in that order.
    ///
    /// # Errors
    /// [`AllocationError::ThrusterCount`] for none or more than [`MAX_THRUSTERS`].
    pub fn try_new(thrusters: &[Electrospray]) -> Result<Self, AllocationError> {
        let count = thrusters.len();
        let first = match thrusters.first() {
            Some(first) if count <= MAX_THRUSTERS => *first,
            _ => {
                return Err(AllocationError::ThrusterCount {
                    count,
                    max: MAX_THRUSTERS,
                });
            }
        };
        Ok(Self {
            thrusters: core::array::from_fn(|k| thrusters.get(k).copied().unwrap_or(first)),
            len: count,
        })
    }

    /// The thrusters, in order.
    #[must_use]
    pub fn as_slice(&self) -> &[Electrospray] {
        self.thrusters.get(..self.len).unwrap_or(&[])
    }

    /// Number of thrusters.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always `false`: a layout has at least one thruster.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl ThrusterLayout {
    /// The first thruster whose push no combination of the thrusters can oppose, if
    /// there is one: its index and the direction (unit, chaser body) no thrust reaches,
    /// the opposite of its own. Thrust is along `+d_j` for both polarities, so a layout
    /// with such a thruster can push the chaser one way along `d_j` but never back, and an
    /// overshoot could never be corrected (e.g. all emitters along +T). `None` when every
    /// `-d_k` is a non-negative combination of the directions: the thrust cone is the
    /// whole space they span (a planar layout such as three emitters 120 degrees apart
    /// passes; it cannot push out of its plane at all, which saturates, not diverges).
    /// By Caratheodory's theorem a cone member is a combination of at most three
    /// linearly independent directions, so every such subset is tried.
    #[must_use]
    pub fn one_sided_direction(&self) -> Option<(usize, Vector3<f64>)> {
        let dirs = self.as_slice();
        let n = dirs.len();
        let d = |k: usize| {
            dirs.get(k)
                .map_or_else(Vector3::zeros, |t| t.direction_body())
        };
        for k in 0..n {
            let target = -d(k);
            let mut reached = false;
            'subsets: for a in 0..n {
                if in_cone(&[d(a)], &target) {
                    reached = true;
                    break 'subsets;
                }
                for b in a + 1..n {
                    if in_cone(&[d(a), d(b)], &target) {
                        reached = true;
                        break 'subsets;
                    }
                    for c in b + 1..n {
                        if in_cone(&[d(a), d(b), d(c)], &target) {
                            reached = true;
                            break 'subsets;
                        }
                    }
                }
            }
            if !reached {
                return Some((k, target));
            }
        }
        None
    }
}

/// Whether `target` is a non-negative combination of the 1 to 3 `vectors` (taken as
/// linearly independent; a dependent set is left to its subsets), to the cone
/// tolerances of [`Tolerances::DEFAULT`].
fn in_cone(vectors: &[Vector3<f64>], target: &Vector3<f64>) -> bool {
    let Tolerances {
        cone_tolerance,
        cone_residual,
        ..
    } = Tolerances::DEFAULT;
    let coefficients: Option<([f64; 3], usize)> = match *vectors {
        [a] => Some(([a.dot(target), 0.0, 0.0], 1)),
        [a, b] => {
            // Least squares on the plane of a and b: the 2x2 normal equations.
            let (aa, ab, bb) = (a.dot(&a), a.dot(&b), b.dot(&b));
            let det = aa * bb - ab * ab;
            (det > cone_tolerance).then(|| {
                let (at, bt) = (a.dot(target), b.dot(target));
                (
                    [(bb * at - ab * bt) / det, (aa * bt - ab * at) / det, 0.0],
                    2,
                )
            })
        }
        [a, b, c] => nalgebra::Matrix3::from_columns(&[a, b, c])
            .try_inverse()
            .filter(|_| a.cross(&b).dot(&c).abs() > cone_tolerance)
            .map(|inv| {
                let x = inv * target;
                ([x.x, x.y, x.z], 3)
            }),
        _ => None,
    };
    let Some((x, m)) = coefficients else {
        return false;
    };
    let combination = vectors
        .iter()
        .zip(x.iter())
        .fold(Vector3::zeros(), |acc, (v, &w)| acc + v * w);
    x.iter().take(m).all(|&w| w >= -cone_tolerance)
        && (combination - target).norm() <= cone_residual
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout(dirs: &[[f64; 3]]) -> ThrusterLayout {
        let t: Vec<Electrospray> = dirs
            .iter()
            .map(|d| Electrospray::try_new(Vector3::from(*d), 0.5e-3, 1_500.0, 5e5).unwrap())
            .collect();
        ThrusterLayout::try_new(&t).unwrap()
    }

    /// Six axes, a tetrahedron, a spread of five, a planar triangle and an opposed pair
    /// pass; five of the six axes, +R and -R with +T only, all along +T, three orthogonal
    /// axes and a single emitter are one-sided, and the direction returned is the opposite
    /// of a thruster that no thruster has a positive component along (checked by hand).
    #[test]
    fn one_sided_layouts_are_found_exactly() {
        let s = 1.0 / 3.0_f64.sqrt();
        let h = 0.5 * 3.0_f64.sqrt();
        let balanced: [&[[f64; 3]]; 5] = [
            &[
                [1., 0., 0.],
                [-1., 0., 0.],
                [0., 1., 0.],
                [0., -1., 0.],
                [0., 0., 1.],
                [0., 0., -1.],
            ],
            &[[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]],
            &[
                [1., 0., 0.],
                [0., 1., 0.],
                [0., 0., 1.],
                [-s, -s, -s],
                [0.0, -0.6, 0.8],
            ],
            &[[1., 0., 0.], [-0.5, h, 0.], [-0.5, -h, 0.]],
            &[[0., 1., 0.], [0., -1., 0.]],
        ];
        for dirs in balanced {
            assert_eq!(layout(dirs).one_sided_direction(), None, "{dirs:?}");
        }
        let one_sided: [(&[[f64; 3]], usize); 5] = [
            (
                &[
                    [1., 0., 0.],
                    [-1., 0., 0.],
                    [0., 1., 0.],
                    [0., -1., 0.],
                    [0., 0., 1.],
                ],
                4,
            ),
            (&[[1., 0., 0.], [-1., 0., 0.], [0., 1., 0.]], 2),
            (&[[0., 1., 0.], [0., 1., 0.], [0., 1., 0.]], 0),
            (&[[1., 0., 0.], [0., 1., 0.], [0., 0., 1.]], 0),
            (&[[0., 0., 1.]], 0),
        ];
        for (dirs, k) in one_sided {
            let (index, w) = layout(dirs).one_sided_direction().expect("one-sided");
            assert_eq!(index, k, "{dirs:?}");
            assert!((w + Vector3::from(dirs[k])).norm() < 1e-12);
            assert!(
                dirs.iter().all(|d| Vector3::from(*d).dot(&w) <= 1e-12),
                "{dirs:?}"
            );
        }
    }
}
