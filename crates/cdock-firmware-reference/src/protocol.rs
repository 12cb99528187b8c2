//! What the runner (`crates/cdock-firmware-host`), the host reference (this crate) and the
//! board's program exchange, in one file compiled into the runner and the reference (the
//! runner includes it with `#[path]`), so that they cannot disagree:
//!
//! - the frames file, the recorded control instants (little-endian; the format of
//!   `crates/cdock-onboard/c/replay_main.c`): `CDRP`, version 1 (u32), the count (u32),
//!   then per frame the window and the control step `k` (u32 each) and 14 f64: `t` (s),
//!   target ECI position (m) and velocity (m/s), chaser ECI position and velocity, chaser
//!   mass (kg); the board gets the same frames as a C initialiser (`frames.h`);
//! - the configuration file: the bytes of a `cdock_config`
//!   ([`cdock_config::as_bytes`]);
//! - the demands file, the allocation sample (little-endian): `CDAL`, version 1 (u32), the
//!   count (u32), then per input its layout and its index in the sample (u32 each), the 8
//!   f64 of its `cdock_demand` (force N, target position m, both chaser RTN; environment
//!   current A; potential-difference limit V) and its two u32 (`use_potential_difference_limit`,
//!   `reserved`); the board gets the same demands as a C initialiser (`demands.h`);
//! - the layouts file: the bytes of the sample's `cdock_config`s, one after the other;
//! - the report lines: `S <window> <step> <status> <name>=<hex> ...` per step, every field
//!   of `cdock_output` by name with the 16 hex digits of its bit pattern (the format of
//!   `cdock_replay_format`, `crates/cdock-onboard/c/replay.c`), `A <layout> <index> <status>
//!   ...` per allocation of the sample (the same fields), `W <layout> <index> <name>=<n> ...`
//!   the search's counters of an allocation (the reference only), `CONFIG <hex>` (the bytes
//!   of the configuration used), and `END frames=N expected=N` last.

use cdock_core::allocation::SearchStats;
use cdock_onboard::{cdock_config, cdock_demand, cdock_input, cdock_output};

/// The first four bytes of a frames file.
pub const MAGIC: [u8; 4] = *b"CDRP";
/// Version of the frames file.
pub const VERSION: u32 = 1;
/// Bytes of the header: magic, version, count.
pub const HEADER_BYTES: usize = 4 + 4 + 4;
/// Bytes of one frame: window and step (u32 each), then 14 f64.
pub const FRAME_BYTES: usize = 4 + 4 + 14 * 8;
/// The first four bytes of a demands file.
pub const DEMANDS_MAGIC: [u8; 4] = *b"CDAL";
/// Bytes of one input of a demands file: layout and index (u32 each), 8 f64, 2 u32.
pub const DEMAND_BYTES: usize = 4 + 4 + 8 * 8 + 4 + 4;

/// One input of the allocation sample: the layout it is allocated with (an index into the
/// layouts file), its index in the sample, and the demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleDemand {
    /// Layout.
    pub layout: u32,
    /// Index in the sample (`cdock_core::demo::allocation_sample`).
    pub index: u32,
    /// What `cdock_allocate` is given.
    pub demand: cdock_demand,
}

/// One control instant: its window (the workspace is initialised afresh at the first
/// frame of each), its control step `k` of the host run, and the step's input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Window.
    pub window: u32,
    /// Control step `k` of the host run (`t = k dt`).
    pub step: u32,
    /// What the step is given (ECI states, time, mass).
    pub input: cdock_input,
}

/// A malformed frames or configuration file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProtocolError {
    /// Wrong magic or version.
    BadHeader,
    /// The length does not match the frame count (or the configuration's size).
    BadLength {
        /// Bytes present.
        got: usize,
        /// Bytes expected.
        expected: usize,
    },
}

impl core::fmt::Display for ProtocolError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::BadHeader => write!(f, "frames: bad magic or version (want CDRP v{VERSION})"),
            Self::BadLength { got, expected } => {
                write!(f, "{got} bytes where {expected} are expected")
            }
        }
    }
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    let mut b = [0_u8; 4];
    if let Some(s) = bytes.get(at..at + 4) {
        b.copy_from_slice(s);
    }
    u32::from_le_bytes(b)
}

fn f64_at(bytes: &[u8], at: usize) -> f64 {
    let mut b = [0_u8; 8];
    if let Some(s) = bytes.get(at..at + 8) {
        b.copy_from_slice(s);
    }
    f64::from_le_bytes(b)
}

