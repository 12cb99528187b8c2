//! A scenario's onboard configuration (feature `scenario`): the one conversion from a
//! built scenario to a [`cdock_config`] ([`onboard_config`]), shared by the CLI's
//! `cdock export onboard` and the tests' Rust reference, and its text as a C initialiser
//! ([`c_initialiser`]) with every number exact (C99 hexadecimal floating literals).

use std::fmt::Write as _;
use std::string::{String, ToString};

use cdock_core::allocation::AllocatorKind;
use cdock_core::charging::PlasmaPlan;
use cdock_core::control::AnyController;
use cdock_core::scenario::Built;
use cdock_core::sim::Actuation;

use crate::config::{ConfigError, cdock_config};

/// Why a scenario has no onboard configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The scenario's actuation is not allocated.
    #[error(
        "scenario {scenario:?} has no allocated hybrid layout (actuator.limit is not \"allocated\"): the onboard library allocates the force to potentials, gun and thrusters; set [actuator] limit = \"allocated\" with its [actuator.thrusters] and [allocation] tables"
    )]
    NotAllocated {
        /// The scenario's name.
        scenario: String,
    },
    /// The controller is not the PTSMC.
    #[error(
        "scenario {scenario:?}: controller.kind = {kind:?}, but the onboard library runs the PTSMC (controller.kind = \"ptsmc\")"
    )]
    NotPtsmc {
        /// The scenario's name.
        scenario: String,
        /// The scenario's controller kind.
        kind: &'static str,
    },
    /// The allocator is not the active-set allocator.
    #[error(
        "scenario {scenario:?}: allocation.allocator = {kind:?}, but the onboard library runs the active-set allocator (allocation.allocator = \"active_set\")"
    )]
    NotActiveSet {
        /// The scenario's name.
        scenario: String,
        /// The scenario's allocator.
        kind: &'static str,
    },
    /// The plan uses the plasma model's current (`plan = "truth"`).
    #[error(
        "scenario {scenario:?}: environment.plasma.plan = \"truth\", but the onboard library plans with the constant allocation.environment_current_a (plan = \"constant\")"
    )]
    PlasmaPlan {
        /// The scenario's name.
        scenario: String,
    },
    /// The configuration cannot hold the scenario's objects.
    #[error("scenario {scenario:?}: {source}")]
    Config {
        /// The scenario's name.
        scenario: String,
        /// What does not fit.
        source: ConfigError,
    },
}

/// The onboard configuration of the built scenario `built` (named `scenario` in errors):
/// its PTSMC controller (parameters, reference, force limit), its allocated actuation's
/// allocator configuration and potential rules, through [`cdock_config::from_parts`].
///
/// # Errors
/// [`ExportError`] for a scenario the onboard library does not run: actuation not
/// allocated, another controller or allocator, a plasma plan, or what the configuration
/// cannot hold.
pub fn onboard_config(built: &Built, scenario: &str) -> Result<cdock_config, ExportError> {
    let name = || scenario.to_string();
    let Actuation::Allocated(allocated) = &built.config.actuation else {
        return Err(ExportError::NotAllocated { scenario: name() });
    };
    let controller = match &built.controller {
        AnyController::Ptsmc(c) => c,
        other => {
            return Err(ExportError::NotPtsmc {
                scenario: name(),
                kind: other.kind(),
            });
        }
    };
    match allocated.kind {
        AllocatorKind::ActiveSet => {}
        #[allow(unreachable_patterns)]
        other => {
            return Err(ExportError::NotActiveSet {
                scenario: name(),
                kind: allocator_name(other),
            });
        }
    }
    if allocated
        .plasma
        .as_ref()
        .is_some_and(|p| p.environment.plan() == PlasmaPlan::Truth)
    {
        return Err(ExportError::PlasmaPlan { scenario: name() });
    }
    cdock_config::from_parts(controller, &allocated.config, &allocated.potential_rules()).map_err(
        |source| ExportError::Config {
            scenario: name(),
            source,
        },
    )
}

fn allocator_name(kind: AllocatorKind) -> &'static str {
    match kind {
        AllocatorKind::ActiveSet => "active_set",
        AllocatorKind::Simplified => "simplified",
        #[allow(unreachable_patterns)]
        _ => "clarabel",
    }
}

/// `x` as a C99 hexadecimal floating literal that denotes exactly `x`
/// (`20000.0` -> `0x1.388p+14`, `-0.0` -> `-0x0p+0`, subnormals as `0x0.…p-1022`);
/// `INFINITY`, `-INFINITY`, `NAN` (from `<math.h>`) for the others.
#[must_use]
pub fn hex_float(x: f64) -> String {
    if x.is_nan() {
        return "NAN".into();
    }
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x.is_infinite() {
        return std::format!("{sign}INFINITY");
    }
    let bits = x.to_bits();
    let biased = (bits >> 52) & 0x7ff;
    let mantissa = bits & ((1_u64 << 52) - 1);
    if biased == 0 && mantissa == 0 {
        return std::format!("{sign}0x0p+0");
    }
    let (lead, exponent) = if biased == 0 {
        (0, -1022_i64)
    } else {
        (1, i64::try_from(biased).unwrap_or(0) - 1023)
    };
    let digits = std::format!("{mantissa:013x}");
    let digits = digits.trim_end_matches('0');
    if digits.is_empty() {
        std::format!("{sign}0x{lead}p{exponent:+}")
    } else {
        std::format!("{sign}0x{lead}.{digits}p{exponent:+}")
    }
}

