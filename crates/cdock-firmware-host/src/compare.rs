//! Firmware outputs against the host's, quantity by quantity.

use crate::protocol::{
    ALLOCATION_VALUES, CONTROL_NAMES, CONTROL_VALUES, StepReport, allocation_name,
};

/// `|a - b| / max(|a|, |b|)`, 0 for equal bits (and for two zeros of either sign); 1 if
/// exactly one of them is NaN, infinite for two different non-finite values.
#[must_use]
pub fn relative(a: f64, b: f64) -> f64 {
    if a.to_bits() == b.to_bits() || a == b {
        0.0
    } else if a.is_nan() || b.is_nan() {
        1.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Median of `x` (mean of the two middle values for an even count), NaN if empty.
#[must_use]
pub fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match (v.get(n / 2), n.checked_sub(1).and_then(|m| v.get(m / 2))) {
        (Some(hi), Some(lo)) if n % 2 == 0 => 0.5 * (hi + lo),
        (Some(mid), _) => *mid,
        _ => f64::NAN,
    }
}

/// Largest of `x`, NaN if empty.
#[must_use]
pub fn max(x: &[f64]) -> f64 {
    x.iter().copied().reduce(f64::max).unwrap_or(f64::NAN)
}

/// One quantity's agreement over all steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// Its name.
    pub name: &'static str,
    /// Largest relative difference.
    pub max_relative: f64,
    /// Steps where the bits differ.
    pub differing_steps: usize,
}

/// All quantities' agreement.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Steps compared.
    pub steps: usize,
    /// One entry per reported value.
    pub quantities: Vec<Quantity>,
    /// The first values beyond the tolerance, in words (empty when all agree).
    pub failures: Vec<String>,
}

impl Comparison {
    /// Prints the summary: bit-identical or not, every quantity that differs and, with
    /// `failures`, the values beyond the tolerance.
    pub fn print(&self, board: &str, failures: bool) {
        let differing: Vec<&Quantity> = self
            .quantities
            .iter()
            .filter(|q| q.differing_steps > 0)
            .collect();
        let worst = self
            .quantities
            .iter()
            .map(|q| q.max_relative)
            .fold(0.0, f64::max);
        if differing.is_empty() {
            println!(
                "{board}: all {} values of all {} steps bit-identical to the host's",
                self.quantities.len(),
                self.steps
            );
        } else {
            println!(
                "{board}: {} of {} quantities differ in some bits; largest relative difference {worst:.3e}:",
                differing.len(),
                self.quantities.len()
            );
            for q in differing {
                println!(
                    "  {:<20} max relative {:.3e}, {} of {} steps not bit-identical",
                    q.name, q.max_relative, q.differing_steps, self.steps
                );
            }
        }
        if failures {
            for f in &self.failures {
                println!("  BEYOND TOLERANCE: {f}");
            }
        }
    }
}

