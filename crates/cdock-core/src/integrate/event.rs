//! Location of events (zeros of a scalar function of time and state) inside one step,
//! on the step's dense output.

use nalgebra::SVector;

use super::{DenseOutput, IntegrateError};

/// Which sign changes of the event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EventDirection {
    /// Both directions (default).
    #[default]
    Any,
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
}

/// Settings of [`find_event`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventSettings {
    /// Time tolerance of the located root, s, > 0: the true zero of the interpolated
    /// event function lies within this of the returned time. Default 1e-9 s.
    pub time_tol_s: f64,
    /// Equal sub-intervals of the step on which the sign is sampled, >= 1. More samples
    /// catch pairs of zeros closer together than a step. Default 4.
    pub samples: u32,
    /// Iteration limit of Brent's method, >= 1. Default 100.
    pub max_iterations: u32,
    /// Which crossings count. Default [`EventDirection::Any`].
    pub direction: EventDirection,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self {
            time_tol_s: 1e-9,
            samples: 4,
            max_iterations: 100,
            direction: EventDirection::Any,
        }
    }
}

impl EventSettings {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`IntegrateError::InvalidEventTolerance`], [`IntegrateError::ZeroEventSamples`] or
    /// [`IntegrateError::ZeroEventIterations`].
    pub fn validate(&self) -> Result<(), IntegrateError> {
        if !(self.time_tol_s.is_finite() && self.time_tol_s > 0.0) {
            return Err(IntegrateError::InvalidEventTolerance {
                time_tol_s: self.time_tol_s,
            });
        }
        if self.samples == 0 {
            return Err(IntegrateError::ZeroEventSamples);
        }
        if self.max_iterations == 0 {
            return Err(IntegrateError::ZeroEventIterations);
        }
        Ok(())
    }
}

/// A located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event<const N: usize> {
    /// Time of the event, s.
    pub t_s: f64,
    /// Interpolated state at `t_s`.
    pub y: SVector<f64, N>,
    /// Event function at `t_s` (close to zero).
    pub g: f64,
    /// True when the function goes from negative to positive.
    pub rising: bool,
}

/// The first zero crossing, in the direction of integration, of the event function
/// `g(t_s, y)` inside the step described by `dense`, or `None` if there is none.
///
/// The sign of `g` is sampled at `settings.samples` equal sub-intervals; in the first
/// sub-interval where it changes (in the requested direction), the zero is located by
/// Brent's method (Brent 1973, `zeroin`) on the dense output to `settings.time_tol_s`.
/// A zero exactly at the start of the step is not reported (it belongs to the previous
/// step, whose end it was); a zero exactly at a sample point or at the end of the step is.
/// A touching zero (`+, 0, +`) found at a sample point counts as a crossing.
///
/// # Errors
/// [`EventSettings::validate`] errors, [`IntegrateError::NonFiniteEventFunction`],
/// [`IntegrateError::EventNotConverged`], or the event function's own error.
pub fn find_event<G, E, const N: usize>(
    dense: &DenseOutput<N>,
    g: &mut G,
    settings: &EventSettings,
) -> Result<Option<Event<N>>, E>
where
    G: FnMut(f64, &SVector<f64, N>) -> Result<f64, E>,
    E: From<IntegrateError>,
{
    let mut g_one = |t_s: f64, y: &SVector<f64, N>| -> Result<[f64; 1], E> { Ok([g(t_s, y)?]) };
    let [first] = find_events(dense, &mut g_one, None, settings)?.first;
    Ok(first)
}

/// What [`find_events`] found in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Events<const N: usize, const M: usize> {
    /// For each event function, its first crossing in the step, exactly as
    /// [`find_event`] would return it for that function alone.
    pub first: [Option<Event<N>>; M],
    /// The functions' values at the end of the step when none of them crossed in it
    /// (`None` otherwise): the values at the start of the next step, if the state is not
    /// changed in between (the dense output returns its stored end state exactly).
    pub g_end: Option<[f64; M]>,
}