/// `v` as a C array initialiser of exact hexadecimal literals (`{0x1p+0, -0x0p+0}`), each
/// element as [`hex_float`] writes it.
#[must_use]
pub fn hex_floats(v: &[f64]) -> String {
    let hex: std::vec::Vec<String> = v.iter().map(|x| hex_float(*x)).collect();
    std::format!("{{{}}}", hex.join(", "))
}

/// Lines of a designated initialiser.
struct Init {
    out: String,
    depth: usize,
}

impl Init {
    fn line(&mut self, text: &str) {
        for _ in 0..self.depth {
            self.out.push_str("    ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn open(&mut self, name: &str) {
        self.line(&std::format!(".{name} = {{"));
        self.depth += 1;
    }

    fn close(&mut self) {
        self.depth -= 1;
        self.line("},");
    }

    fn f64(&mut self, name: &str, x: f64) {
        self.line(&std::format!(".{name} = {}, /* {x:?} */", hex_float(x)));
    }

    fn vec(&mut self, name: &str, v: &[f64]) {
        let dec: std::vec::Vec<String> = v.iter().map(|x| std::format!("{x:?}")).collect();
        self.line(&std::format!(
            ".{name} = {}, /* {{{}}} */",
            hex_floats(v),
            dec.join(", ")
        ));
    }

    fn u32(&mut self, name: &str, n: u32, meaning: &str) {
        if meaning.is_empty() {
            self.line(&std::format!(".{name} = {n}u,"));
        } else {
            self.line(&std::format!(".{name} = {meaning},"));
        }
    }
}

/// The name of the `CDOCK_*` constant with value `n` among `names` (in value order), or
/// the number.
fn named(n: u32, names: &[&str]) -> String {
    usize::try_from(n)
        .ok()
        .and_then(|i| names.get(i))
        .map_or_else(|| std::format!("{n}u"), |s| (*s).to_string())
}

/// `config` as a C translation-unit fragment defining
/// `static const cdock_config CDOCK_CONFIG` (after `#include "cdock_onboard.h"`), every
/// double as an exact hexadecimal literal with its decimal value in a comment, headed by a
/// comment naming the scenario `name` and its source `label`. The thruster slots past
/// `thruster_count` and the `reserved` fields are left to C's zero initialisation.
#[must_use]
pub fn c_initialiser(config: &cdock_config, name: &str, label: &str) -> String {
    let mut w = Init {
        out: String::new(),
        depth: 0,
    };
    let comment = |s: &str| s.replace("*/", "* /");
    let _ = writeln!(
        w.out,
        "/*\n * Onboard configuration of scenario \"{}\" ({}), written by `cdock export onboard`:\n * pass &CDOCK_CONFIG to cdock_init. Every double is exact (a C99 hexadecimal literal; the\n * comment after it gives its decimal value). SI units; see cdock_onboard.h for each field.\n */\n#include \"cdock_onboard.h\"\n",
        comment(name),
        comment(label)
    );
    w.line("static const cdock_config CDOCK_CONFIG = {");
    w.depth += 1;
    fields(&mut w, config);
    w.depth -= 1;
    w.line("};");
    w.out
}

/// The designated initialiser of `config`'s fields (`.ptsmc = {...},` to `.rules = {...},`),
/// one a line, indented by `depth` levels of four spaces, as [`c_initialiser`] writes them
/// inside `CDOCK_CONFIG`'s braces: for a caller that writes several configurations (an
/// array element `[k] = { <these lines> },`).
#[must_use]
pub fn c_fields(config: &cdock_config, depth: usize) -> String {
    let mut w = Init {
        out: String::new(),
        depth,
    };
    fields(&mut w, config);
    w.out
}

/// Writes the designated initialiser of `config`'s fields into `w`.
fn fields(w: &mut Init, config: &cdock_config) {
    let p = &config.ptsmc;
    w.open("ptsmc");
    w.f64("t1_s", p.t1_s);
    w.f64("t2_s", p.t2_s);
    w.f64("m1", p.m1);
    w.f64("q1", p.q1);
    w.f64("m2", p.m2);
    w.f64("q2", p.q2);
    w.f64("length_scale_m", p.length_scale_m);
    w.f64("time_scale_s", p.time_scale_s);
    w.f64("gamma_mps2", p.gamma_mps2);
    w.f64("boundary_layer", p.boundary_layer);
    w.f64("phi_radius", p.phi_radius);
    w.f64("mu_m3_s2", p.mu_m3_s2);
    w.vec("force_limit_n", &p.force_limit_n);
    w.u32("use_force_limit", p.use_force_limit, "");
    w.close();

    let r = &config.reference;
    w.open("reference");
    w.f64("radius_target_m", r.radius_target_m);
    w.f64("radius_chaser_m", r.radius_chaser_m);
    w.f64("margin_m", r.margin_m);
    w.vec("axis_lvlh", &r.axis_lvlh);
    w.vec("glide_start_lvlh_m", &r.glide_start_lvlh_m);
    w.f64("glide_duration_s", r.glide_duration_s);
    let approach = named(r.approach, &["CDOCK_APPROACH_HOLD", "CDOCK_APPROACH_GLIDE"]);
    w.u32("approach", r.approach, &approach);
    w.close();

    w.open("thrusters");
    let count = usize::try_from(config.thruster_count).unwrap_or(usize::MAX);
    for (j, t) in config.thrusters.iter().take(count).enumerate() {
        w.line(&std::format!("[{j}] = {{"));
        w.depth += 1;
        w.vec("direction_body", &t.direction_body);
        w.f64("current_max_a", t.current_max_a);
        w.f64("v_th_v", t.v_th_v);
        w.f64("q_over_m_c_per_kg", t.q_over_m_c_per_kg);
        w.close();
    }
    w.close();
    w.u32("thruster_count", config.thruster_count, "");

    let c = &config.coulomb;
    w.open("coulomb");
    w.f64("radius_target_m", c.radius_target_m);
    w.f64("radius_chaser_m", c.radius_chaser_m);
    w.f64("coulomb_constant_n_m2_c2", c.coulomb_constant_n_m2_c2);
    w.f64("debye_length_m", c.debye_length_m);
    let model = named(
        c.model,
        &[
            "CDOCK_COULOMB_POINT",
            "CDOCK_COULOMB_DEBYE",
            "CDOCK_COULOMB_TWO_SPHERE",
        ],
    );
    w.u32("model", c.model, &model);
    w.close();

    let a = &config.allocator;
    w.open("allocator");
    w.f64("chaser_voltage_max_v", a.chaser_voltage_max_v);
    w.f64("target_voltage_max_v", a.target_voltage_max_v);
    w.f64("gun_beam_energy_ev", a.gun_beam_energy_ev);
    w.f64("gun_current_max_a", a.gun_current_max_a);
    w.f64("gun_weight", a.gun_weight);
    w.f64("search_tolerance_v", a.search_tolerance_v);
    let gun = named(
        a.gun_kind,
        &["CDOCK_GUN_NONE", "CDOCK_GUN_ELECTRON", "CDOCK_GUN_ION"],
    );
    w.u32("gun_kind", a.gun_kind, &gun);
    let objective = named(
        a.objective,
        &[
            "CDOCK_OBJECTIVE_SUM_OF_SQUARES",
            "CDOCK_OBJECTIVE_TOTAL_CURRENT",
        ],
    );
    w.u32("objective", a.objective, &objective);
    w.u32("grid_points", a.grid_points, "");
    w.close();

    let rules = &config.rules;
    w.open("rules");
    w.f64("final_distance_m", rules.final_distance_m);
    w.f64(
        "safe_potential_difference_v",
        rules.safe_potential_difference_v,
    );
    w.f64("environment_current_a", rules.environment_current_a);
    let fp = named(
        rules.final_potentials,
        &[
            "CDOCK_FINAL_POTENTIALS_ZERO",
            "CDOCK_FINAL_POTENTIALS_EQUAL",
        ],
    );
    w.u32("final_potentials", rules.final_potentials, &fp);
    w.close();
}

#[cfg(test)]
mod tests {
    use super::{hex_float, hex_floats};

    /// Against Python's `float.hex()` (trailing zeros trimmed), computed by hand for the
    /// round ones: 20000 = 1.220703125 * 2^14 = 0x1.388p+14.
    #[test]
    fn hex_floats_are_exact() {
        for (x, want) in [
            (20_000.0, "0x1.388p+14"),
            (1.0, "0x1p+0"),
            (-0.5, "-0x1p-1"),
            (0.0, "0x0p+0"),
            (-0.0, "-0x0p+0"),
            (0.1, "0x1.999999999999ap-4"),
            (1e-9, "0x1.12e0be826d695p-30"),
            (3.986_004_418e14, "0x1.6a8665bda54p+48"),
            (f64::MIN_POSITIVE, "0x1p-1022"),
            (f64::from_bits(1), "0x0.0000000000001p-1022"),
            (f64::MAX, "0x1.fffffffffffffp+1023"),
        ] {
            assert_eq!(hex_float(x), want, "{x:e}");
        }
        assert_eq!(hex_float(f64::NAN), "NAN");
        assert_eq!(hex_float(f64::NEG_INFINITY), "-INFINITY");
        assert_eq!(hex_floats(&[20_000.0, -0.0]), "{0x1.388p+14, -0x0p+0}");
    }
}