/// The 14 numbers of a frame's input, in file order.
fn input_values(i: &cdock_input) -> [f64; 14] {
    let mut v = [0.0; 14];
    let all = [i.t_s]
        .into_iter()
        .chain(i.target_r_eci_m)
        .chain(i.target_v_eci_mps)
        .chain(i.chaser_r_eci_m)
        .chain(i.chaser_v_eci_mps)
        .chain([i.chaser_mass_kg]);
    for (slot, x) in v.iter_mut().zip(all) {
        *slot = x;
    }
    v
}

/// The frames file of `frames`.
#[must_use]
pub fn encode_frames(frames: &[Frame]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + frames.len() * FRAME_BYTES);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(
        &u32::try_from(frames.len())
            .unwrap_or(u32::MAX)
            .to_le_bytes(),
    );
    for f in frames {
        out.extend_from_slice(&f.window.to_le_bytes());
        out.extend_from_slice(&f.step.to_le_bytes());
        for x in input_values(&f.input) {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}

/// The frames of a frames file.
///
/// # Errors
/// [`ProtocolError`] for a bad header or length.
pub fn decode_frames(bytes: &[u8]) -> Result<Vec<Frame>, ProtocolError> {
    if bytes.get(..4) != Some(&MAGIC[..]) || u32_at(bytes, 4) != VERSION {
        return Err(ProtocolError::BadHeader);
    }
    let count = u32_at(bytes, 8) as usize;
    let expected = HEADER_BYTES + count * FRAME_BYTES;
    if bytes.len() != expected {
        return Err(ProtocolError::BadLength {
            got: bytes.len(),
            expected,
        });
    }
    let frames = bytes
        .get(HEADER_BYTES..)
        .unwrap_or(&[])
        .chunks_exact(FRAME_BYTES)
        .map(|c| {
            let f = |i: usize| f64_at(c, 8 + 8 * i);
            let v3 = |i: usize| [f(i), f(i + 1), f(i + 2)];
            Frame {
                window: u32_at(c, 0),
                step: u32_at(c, 4),
                input: cdock_input {
                    t_s: f(0),
                    target_r_eci_m: v3(1),
                    target_v_eci_mps: v3(4),
                    chaser_r_eci_m: v3(7),
                    chaser_v_eci_mps: v3(10),
                    chaser_mass_kg: f(13),
                },
            }
        })
        .collect();
    Ok(frames)
}

/// The demands file of `demands`.
#[must_use]
pub fn encode_demands(demands: &[SampleDemand]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + demands.len() * DEMAND_BYTES);
    out.extend_from_slice(&DEMANDS_MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(
        &u32::try_from(demands.len())
            .unwrap_or(u32::MAX)
            .to_le_bytes(),
    );
    for s in demands {
        let d = &s.demand;
        out.extend_from_slice(&s.layout.to_le_bytes());
        out.extend_from_slice(&s.index.to_le_bytes());
        let values = d
            .force_rtn_n
            .into_iter()
            .chain(d.target_from_chaser_rtn_m)
            .chain([d.environment_current_a, d.max_potential_difference_v]);
        for x in values {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&d.use_potential_difference_limit.to_le_bytes());
        out.extend_from_slice(&d.reserved.to_le_bytes());
    }
    out
}

/// The inputs of a demands file.
///
/// # Errors
/// [`ProtocolError`] for a bad header or length.
pub fn decode_demands(bytes: &[u8]) -> Result<Vec<SampleDemand>, ProtocolError> {
    if bytes.get(..4) != Some(&DEMANDS_MAGIC[..]) || u32_at(bytes, 4) != VERSION {
        return Err(ProtocolError::BadHeader);
    }
    let count = u32_at(bytes, 8) as usize;
    let expected = HEADER_BYTES + count * DEMAND_BYTES;
    if bytes.len() != expected {
        return Err(ProtocolError::BadLength {
            got: bytes.len(),
            expected,
        });
    }
    let demands = bytes
        .get(HEADER_BYTES..)
        .unwrap_or(&[])
        .chunks_exact(DEMAND_BYTES)
        .map(|c| {
            let f = |i: usize| f64_at(c, 8 + 8 * i);
            SampleDemand {
                layout: u32_at(c, 0),
                index: u32_at(c, 4),
                demand: cdock_demand {
                    force_rtn_n: [f(0), f(1), f(2)],
                    target_from_chaser_rtn_m: [f(3), f(4), f(5)],
                    environment_current_a: f(6),
                    max_potential_difference_v: f(7),
                    use_potential_difference_limit: u32_at(c, 72),
                    reserved: u32_at(c, 76),
                },
            }
        })
        .collect();
    Ok(demands)
}

/// The configurations of a layouts file.
///
/// # Errors
/// [`ProtocolError::BadLength`] unless it is a whole number of configurations.
pub fn decode_layouts(bytes: &[u8]) -> Result<Vec<cdock_config>, ProtocolError> {
    let size = size_of::<cdock_config>();
    if bytes.is_empty() || bytes.len() % size != 0 {
        return Err(ProtocolError::BadLength {
            got: bytes.len(),
            expected: size * (bytes.len() / size).max(1),
        });
    }
    bytes
        .chunks_exact(size)
        .map(decode_config)
        .collect::<Result<Vec<_>, _>>()
}

/// The names of the search's counters on a `W` line, in the order of [`work_counters`].
pub const WORK_COUNTERS: [&str; 10] = [
    "evaluations",
    "visits",
    "bounds",
    "brent_iterations",
    "passes",
    "qp_solves",
    "qp_steps",
    "max_qp_steps",
    "hot_tries",
    "capped",
];

/// The counters of `s` in the order of [`WORK_COUNTERS`] (`capped` as 0 or 1).
#[must_use]
pub fn work_counters(s: &SearchStats) -> [u64; 10] {
    [
        s.evaluations,
        s.visits,
        s.bounds,
        s.brent_iterations,
        s.passes,
        s.solver.qp_solves,
        s.solver.qp_steps,
        s.solver.max_qp_steps,
        s.solver.hot_tries,
        u64::from(s.capped),
    ]
}

/// Writes the `W` line of an allocation's search counters.
///
/// # Errors
/// The writer's.
pub fn write_work<W: core::fmt::Write>(
    w: &mut W,
    layout: u32,
    index: u32,
    stats: &SearchStats,
) -> core::fmt::Result {
    write!(w, "W {layout} {index}")?;
    for (name, n) in WORK_COUNTERS.iter().zip(work_counters(stats)) {
        write!(w, " {name}={n}")?;
    }
    writeln!(w)
}

/// Parses a `W` line: layout, index and the counters in the order of [`WORK_COUNTERS`];
/// `None` if it is not one.
#[must_use]
pub fn parse_work(line: &str) -> Option<(u32, u32, [u64; 10])> {
    let mut it = line.strip_prefix("W ")?.split(' ');
    let layout = it.next()?.parse().ok()?;
    let index = it.next()?.parse().ok()?;
    let mut counters = [0_u64; 10];
    for (slot, name) in counters.iter_mut().zip(WORK_COUNTERS) {
        let (key, value) = it.next()?.split_once('=')?;
        if key != name {
            return None;
        }
        *slot = value.parse().ok()?;
    }
    it.next().is_none().then_some((layout, index, counters))
}

/// The configuration of a configuration file ([`cdock_config::from_bytes`]).
///
/// # Errors
/// [`ProtocolError::BadLength`] unless it has the struct's size.
pub fn decode_config(bytes: &[u8]) -> Result<cdock_config, ProtocolError> {
    cdock_config::from_bytes(bytes).ok_or(ProtocolError::BadLength {
        got: bytes.len(),
        expected: size_of::<cdock_config>(),
    })
}

/// `bytes` as lowercase hex, two digits each.
#[must_use]
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Every field of `o` by its name in `struct cdock_output` (arrays as `name[i]`), in the
/// struct's order, with its bits: a double's IEEE 754 pattern, an integer's value (the
/// fields `cdock_replay_format` prints).
#[must_use]
pub fn output_fields(o: &cdock_output) -> Vec<(String, u64)> {
    let mut v = Vec::with_capacity(72);
    let mut doubles = |name: &str, x: &[f64]| {
        // As `cdock_replay_format`: an array (more than one element) as `name[i]`.
        for (i, y) in x.iter().enumerate() {
            let name = if x.len() > 1 {
                format!("{name}[{i}]")
            } else {
                name.to_owned()
            };
            v.push((name, y.to_bits()));
        }
    };
    doubles("accel_rtn_mps2", &o.accel_rtn_mps2);
    doubles("demand_rtn_mps2", &o.demand_rtn_mps2);
    doubles("xi", &o.xi);
    doubles("sigma", &o.sigma);
    doubles("equivalent_rtn_mps2", &o.equivalent_rtn_mps2);
    doubles("switching_rtn_mps2", &o.switching_rtn_mps2);
    doubles("reaching_rtn_mps2", &o.reaching_rtn_mps2);
    doubles("chaser_potential_v", &[o.chaser_potential_v]);
    doubles("target_potential_v", &[o.target_potential_v]);
    doubles("gun_current_a", &[o.gun_current_a]);
    doubles("thruster_positive_a", &o.thruster_positive_a);
    doubles("thruster_negative_a", &o.thruster_negative_a);
    doubles("force_rtn_n", &o.force_rtn_n);
    doubles("coulomb_force_rtn_n", &o.coulomb_force_rtn_n);
    doubles("thrust_force_rtn_n", &o.thrust_force_rtn_n);
    doubles("force_residual_rtn_n", &o.force_residual_rtn_n);
    doubles("charge_balance_residual_a", &[o.charge_balance_residual_a]);
    doubles("mass_flow_kg_s", &[o.mass_flow_kg_s]);
    doubles("objective", &[o.objective]);
    doubles("status_force_residual_n", &[o.status_force_residual_n]);
    doubles("status_charge_residual_a", &[o.status_charge_residual_a]);
    for (name, x) in [
        ("saturated", o.saturated),
        ("allocation_status", o.allocation_status),
        ("thruster_count", o.thruster_count),
        ("reserved", o.reserved),
    ] {
        v.push((name.to_owned(), u64::from(x)));
    }
    v
}

/// One step's report: window, step, status, every output field's bits by name, and on
/// the board the SysTick ticks of `cdock_step` and the stack peak of the step. An
/// allocation of the sample (`A` line) is reported the same way: `window` is its layout,
/// `step` its index in the sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Window.
    pub window: u32,
    /// Control step `k`.
    pub step: u32,
    /// `cdock_status` of `cdock_step` (0: `CDOCK_OK`).
    pub status: i32,
    /// Every field of `cdock_output` by name, with its bits, in the struct's order.
    pub fields: Vec<(String, u64)>,
    /// Counter ticks of `cdock_step` (0 on the host).
    pub ticks: u32,
    /// Stack bytes of the step (0 on the host).
    pub stack: u32,
}

