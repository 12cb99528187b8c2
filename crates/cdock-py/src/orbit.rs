//! Orbital states, conversions and frames (`cdock_core::orbit`), row by row.
//!
//! Column conventions (SI, angles in rad):
//! - MEE: `p [m], f, g, h, k, L [rad]`;
//! - classical: `a [m], e, i [rad], RAAN [rad], argp [rad], nu [rad]`;
//! - Cartesian: `rx, ry, rz [m], vx, vy, vz [m/s]`, ECI;
//! - relative: `rho [m], rho_dot [m/s]`, target LVLH (rates seen in the rotating frame).
//!
//! Defaults are written as literals so that Python's signatures show them; those between
//! GENERATED markers come from the settings declarations (`cargo test -p cdock-cli --test
//! generated` fails when they are stale, `CDOCK_BLESS=1` rewrites them).

use cdock_core::orbit::frames::{self, RelativeState};
use cdock_core::orbit::gauss;
use cdock_core::orbit::{CartesianState, ClassicalElements, Mee};
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::args::{Args, finite, number};
use crate::convert::{Batch, batch_to_numpy, rows, rows_interruptibly};
use crate::errors::BindResult;

/// Splits `[x, y, z, vx, vy, vz]` (m, m/s, ECI) into a validated state.
pub fn cartesian(rv: &[f64; 6]) -> BindResult<CartesianState> {
    let [rx, ry, rz, vx, vy, vz] = *rv;
    Ok(CartesianState::try_new(
        Vector3::new(rx, ry, rz),
        Vector3::new(vx, vy, vz),
    )?)
}

fn state_row(s: &CartesianState) -> [f64; 6] {
    [s.r_m.x, s.r_m.y, s.r_m.z, s.v_mps.x, s.v_mps.y, s.v_mps.z]
}

/// Reads rows of six, maps them with the GIL released, returns `(N, 6)` or `(6,)`.
fn map6<'py>(
    py: Python<'py>,
    name: &str,
    obj: &Bound<'py, PyAny>,
    f: impl Fn(&[f64; 6]) -> BindResult<[f64; 6]> + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let input = rows::<6>(name, obj)?;
    let out = rows_interruptibly(py, input.rows(), |i| f(&input.get(i)?))?;
    Ok(batch_to_numpy(py, &out, &[6], out.items.concat())?)
}

/// Two broadcast row arguments of six, mapped with the GIL released.
fn map6x6<'py>(
    py: Python<'py>,
    (name_a, a): (&'static str, &Bound<'py, PyAny>),
    (name_b, b): (&'static str, &Bound<'py, PyAny>),
    f: impl Fn(&[f64; 6], &[f64; 6]) -> BindResult<[f64; 6]> + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let mut args = Args::default();
    let (a, b) = (args.rows::<6>(name_a, a)?, args.rows::<6>(name_b, b)?);
    let out = rows_interruptibly(py, args.rows_count()?, |i| f(&a.get(i)?, &b.get(i)?))?;
    Ok(batch_to_numpy(py, &out, &[6], out.items.concat())?)
}

#[doc = py_doc!("mee_from_classical")]
#[pyfunction]
pub fn mee_from_classical<'py>(
    py: Python<'py>,
    coe: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map6(py, "coe", coe, |coe| {
        let [a, e, i, raan, argp, nu] = *coe;
        let c = ClassicalElements::try_new(a, e, i, raan, argp, nu)?;
        Ok(Mee::from_classical(&c)?.into())
    })
}

#[doc = py_doc!("classical_from_mee")]
#[pyfunction]
pub fn classical_from_mee<'py>(
    py: Python<'py>,
    mee: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map6(py, "mee", mee, |mee| {
        let c = Mee::try_from(*mee)?.to_classical()?;
        Ok([c.a_m, c.e, c.i_rad, c.raan_rad, c.argp_rad, c.nu_rad])
    })
}

#[doc = py_doc!("cartesian_from_mee")]
#[pyfunction]
#[pyo3(signature = (
    mee, *,
    // BEGIN GENERATED: orbit
    mu = 3.986004418e14,
    // END GENERATED: orbit
))]
pub fn cartesian_from_mee<'py>(
    py: Python<'py>,
    mee: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    map6(py, "mee", mee, |m| {
        Ok(state_row(&Mee::try_from(*m)?.to_cartesian(mu)?))
    })
}

