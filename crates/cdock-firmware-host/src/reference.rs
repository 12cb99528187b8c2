//! The scenario, its onboard configuration, the recorded inputs and the host's outputs for
//! them.

use std::fmt::Write as _;
use std::path::Path;

use cdock_core::control::{AnyController, ControlInput, Controller as _};
use cdock_core::onboard::allocate_command;
use cdock_core::orbit::Mee;
use cdock_core::scenario::Loaded;
use cdock_core::sim::{Actuation, Allocated, Outcome, Record, simulate};
use cdock_onboard::cdock_config;
use cdock_onboard::cdock_output;
use cdock_onboard::export::{c_initialiser, hex_float, hex_floats, onboard_config};
use nalgebra::{Vector3, Vector6};

use crate::protocol::{Frame, Step, output_fields};

/// The scenario the firmware runs, relative to the repository's root (as
/// `cdock export onboard scenarios/hybrid.toml` is run there).
pub const SCENARIO: &str = "scenarios/hybrid.toml";

/// A host run of the scenario, its onboard configuration and the windows taken from it.
pub struct Recording {
    /// The scenario, loaded and built.
    pub loaded: Loaded,
    /// Its allocated actuation.
    pub allocated: Allocated,
    /// Its onboard configuration ([`onboard_config`], what `cdock export onboard` writes).
    pub config: cdock_config,
    /// The configuration as `cdock export onboard` prints it: `config.h`.
    pub config_h: String,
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
    /// The frames of all windows, in order (ECI states from the recorded MEE).
    pub frames: Vec<Frame>,
}

fn err<E: std::fmt::Display>(what: &'static str) -> impl Fn(E) -> String {
    move |e| format!("{what}: {e}")
}

fn mee(v: &[f64; 6]) -> Result<Mee, String> {
    Mee::try_from_vector(&Vector6::from(*v)).map_err(err("recorded MEE"))
}

/// Loads [`SCENARIO`] from `root`, exports its onboard configuration as the CLI does,
/// checks that the configuration is the scenario's own controller, allocator and
/// potential rules, runs it with every control step recorded and takes `window` steps from
/// `t = 0`, around the first separation and across the final distance.
pub fn record(root: &Path, window: usize) -> Result<Recording, String> {
    let path = root.join(SCENARIO);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    // As `cdock export onboard scenarios/hybrid.toml` from the root: that label, the stem
    // as the default name.
    let loaded = Loaded::from_text(&text, SCENARIO, "hybrid").map_err(err(SCENARIO))?;
    let config = onboard_config(&loaded.built, loaded.name()).map_err(err(SCENARIO))?;
    let config_h = c_initialiser(&config, loaded.name(), &loaded.label);
    let Actuation::Allocated(allocated) = loaded.built.config.actuation else {
        return Err(format!("{SCENARIO} is not allocated"));
    };
    let parts = config
        .parts()
        .map_err(|code| format!("{SCENARIO}: the exported configuration is refused: {code:?}"))?;
    let AnyController::Ptsmc(ptsmc) = &loaded.built.controller else {
        return Err(format!("{SCENARIO}: the controller is not the PTSMC"));
    };
    if parts.allocator != allocated.config
        || parts.rules != allocated.potential_rules()
        || parts.controller != *ptsmc
    {
        return Err(format!(
            "{SCENARIO}: the exported configuration is not the scenario's controller, allocator and potential rules"
        ));
    }

    let mut config_sim = loaded.built.config;
    config_sim.record_every = 1;
    let mut controller = loaded.built.controller.clone();
    let result = simulate(&config_sim, &mut controller).map_err(err("simulation"))?;
    let dt = config_sim.control_period_s;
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
    let separation_s = config_sim
        .staging
        .and_then(|s| s.schedule.separation_time_s(1).ok())
        .ok_or("the scenario has no stage separation")?;
    let separation = (separation_s / dt) as usize;
    let crossing = records
        .iter()
        .position(|r| Vector3::from(r.rho_m).norm() < allocated.final_distance_m)
        .ok_or("the run never came within the final distance")?;
    let half = window / 2;
    let window_starts = [0, separation - half, crossing - half];
    if window_starts[2] + window > records.len() || separation < half || crossing < half {
        return Err(format!(
            "windows {window_starts:?} of {window} steps do not fit in {} steps",
            records.len()
        ));
    }
    let mu = config_sim.mu_m3_s2;
    let mut frames = Vec::new();
    for (w, &start) in window_starts.iter().enumerate() {
        for (k, r) in records.iter().enumerate().skip(start).take(window) {
            let target = mee(&r.target_mee)?
                .to_cartesian(mu)
                .map_err(err("target"))?;
            let chaser = mee(&r.chaser_mee)?
                .to_cartesian(mu)
                .map_err(err("chaser"))?;
            frames.push(Frame {
                window: u32::try_from(w).unwrap_or(u32::MAX),
                step: u32::try_from(k).map_err(err("step"))?,
                input: cdock_onboard::cdock_input {
                    t_s: r.t_s,
                    target_r_eci_m: target.r_m.into(),
                    target_v_eci_mps: target.v_mps.into(),
                    chaser_r_eci_m: chaser.r_m.into(),
                    chaser_v_eci_mps: chaser.v_mps.into(),
                    chaser_mass_kg: r.mass_kg,
                },
            });
        }
    }
    Ok(Recording {
        loaded,
        allocated,
        config,
        config_h,
        records,
        control_steps,
        outcome: result.summary.outcome,
        end_time_s: result.summary.end_time_s,
        window_starts,
        frames,
    })
}

