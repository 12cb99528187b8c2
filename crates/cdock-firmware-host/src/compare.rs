//! The boards' outputs against the host's, field by field.

use crate::protocol::Step;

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

/// The `q` quantile of `x` by nearest rank (`q` in `(0, 1]`): the smallest value with at
/// least a fraction `q` of the values at or below it (for 1000 values and `q = 0.99`, the
/// 990th smallest); NaN if empty.
#[must_use]
pub fn quantile(x: &[f64], q: f64) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = (q * v.len() as f64).ceil() as usize;
    v.get(rank.max(1) - 1).copied().unwrap_or(f64::NAN)
}

/// Largest of `x`, NaN if empty.
#[must_use]
pub fn max(x: &[f64]) -> f64 {
    x.iter().copied().reduce(f64::max).unwrap_or(f64::NAN)
}

/// The integer fields of `cdock_output` (their bits are a value, not a double).
const INTEGER_FIELDS: [&str; 4] = [
    "saturated",
    "allocation_status",
    "thruster_count",
    "reserved",
];

/// One field's agreement over all steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// Its name in `cdock_output` (`name[i]` for an array element).
    pub name: String,
    /// Largest relative difference (integers: 1 where they differ).
    pub max_relative: f64,
    /// Steps where the bits differ.
    pub differing_steps: usize,
}

/// All fields' agreement.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Steps compared.
    pub steps: usize,
    /// One entry per field.
    pub quantities: Vec<Quantity>,
    /// The first values whose bits differ, in words (empty when all are bit-identical).
    pub differences: Vec<String>,
}

impl Comparison {
    /// Whether every field of every step has the same bits.
    #[must_use]
    pub fn bit_identical(&self) -> bool {
        self.quantities.iter().all(|q| q.differing_steps == 0)
    }

    /// The largest relative difference of any field.
    #[must_use]
    pub fn worst(&self) -> f64 {
        self.quantities
            .iter()
            .map(|q| q.max_relative)
            .fold(0.0, f64::max)
    }

    /// Prints the summary: bit-identical, or every field that differs and, with
    /// `details`, the first differing values.
    pub fn print(&self, who: &str, details: bool) {
        if self.bit_identical() {
            println!(
                "{who}: all {} fields of all {} steps bit-identical",
                self.quantities.len(),
                self.steps
            );
            return;
        }
        let differing: Vec<&Quantity> = self
            .quantities
            .iter()
            .filter(|q| q.differing_steps > 0)
            .collect();
        println!(
            "{who}: {} of {} fields differ in some bits; largest relative difference {:.3e}:",
            differing.len(),
            self.quantities.len(),
            self.worst()
        );
        for q in differing {
            println!(
                "  {:<26} max relative {:.3e}, {} of {} steps not bit-identical",
                q.name, q.max_relative, q.differing_steps, self.steps
            );
        }
        if details {
            for d in &self.differences {
                println!("  DIFFERS: {d}");
            }
        }
    }
}