#[doc = py_doc!("mee_from_cartesian")]
#[pyfunction]
#[pyo3(signature = (
    rv, *,
    // BEGIN GENERATED: orbit
    mu = 3.986004418e14,
    // END GENERATED: orbit
))]
pub fn mee_from_cartesian<'py>(
    py: Python<'py>,
    rv: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    map6(py, "rv", rv, |s| {
        Ok(Mee::from_cartesian(&cartesian(s)?, mu)?.into())
    })
}

#[doc = py_doc!("gauss_matrix")]
#[pyfunction]
#[pyo3(signature = (
    mee, *,
    // BEGIN GENERATED: orbit
    mu = 3.986004418e14,
    // END GENERATED: orbit
))]
pub fn gauss_matrix<'py>(
    py: Python<'py>,
    mee: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let input = rows::<6>("mee", mee)?;
    let out = rows_interruptibly(py, input.rows(), |i| {
        let a = gauss::gauss_matrix(&Mee::try_from(input.get(i)?)?, mu)?;
        // The transpose's column-major storage is A in row-major order.
        let mut row = [0.0; 18];
        row.copy_from_slice(a.transpose().as_slice());
        Ok(row)
    })?;
    Ok(batch_to_numpy(py, &out, &[6, 3], out.items.concat())?)
}

#[doc = py_doc!("mee_rate")]
#[pyfunction]
#[pyo3(signature = (
    mee, accel_rtn_mps2, *,
    // BEGIN GENERATED: orbit
    mu = 3.986004418e14,
    // END GENERATED: orbit
))]
pub fn mee_rate<'py>(
    py: Python<'py>,
    mee: &Bound<'py, PyAny>,
    accel_rtn_mps2: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = number)] mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let mut a = Args::default();
    let (m, u) = (
        a.rows::<6>("mee", mee)?,
        a.rows::<3>("accel_rtn_mps2", accel_rtn_mps2)?,
    );
    let out: Batch<[f64; 6]> = rows_interruptibly(py, a.rows_count()?, |i| {
        let u = u.get(i)?;
        for (name, x) in ["u_R (m/s^2)", "u_T (m/s^2)", "u_N (m/s^2)"].iter().zip(u) {
            finite(name, x)?;
        }
        let rate = gauss::mee_rate(&Mee::try_from(m.get(i)?)?, mu, &Vector3::from(u))?;
        Ok(rate.into())
    })?;
    Ok(batch_to_numpy(py, &out, &[6], out.items.concat())?)
}

#[doc = py_doc!("relative_lvlh")]
#[pyfunction]
pub fn relative_lvlh<'py>(
    py: Python<'py>,
    target_rv: &Bound<'py, PyAny>,
    chaser_rv: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let pair = (("target_rv", target_rv), ("chaser_rv", chaser_rv));
    map6x6(py, pair.0, pair.1, |t, c| {
        let rel = frames::relative_lvlh(&cartesian(t)?, &cartesian(c)?)?;
        let (p, v) = (rel.position_m, rel.velocity_mps);
        Ok([p.x, p.y, p.z, v.x, v.y, v.z])
    })
}

#[doc = py_doc!("chaser_from_lvlh")]
#[pyfunction]
pub fn chaser_from_lvlh<'py>(
    py: Python<'py>,
    target_rv: &Bound<'py, PyAny>,
    rel: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map6x6(py, ("target_rv", target_rv), ("rel", rel), |t, r| {
        let [x, y, z, vx, vy, vz] = *r;
        let names = ["rho_R (m)", "rho_T (m)", "rho_N (m)"];
        let rates = ["rho_dot_R (m/s)", "rho_dot_T (m/s)", "rho_dot_N (m/s)"];
        for (name, value) in names.iter().chain(&rates).zip(r) {
            finite(name, *value)?;
        }
        let rel = RelativeState {
            position_m: Vector3::new(x, y, z),
            velocity_mps: Vector3::new(vx, vy, vz),
        };
        Ok(state_row(&frames::chaser_from_lvlh(&cartesian(t)?, &rel)?))
    })
}