/// Writes the `S` line of a step (the format of `cdock_replay_format`).
///
/// # Errors
/// The writer's.
pub fn write_step<W: core::fmt::Write>(
    w: &mut W,
    window: u32,
    step: u32,
    status: i32,
    output: &cdock_output,
) -> core::fmt::Result {
    write_line(w, 'S', window, step, status, output)
}

/// Writes a report line `<tag> <a> <b> <status> <name>=<hex> ...` (the format of
/// `cdock_replay_format_line`): `S` for a step, `A` for an allocation of the sample.
///
/// # Errors
/// The writer's.
pub fn write_line<W: core::fmt::Write>(
    w: &mut W,
    tag: char,
    a: u32,
    b: u32,
    status: i32,
    output: &cdock_output,
) -> core::fmt::Result {
    write!(w, "{tag} {a} {b} {status}")?;
    for (name, bits) in output_fields(output) {
        write!(w, " {name}={bits:016x}")?;
    }
    writeln!(w)
}

/// Parses an `S` line; `None` if it is not one.
#[must_use]
pub fn parse_step(line: &str) -> Option<Step> {
    parse_line('S', line)
}

/// Parses a report line with tag `tag` (`S` or `A`; [`write_line`]) into a [`Step`]
/// (`window`, `step` its two numbers); `None` if it is not one.
#[must_use]
pub fn parse_line(tag: char, line: &str) -> Option<Step> {
    let mut it = line.strip_prefix(tag)?.strip_prefix(' ')?.split(' ');
    let window = it.next()?.parse().ok()?;
    let step = it.next()?.parse().ok()?;
    let status = it.next()?.parse().ok()?;
    let mut fields = Vec::with_capacity(72);
    for kv in it {
        let (name, hex) = kv.split_once('=')?;
        if hex.len() != 16 {
            return None;
        }
        fields.push((name.to_owned(), u64::from_str_radix(hex, 16).ok()?));
    }
    Some(Step {
        window,
        step,
        status,
        fields,
        ticks: 0,
        stack: 0,
    })
}