/// [`find_event`] for `M` event functions at once: `g(t_s, y)` returns all their values,
/// so that work they share (a frame conversion, say) is done once per sample. Component
/// `i` of [`Events::first`] is what [`find_event`] returns for component `i` of `g`
/// alone: the functions are sampled at the same times, each crossing is located by
/// Brent's method on its own function, and sampling stops once every function has
/// crossed.
///
/// `g_start` are the values at the start of the step if the caller has them (for instance
/// [`Events::g_end`] of the previous step); they must equal `g` at `dense.y_start()`.
/// `None` evaluates them.
///
/// # Errors
/// As [`find_event`]; a non-finite value of a function is an error only while that
/// function is still searched for.
pub fn find_events<G, E, const N: usize, const M: usize>(
    dense: &DenseOutput<N>,
    g: &mut G,
    g_start: Option<[f64; M]>,
    settings: &EventSettings,
) -> Result<Events<N, M>, E>
where
    G: FnMut(f64, &SVector<f64, N>) -> Result<[f64; M], E>,
    E: From<IntegrateError>,
{
    settings.validate()?;
    let (t_a, t_b) = (dense.t_start_s(), dense.t_end_s());
    // The values at `t_s`; those of the functions still searched for must be finite.
    let mut eval_g = |t_s: f64, searching: &[bool; M]| -> Result<[f64; M], E> {
        let values = g(t_s, &dense.eval(t_s)?)?;
        check_event_values(t_s, &values, searching)?;
        Ok(values)
    };
    let mut searching = [true; M];
    let mut first: [Option<Event<N>>; M] = [None; M];
    let mut g_prev = match g_start {
        Some(values) => {
            check_event_values(t_a, &values, &searching)?;
            values
        }
        None => eval_g(t_a, &searching)?,
    };
    let n = f64::from(settings.samples);
    let mut t_prev = t_a;
    for i in 1..=settings.samples {
        let t_i = if i == settings.samples {
            t_b
        } else {
            t_a + (t_b - t_a) * (f64::from(i) / n)
        };
        let g_i = eval_g(t_i, &searching)?;
        for (index, ((slot, search), (&prev, &now))) in first
            .iter_mut()
            .zip(searching.iter_mut())
            .zip(g_prev.iter().zip(g_i.iter()))
            .enumerate()
        {
            if !*search {
                continue;
            }
            let rising = prev < 0.0 && now >= 0.0;
            let falling = prev > 0.0 && now <= 0.0;
            let wanted = match settings.direction {
                EventDirection::Any => rising || falling,
                EventDirection::Rising => rising,
                EventDirection::Falling => falling,
            };
            if wanted {
                // Only this function is located (and checked) inside the sub-interval.
                let mut only = [false; M];
                for (j, o) in only.iter_mut().enumerate() {
                    *o = j == index;
                }
                let mut eval_one = |t_s: f64| -> Result<f64, E> {
                    let values = eval_g(t_s, &only)?;
                    Ok(values.get(index).copied().unwrap_or(f64::NAN))
                };
                let (t_s, g_root) = brent(&mut eval_one, t_prev, prev, t_i, now, settings)?;
                *slot = Some(Event {
                    t_s,
                    y: dense.eval(t_s)?,
                    g: g_root,
                    rising,
                });
                *search = false;
            }
        }
        if searching.iter().all(|s| !s) {
            return Ok(Events { first, g_end: None });
        }
        t_prev = t_i;
        g_prev = g_i;
    }
    let none_crossed = first.iter().all(Option::is_none);
    Ok(Events {
        first,
        g_end: none_crossed.then_some(g_prev),
    })
}

/// [`IntegrateError::NonFiniteEventFunction`] for the first non-finite value among those
/// flagged in `checked`.
fn check_event_values<const M: usize>(
    t_s: f64,
    values: &[f64; M],
    checked: &[bool; M],
) -> Result<(), IntegrateError> {
    match values
        .iter()
        .zip(checked.iter())
        .find(|&(v, &c)| c && !v.is_finite())
    {
        None => Ok(()),
        Some((&value, _)) => Err(IntegrateError::NonFiniteEventFunction { t_s, value }),
    }
}

/// Brent's method on a bracket `[a, b]` with `g(a) g(b) <= 0`, `g(a) != 0`. Returns the
/// time and the function value there.
pub(crate) fn brent<G, E>(
    g: &mut G,
    a0: f64,
    fa0: f64,
    b0: f64,
    fb0: f64,
    settings: &EventSettings,
) -> Result<(f64, f64), E>
where
    G: FnMut(f64) -> Result<f64, E>,
    E: From<IntegrateError>,
{
    let (mut a, mut fa, mut b, mut fb) = (a0, fa0, b0, fb0);
    if fb == 0.0 {
        return Ok((b, fb));
    }
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..settings.max_iterations {
        if (fb > 0.0) == (fc > 0.0) {
            // Keep the root between b and c.
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * settings.time_tol_s;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol || fb == 0.0 {
            return Ok((b, fb));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant when only two points differ.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            // Bisection.
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol {
            d
        } else if xm >= 0.0 {
            tol
        } else {
            -tol
        };
        fb = g(b)?;
    }
    Err(IntegrateError::EventNotConverged {
        t_lo_s: a0.min(b0),
        t_hi_s: a0.max(b0),
        time_tol_s: settings.time_tol_s,
        max_iterations: settings.max_iterations,
    }
    .into())
}