/// Compares `firmware` with `host` step by step; an error if the steps do not match.
/// Values that differ by more than `tolerance` (relative) are listed in
/// [`Comparison::failures`].
pub fn compare(
    firmware: &[StepReport],
    host: &[StepReport],
    tolerance: f64,
) -> Result<Comparison, String> {
    if firmware.len() != host.len() {
        return Err(format!(
            "the firmware reported {} steps, the host computed {}",
            firmware.len(),
            host.len()
        ));
    }
    let names = CONTROL_NAMES
        .iter()
        .copied()
        .chain((0..ALLOCATION_VALUES).map(allocation_name));
    let mut quantities: Vec<Quantity> = names
        .map(|name| Quantity {
            name,
            max_relative: 0.0,
            differing_steps: 0,
        })
        .collect();
    let mut failures = Vec::new();
    for (f, h) in firmware.iter().zip(host) {
        if (f.window, f.step) != (h.window, h.step) {
            return Err(format!(
                "the firmware reported window {} step {} where the host has window {} step {}",
                f.window, f.step, h.window, h.step
            ));
        }
        let fv = f.control.iter().chain(&f.allocation);
        let hv = h.control.iter().chain(&h.allocation);
        for (i, ((a, b), q)) in fv.zip(hv).zip(quantities.iter_mut()).enumerate() {
            let rel = relative(*a, *b);
            q.max_relative = q.max_relative.max(rel);
            q.differing_steps += usize::from(a.to_bits() != b.to_bits());
            if rel > tolerance && failures.len() < 20 {
                let kind = if i < CONTROL_VALUES {
                    "controller"
                } else {
                    "allocation"
                };
                failures.push(format!(
                    "step {} ({kind} {}): firmware {a:e}, host {b:e}, relative {rel:.3e}",
                    f.step, q.name
                ));
            }
        }
    }
    Ok(Comparison {
        steps: firmware.len(),
        quantities,
        failures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{
        FRAME_BYTES, Frame, HEADER_BYTES, ProtocolError, encode, frames, header, parse_step,
        write_step,
    };

    #[test]
    fn relative_difference() {
        assert_eq!(relative(1.0, 1.0), 0.0);
        assert_eq!(relative(0.0, -0.0), 0.0);
        assert_eq!(relative(2.0, 1.0), 0.5);
        assert_eq!(relative(-1.0, 1.0), 2.0);
        assert_eq!(relative(1.0, f64::NAN), 1.0);
        let next = f64::from_bits(1.0_f64.to_bits() + 1);
        assert_eq!(relative(1.0, next), f64::EPSILON / next);
    }

    #[test]
    fn median_and_max() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
        assert_eq!(max(&[1.0, 5.0, 2.0]), 5.0);
    }

    fn report(step: u32, x: f64) -> StepReport {
        let mut r = StepReport {
            window: 1,
            step,
            control_ticks: 12,
            allocation_ticks: 345,
            control: [0.0; CONTROL_VALUES],
            allocation: [0.0; ALLOCATION_VALUES],
        };
        for (i, v) in r
            .control
            .iter_mut()
            .chain(r.allocation.iter_mut())
            .enumerate()
        {
            *v = x * (i as f64 + 1.0).sqrt() - 0.25;
        }
        r
    }

    /// The line the firmware writes parses back to the same bits; anything else is not
    /// a step line.
    #[test]
    fn step_lines_round_trip() {
        let mut r = report(7, 1.0 / 3.0);
        r.allocation[5] = -0.0;
        r.control[2] = f64::MIN_POSITIVE / 3.0;
        let mut line = String::new();
        write_step(&mut line, &r).unwrap();
        assert!(line.ends_with('\n'));
        let back = parse_step(line.trim_end()).unwrap();
        assert_eq!(back.window, r.window);
        assert_eq!((back.control_ticks, back.allocation_ticks), (12, 345));
        for (a, b) in back
            .control
            .iter()
            .chain(&back.allocation)
            .zip(r.control.iter().chain(&r.allocation))
        {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert!(parse_step("STACK region=1").is_none());
        assert!(parse_step(&format!("{} 00", line.trim_end())).is_none());
        assert!(parse_step("S 1 2 3 4 zz").is_none());
    }

    #[test]
    fn input_blob_round_trip() {
        let fr = |k: u32| Frame {
            window: k / 2,
            step: 100 + k,
            t_s: f64::from(k),
            target: [4.2e7, 1e-4, -2e-4, 3e-4, -4e-4, 1.5 + f64::from(k)],
            chaser: [4.2e7 + 1.0, 1e-4, -2e-4, 3e-4, -4e-4, 1.5],
            mass_kg: 150.0 - f64::from(k),
        };
        let all = [fr(0), fr(1), fr(2)];
        let blob = encode(20e3, &all);
        assert_eq!(blob.len(), HEADER_BYTES + 3 * FRAME_BYTES);
        let h = header(&blob).unwrap();
        assert_eq!((h.voltage_max_v, h.frames), (20e3, 3));
        assert_eq!(frames(&blob).collect::<Vec<_>>(), all);
        assert_eq!(header(&[]), Err(ProtocolError::Empty));
        assert_eq!(
            header(&blob[..blob.len() - 1]),
            Err(ProtocolError::BadLength {
                got: blob.len() - 1,
                expected: blob.len()
            })
        );
        let mut bad = blob.clone();
        bad[0] = b'X';
        assert_eq!(header(&bad), Err(ProtocolError::BadHeader));
    }

    #[test]
    fn comparison_finds_the_differing_quantity() {
        let host = vec![report(1, 1.0), report(2, 2.0)];
        let same = compare(&host, &host, 1e-12).unwrap();
        assert!(same.quantities.iter().all(|q| q.differing_steps == 0));
        assert!(same.failures.is_empty());
        let mut fw = host.clone();
        fw[1].allocation[0] = f64::from_bits(fw[1].allocation[0].to_bits() + 1);
        let close = compare(&fw, &host, 1e-12).unwrap();
        let vc = &close.quantities[CONTROL_VALUES];
        assert_eq!((vc.name, vc.differing_steps), ("V_c", 1));
        assert!(vc.max_relative > 0.0 && vc.max_relative < 1e-15);
        fw[1].allocation[0] *= 1.0 + 1e-9;
        let far = compare(&fw, &host, 1e-12).unwrap();
        assert_eq!(far.failures.len(), 1);
        assert!(far.failures[0].contains("V_c"), "{:?}", far.failures);
        assert!(compare(&fw[..1], &host, 1e-12).is_err());
    }
}
