//! Shared helpers, limits and imports of the integrate tests.

pub use cdock_core::Error;
pub use cdock_core::integrate::{
    AbsTol, AdaptiveSettings, Dopri5, EventDirection, EventSettings, IntegrateError, find_event,
    find_events, integrate_adaptive, rk4_integrate, rk4_step,
};
pub use cdock_core::orbit::OrbitError;
pub use core::f64::consts::PI;
pub use nalgebra::{SVector, Vector1, Vector2, Vector3, Vector6};

pub const MU: f64 = 3.986_004_418e14;

/// Which error variant a case expects.
pub type Expect = fn(&IntegrateError) -> bool;

pub type Rhs<const N: usize> = fn(f64, &SVector<f64, N>) -> Result<SVector<f64, N>, Error>;

/// y' = -y.
pub fn decay(_t: f64, y: &Vector1<f64>) -> Result<Vector1<f64>, Error> {
    Ok(-y)
}

/// Harmonic oscillator x'' = -W^2 x as (x, v).
pub const W: f64 = 2.0;
pub fn oscillator(_t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, Error> {
    Ok(Vector2::new(y.y, -W * W * y.x))
}

/// Exact oscillator state at `t` from `(x0, v0)` at `t0`.
pub fn oscillator_exact(t0: f64, y0: &Vector2<f64>, t: f64) -> Vector2<f64> {
    let (s, c) = (W * (t - t0)).sin_cos();
    Vector2::new(y0.x * c + y0.y / W * s, -y0.x * W * s + y0.y * c)
}

/// Cartesian two-body motion (r, v) in m, m/s.
pub fn two_body(_t: f64, y: &Vector6<f64>) -> Result<Vector6<f64>, Error> {
    let r = Vector3::new(y[0], y[1], y[2]);
    let a = -MU / r.norm().powi(3) * r;
    Ok(Vector6::new(y[3], y[4], y[5], a.x, a.y, a.z))
}

/// A Kepler orbit: semi-major axis, eccentricity, inclination (about ECI x, so the node
/// line is x) and argument of periapsis.
pub struct Kepler {
    pub a: f64,
    pub e: f64,
    pub i: f64,
    pub w: f64,
}

impl Kepler {
    pub fn mean_motion(&self) -> f64 {
        (MU / self.a.powi(3)).sqrt()
    }

    pub fn period(&self) -> f64 {
        2.0 * PI / self.mean_motion()
    }

    /// Eccentric anomaly from mean anomaly by Newton's method.
    pub fn eccentric_anomaly(&self, m: f64) -> f64 {
        let mut ea = if self.e < 0.8 { m } else { PI };
        for _ in 0..50 {
            let d = (ea - self.e * ea.sin() - m) / (1.0 - self.e * ea.cos());
            ea -= d;
            if d.abs() < 1e-15 {
                break;
            }
        }
        ea
    }

    /// Mean anomaly at true anomaly `nu`.
    pub fn mean_anomaly_at(&self, nu: f64) -> f64 {
        let ea = 2.0 * (((1.0 - self.e) / (1.0 + self.e)).sqrt() * (nu / 2.0).tan()).atan();
        ea - self.e * ea.sin()
    }

    /// ECI state at mean anomaly `m`.
    pub fn state(&self, m: f64) -> Vector6<f64> {
        let ea = self.eccentric_anomaly(m);
        let (s, c) = ea.sin_cos();
        let b = self.a * (1.0 - self.e * self.e).sqrt();
        let edot = self.mean_motion() / (1.0 - self.e * c);
        let r_pf = Vector3::new(self.a * (c - self.e), b * s, 0.0);
        let v_pf = Vector3::new(-self.a * s * edot, b * c * edot, 0.0);
        let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), self.i)
            * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), self.w);
        let (r, v) = (rot * r_pf, rot * v_pf);
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    pub fn energy(y: &Vector6<f64>) -> f64 {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        0.5 * v.norm_squared() - MU / r.norm()
    }

    pub fn angular_momentum(y: &Vector6<f64>) -> Vector3<f64> {
        Vector3::new(y[0], y[1], y[2]).cross(&Vector3::new(y[3], y[4], y[5]))
    }
}

pub const ORBIT: Kepler = Kepler {
    a: 7_000e3,
    e: 0.5,
    i: 0.3,
    w: 0.7,
};

/// Tight settings for Kepler orbits in m and m/s.
pub fn kepler_settings(rtol: f64) -> AdaptiveSettings<6> {
    AdaptiveSettings {
        rtol,
        atol: AbsTol::PerComponent(Vector6::new(1e-6, 1e-6, 1e-6, 1e-9, 1e-9, 1e-9)),
        ..AdaptiveSettings::default()
    }
}

pub fn position_error(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm()
}