/// The frames as the C initialiser `frames.h` of the board's program: `static const
/// cdock_replay_frame CDOCK_FRAMES[]`, every double exact.
pub fn frames_h(rec: &Recording) -> String {
    let mut s = format!(
        "/*\n * {} control instants recorded from a host run of {SCENARIO} (windows starting at\n * steps {:?}), written by cdock-firmware-host: window, control step, cdock_input (t_s,\n * target r and v, chaser r and v in ECI, chaser mass). Every double is exact.\n */\n#include \"replay.h\"\n\nstatic const cdock_replay_frame CDOCK_FRAMES[] = {{\n",
        rec.frames.len(),
        rec.window_starts
    );
    for f in &rec.frames {
        let i = &f.input;
        let _ = writeln!(
            s,
            "    {{{}u, {}u, {{{}, {}, {}, {}, {}, {}}}}},",
            f.window,
            f.step,
            hex_float(i.t_s),
            hex_floats(&i.target_r_eci_m),
            hex_floats(&i.target_v_eci_mps),
            hex_floats(&i.chaser_r_eci_m),
            hex_floats(&i.chaser_v_eci_mps),
            hex_float(i.chaser_mass_kg)
        );
    }
    s.push_str("};\n");
    s
}

/// The host's outputs for the frames, with std math (the simulation's): the scenario's
/// controller and allocator, the allocator built afresh at each window start, then called
/// in order with the simulation's per-step sequence (the controller on the recorded MEE,
/// [`allocate_command`]).
pub fn host_outputs(rec: &Recording) -> Result<Vec<Step>, String> {
    let mut controller = rec.loaded.built.controller.clone();
    let rules = rec.allocated.potential_rules();
    let mu = rec.loaded.built.config.mu_m3_s2;
    let mut allocator = None;
    let mut window = None;
    let mut out = Vec::with_capacity(rec.frames.len());
    for f in &rec.frames {
        if window != Some(f.window) {
            allocator = Some(rec.allocated.allocator().map_err(err("allocator"))?);
            window = Some(f.window);
        }
        let alloc = allocator.as_mut().ok_or("no allocator")?;
        let r = rec
            .records
            .get(f.step as usize)
            .ok_or("step outside the run")?;
        let input = ControlInput {
            t_s: r.t_s,
            target: mee(&r.target_mee)?,
            chaser: mee(&r.chaser_mee)?,
            mass_kg: r.mass_kg,
        };
        let command = controller.step(&input).map_err(err("controller step"))?;
        let allocation =
            allocate_command(alloc, &rules, mu, &input, &command).map_err(err("allocation"))?;
        out.push(Step {
            window: f.window,
            step: f.step,
            status: 0,
            fields: output_fields(&cdock_output::new(&command, &allocation)),
            ticks: 0,
            stack: 0,
        });
    }
    Ok(out)
}

/// The simulation's recorded numbers of a control step that the host reference also
/// computes, by the name of the output field: the demand, xi, sigma, `V_c`, `V_t`, `I_g`,
/// the thruster currents and the mass flow.
fn recorded(r: &Record) -> Vec<(String, f64)> {
    let mut v = Vec::new();
    let mut push = |name: &str, x: &[f64]| {
        for (i, y) in x.iter().enumerate() {
            v.push((format!("{name}[{i}]"), *y));
        }
    };
    push("demand_rtn_mps2", &r.demand_rtn_mps2);
    push("xi", &r.xi);
    push("sigma", &r.sigma);
    if let Some(act) = &r.actuator {
        let pos: Vec<f64> = act.thruster_currents_a.iter().map(|c| c[0]).collect();
        let neg: Vec<f64> = act.thruster_currents_a.iter().map(|c| c[1]).collect();
        push("thruster_positive_a", &pos);
        push("thruster_negative_a", &neg);
        for (name, x) in [
            ("chaser_potential_v", act.chaser_potential_v),
            ("target_potential_v", act.target_potential_v),
            ("gun_current_a", act.gun_current_a),
            ("mass_flow_kg_s", act.mass_flow_kg_s),
        ] {
            v.push((name.to_owned(), x));
        }
    }
    v
}

/// Checks that window 0, which starts at `t = 0` as the simulation does, reproduces the
/// simulation's numbers bit for bit (the replay is the simulation's own sequence of
/// calls), and returns for each window the largest relative difference from the
/// simulation's numbers (later windows start with a fresh allocator, the simulation's
/// had all the earlier steps).
pub fn against_simulation(rec: &Recording, host: &[Step]) -> Result<Vec<f64>, String> {
    let mut worst = vec![0.0_f64; rec.window_starts.len()];
    for s in host {
        let k = s.step as usize;
        let r = rec.records.get(k).ok_or("step outside the run")?;
        let pairs = recorded(r);
        if pairs.len() < 30 {
            return Err(format!("step {k}: the record has no allocation"));
        }
        for (name, sim) in pairs {
            let replay = s
                .fields
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, b)| f64::from_bits(*b))
                .ok_or_else(|| format!("the output has no field {name}"))?;
            let rel = crate::compare::relative(sim, replay);
            if let Some(w) = worst.get_mut(s.window as usize) {
                *w = w.max(rel);
            }
            if s.window == 0 && sim.to_bits() != replay.to_bits() {
                return Err(format!(
                    "step {k} {name}: the host replay gives {replay:e}, the simulation {sim:e}: the on-board sequence is not the simulation's"
                ));
            }
        }
    }
    Ok(worst)
}