/// Compares `got` with `want` step by step and field by field; an error if the steps,
/// their statuses or the fields' names do not match.
pub fn compare(got: &[Step], want: &[Step]) -> Result<Comparison, String> {
    if got.len() != want.len() {
        return Err(format!(
            "{} steps reported where the reference has {}",
            got.len(),
            want.len()
        ));
    }
    let mut quantities: Vec<Quantity> = want
        .first()
        .map(|s| {
            s.fields
                .iter()
                .map(|(name, _)| Quantity {
                    name: name.clone(),
                    max_relative: 0.0,
                    differing_steps: 0,
                })
                .collect()
        })
        .unwrap_or_default();
    let mut differences = Vec::new();
    for (g, w) in got.iter().zip(want) {
        if (g.window, g.step) != (w.window, w.step) {
            return Err(format!(
                "window {} step {} reported where the reference has window {} step {}",
                g.window, g.step, w.window, w.step
            ));
        }
        if g.status != w.status {
            return Err(format!(
                "window {} step {}: status {} where the reference has {}",
                g.window, g.step, g.status, w.status
            ));
        }
        let names = |s: &Step| s.fields.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        if names(g) != names(w) || w.fields.len() != quantities.len() {
            return Err(format!(
                "window {} step {}: the fields reported are not the reference's (got {:?}, want {:?})",
                g.window,
                g.step,
                names(g),
                names(w)
            ));
        }
        for (((name, a), (_, b)), q) in g.fields.iter().zip(&w.fields).zip(quantities.iter_mut()) {
            if a == b {
                continue;
            }
            let integer = INTEGER_FIELDS.contains(&name.as_str());
            let rel = if integer {
                1.0
            } else {
                relative(f64::from_bits(*a), f64::from_bits(*b))
            };
            q.max_relative = q.max_relative.max(rel);
            q.differing_steps += 1;
            if differences.len() < 20 {
                differences.push(if integer {
                    format!(
                        "window {} step {} {name}: {a}, reference {b}",
                        g.window, g.step
                    )
                } else {
                    format!(
                        "window {} step {} {name}: {:e}, reference {:e}, relative {rel:.3e}",
                        g.window,
                        g.step,
                        f64::from_bits(*a),
                        f64::from_bits(*b)
                    )
                });
            }
        }
    }
    Ok(Comparison {
        steps: got.len(),
        quantities,
        differences,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{
        FRAME_BYTES, Frame, HEADER_BYTES, ProtocolError, decode_frames, encode_frames,
        output_fields, parse_step, write_step,
    };
    use cdock_onboard::{cdock_input, cdock_output};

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
        // Nearest rank, by hand: of 1..=1000 the 990th smallest is 990; of 1..=10, p99 is
        // the largest and p50 the 5th.
        let thousand: Vec<f64> = (1..=1000).rev().map(f64::from).collect();
        assert_eq!(quantile(&thousand, 0.99), 990.0);
        let ten: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(quantile(&ten, 0.99), 10.0);
        assert_eq!(quantile(&ten, 0.5), 5.0);
        assert!(quantile(&[], 0.99).is_nan());
    }

    /// An output with a distinct value in every field.
    fn output(x: f64) -> cdock_output {
        let mut o = cdock_output {
            chaser_potential_v: -1500.0 * x,
            target_potential_v: 0.25,
            gun_current_a: 1e-6,
            saturated: 1,
            allocation_status: 2,
            thruster_count: 6,
            ..cdock_output::default()
        };
        o.xi[5] = x / 3.0;
        o.thruster_negative_a[11] = -0.0;
        o.force_residual_rtn_n[2] = f64::MIN_POSITIVE / 3.0;
        o
    }

    fn step(k: u32, x: f64) -> Step {
        Step {
            window: 1,
            step: k,
            status: 0,
            fields: output_fields(&output(x)),
            ticks: 0,
            stack: 0,
        }
    }

    /// The fields are `cdock_output`'s 72, named as the C program names them (arrays as
    /// `name[i]`, counted by hand from the header), and a written line parses back to the
    /// same bits.
    #[test]
    fn step_lines_round_trip() {
        let o = output(1.0);
        let fields = output_fields(&o);
        assert_eq!(fields.len(), 10 * 3 + 6 + 3 + 2 * 12 + 5 + 4);
        assert_eq!(fields[0].0, "accel_rtn_mps2[0]");
        assert_eq!(fields[11].0, "xi[5]");
        assert_eq!(fields[11].1, (1.0_f64 / 3.0).to_bits());
        assert_eq!(
            fields[24],
            ("chaser_potential_v".to_owned(), (-1500.0_f64).to_bits())
        );
        assert_eq!(fields[50].0, "thruster_negative_a[11]");
        assert_eq!(fields[50].1, (-0.0_f64).to_bits());
        assert_eq!(fields[70], ("thruster_count".to_owned(), 6));
        let mut line = String::new();
        write_step(&mut line, 2, 9, 0, &o).unwrap();
        assert!(line.starts_with("S 2 9 0 accel_rtn_mps2[0]=0000000000000000 "));
        assert!(line.contains(" allocation_status=0000000000000002 "));
        let back = parse_step(line.trim_end()).unwrap();
        assert_eq!((back.window, back.step, back.status), (2, 9, 0));
        assert_eq!(back.fields, fields);
        assert!(parse_step("STACK region=1").is_none());
        assert!(parse_step("S 1 2 0 x=zz").is_none());
        assert!(parse_step("S 1 2 0 x=00").is_none());
    }

    #[test]
    fn frames_file_round_trip() {
        let fr = |k: u32| Frame {
            window: k / 2,
            step: 100 + k,
            input: cdock_input {
                t_s: f64::from(k),
                target_r_eci_m: [4.2e7, 1e-4, -2e-4],
                target_v_eci_mps: [3e-4, -4e-4, 1.5 + f64::from(k)],
                chaser_r_eci_m: [4.2e7 + 1.0, 1e-4, -2e-4],
                chaser_v_eci_mps: [3e-4, -4e-4, 1.5],
                chaser_mass_kg: 150.0 - f64::from(k),
            },
        };
        let all = [fr(0), fr(1), fr(2)];
        let blob = encode_frames(&all);
        assert_eq!(blob.len(), HEADER_BYTES + 3 * FRAME_BYTES);
        assert_eq!(&blob[..4], b"CDRP");
        assert_eq!(decode_frames(&blob).unwrap(), all);
        assert_eq!(
            decode_frames(&blob[..blob.len() - 1]),
            Err(ProtocolError::BadLength {
                got: blob.len() - 1,
                expected: blob.len()
            })
        );
        let mut bad = blob.clone();
        bad[0] = b'X';
        assert_eq!(decode_frames(&bad), Err(ProtocolError::BadHeader));
    }

    #[test]
    fn comparison_finds_the_differing_field() {
        let host = vec![step(1, 1.0), step(2, 2.0)];
        let same = compare(&host, &host).unwrap();
        assert!(same.bit_identical());
        assert!(same.differences.is_empty());
        let mut fw = host.clone();
        let vc = fw[1]
            .fields
            .iter_mut()
            .find(|(n, _)| n == "chaser_potential_v")
            .unwrap();
        vc.1 += 1;
        let close = compare(&fw, &host).unwrap();
        assert!(!close.bit_identical());
        let q = close
            .quantities
            .iter()
            .find(|q| q.differing_steps > 0)
            .unwrap();
        assert_eq!(
            (q.name.as_str(), q.differing_steps),
            ("chaser_potential_v", 1)
        );
        assert!(q.max_relative > 0.0 && q.max_relative < 1e-15);
        assert_eq!(close.differences.len(), 1);
        assert!(close.differences[0].contains("chaser_potential_v"));
        assert!(compare(&fw[..1], &host).is_err());
        let mut status = host.clone();
        status[0].status = 30;
        assert!(compare(&status, &host).is_err());
        let mut renamed = host.clone();
        renamed[1].fields[0].0 = "other".into();
        assert!(compare(&renamed, &host).is_err());
    }
}
