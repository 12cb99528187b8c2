//! The recorded inputs and the host's outputs for them.

use cdock_core::control::Controller as _;
use cdock_core::demo::{DEMO_FINAL_DISTANCE_M, demo};
use cdock_core::onboard::allocate_command;
use cdock_core::sim::{Actuation, Allocated, Outcome, Record, SimConfig, simulate};
use nalgebra::Vector3;

use crate::protocol::{Frame, StepReport, allocation_values, control_values};

/// The demo's potential limit, V (the hybrid run).
const VOLTAGE_MAX_V: f64 = 20e3;

/// A host run of the hybrid docking and the windows taken from it.
pub struct Recording {
    /// The run's settings.
    pub config: SimConfig,
    /// Its allocated actuation.
    pub allocated: Allocated,
    /// Every control step's record (`records[k]` at `t = k dt`).
    pub records: Vec<Record>,
    /// Number of control steps.
    pub control_steps: usize,
    /// How it ended.
    pub outcome: Outcome,
    /// When, s.
    pub end_time_s: f64,
    /// First step of each window.
    pub window_starts: [usize; 3],
    /// The frames of all windows, in order.
    pub frames: Vec<Frame>,
    /// The allocator's potential limit, V.
    pub voltage_max_v: f64,
}

fn err<E: std::fmt::Display>(what: &'static str) -> impl Fn(E) -> String {
    move |e| format!("{what}: {e}")
}

/// Runs the hybrid demo with every control step recorded and takes `window` steps from
/// `t = 0`, around the first separation and across the final distance.
pub fn record(window: usize) -> Result<Recording, String> {
    let d = demo()
        .and_then(|d| d.allocated(VOLTAGE_MAX_V))
        .map_err(err("demo"))?;
    let mut config = d.config;
    config.record_every = 1;
    let Actuation::Allocated(allocated) = config.actuation else {
        return Err("the hybrid demo is not allocated".into());
    };
    let mut controller = d.controller(false).map_err(err("controller"))?;
    let result = simulate(&config, &mut controller).map_err(err("simulation"))?;
    let dt = config.control_period_s;
    let control_steps = usize::try_from(result.summary.control_steps).unwrap_or(usize::MAX);
    let records: Vec<Record> = result.records.into_iter().take(control_steps).collect();
    for (k, r) in records.iter().enumerate() {
        if r.t_s != k as f64 * dt || r.actuator.is_none() {
            return Err(format!(
                "record {k} is not the allocated control step at {} s",
                k as f64 * dt
            ));
        }
    }
    let separation_s = config
        .staging
        .and_then(|s| s.schedule.separation_time_s(1).ok())
        .ok_or("the demo has no stage separation")?;
    let separation = (separation_s / dt) as usize;
    let crossing = records
        .iter()
        .position(|r| Vector3::from(r.rho_m).norm() < DEMO_FINAL_DISTANCE_M)
        .ok_or("the run never came within the final distance")?;
    let half = window / 2;
    let window_starts = [0, separation - half, crossing - half];
    if window_starts[2] + window > records.len() || separation < half || crossing < half {
        return Err(format!(
            "windows {window_starts:?} of {window} steps do not fit in {} steps",
            records.len()
        ));
    }
    let mut frames = Vec::new();
    for (w, &start) in window_starts.iter().enumerate() {
        for (k, r) in records.iter().enumerate().skip(start).take(window) {
            frames.push(Frame {
                window: u32::try_from(w).unwrap_or(u32::MAX),
                step: u32::try_from(k).map_err(err("step"))?,
                t_s: r.t_s,
                target: r.target_mee,
                chaser: r.chaser_mee,
                mass_kg: r.mass_kg,
            });
        }
    }
    Ok(Recording {
        config,
        allocated,
        records,
        control_steps,
        outcome: result.summary.outcome,
        end_time_s: result.summary.end_time_s,
        window_starts,
        frames,
        voltage_max_v: VOLTAGE_MAX_V,
    })
}

/// The host's outputs for the frames: the simulation's controller and allocator kind,
/// the allocator built afresh at each window start, then called in order.
pub fn host_outputs(rec: &Recording) -> Result<Vec<StepReport>, String> {
    let d = demo()
        .and_then(|d| d.allocated(rec.voltage_max_v))
        .map_err(err("demo"))?;
    let mut controller = d.controller(false).map_err(err("controller"))?;
    let rules = rec.allocated.potential_rules();
    let mut allocator = None;
    let mut window = None;
    let mut out = Vec::with_capacity(rec.frames.len());
    for f in &rec.frames {
        if window != Some(f.window) {
            allocator = Some(rec.allocated.allocator().map_err(err("allocator"))?);
            window = Some(f.window);
        }
        let alloc = allocator.as_mut().ok_or("no allocator")?;
        let input = f.input().map_err(err("frame"))?;
        let command = controller.step(&input).map_err(err("controller step"))?;
        let allocation = allocate_command(alloc, &rules, rec.config.mu_m3_s2, &input, &command)
            .map_err(err("allocation"))?;
        out.push(StepReport {
            window: f.window,
            step: f.step,
            control_ticks: 0,
            allocation_ticks: 0,
            control: control_values(&command),
            allocation: allocation_values(&allocation),
        });
    }
    Ok(out)
}

/// The simulation's recorded numbers of a control step that the host reference also
/// computes: sigma, xi, the demand (control values 13..16, 7..13, 3..6) and `V_c, V_t,
/// I_g`, the thruster currents, the mass flow (allocation values 0..3, 10.., 7).
fn pairs(r: &Record, s: &StepReport) -> Vec<(f64, f64)> {
    let c = &s.control;
    let a = &s.allocation;
    let zip = |sim: &[f64], replay: Option<&[f64]>| -> Vec<(f64, f64)> {
        sim.iter()
            .copied()
            .zip(replay.unwrap_or(&[]).iter().copied())
            .collect()
    };
    let mut v = zip(&r.demand_rtn_mps2, c.get(3..6));
    v.extend(zip(&r.xi, c.get(7..13)));
    v.extend(zip(&r.sigma, c.get(13..16)));
    if let Some(act) = &r.actuator {
        let head = [
            act.chaser_potential_v,
            act.target_potential_v,
            act.gun_current_a,
        ];
        v.extend(zip(&head, a.get(0..3)));
        let currents: Vec<f64> = act.thruster_currents_a.iter().flatten().copied().collect();
        v.extend(zip(&currents, a.get(10..34)));
        v.extend(zip(&[act.mass_flow_kg_s], a.get(7..8)));
    }
    v
}

/// Checks that window 0, which starts at `t = 0` as the simulation does, reproduces the
/// simulation's numbers bit for bit (the replay is the simulation's own sequence of
/// calls), and returns for each window the largest relative difference from the
/// simulation's numbers (later windows start with a fresh allocator, the simulation's
/// had all the earlier steps).
pub fn against_simulation(rec: &Recording, host: &[StepReport]) -> Result<Vec<f64>, String> {
    let mut worst = vec![0.0_f64; rec.window_starts.len()];
    for s in host {
        let k = s.step as usize;
        let r = rec.records.get(k).ok_or("step outside the run")?;
        for (sim, replay) in pairs(r, s) {
            let rel = crate::compare::relative(sim, replay);
            if let Some(w) = worst.get_mut(s.window as usize) {
                *w = w.max(rel);
            }
            if s.window == 0 && sim.to_bits() != replay.to_bits() {
                return Err(format!(
                    "step {k}: the host replay gives {replay:e}, the simulation {sim:e}: the on-board sequence is not the simulation's"
                ));
            }
        }
    }
    Ok(worst)
}
