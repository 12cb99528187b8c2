//! A run that reaches contact ends there with an outcome, never an error: the chaser
//! starts 3 m from the target's centre (1 m from contact) closing at 5 cm/s, far above
//! the docking speed tolerance and far beyond what the thrusters can brake in 20 s, with
//! the Coulomb force off at contact (the default `final_potentials = "zero"`) and on
//! (`"equal"`: both craft held at one potential, so the force is repulsive and is
//! evaluated up to the spheres' touching, and in the integrator's trial stages past it).
//! Before this test both failed: `"zero"` at t = 0, where the PTSMC, far from its
//! reference, demands 1e10 N and the least-residual QP broke down (now capped,
//! `allocation::problem::Setup::scaled_demand`, `tests/allocation/extreme_demand.rs`);
//! `"equal"` with "the spheres intersect" inside the step that reaches contact.
use cdock_core::scenario::Loaded;
use cdock_core::sim::Outcome;

#[test]
fn a_fast_approach_ends_in_a_collision_at_the_contact_distance() {
    for final_potentials in ["zero", "equal"] {
        let text = format!(
            "[actuator]\nlimit = \"allocated\"\n[allocation]\nfinal_potentials = \"{final_potentials}\"\n\
             [chaser]\noffset_lvlh_m = [0.0, -3.0, 0.0]\nvelocity_lvlh_mps = [0.0, 0.05, 0.0]\n\
             [simulation]\nduration_s = 120.0\nrecord_every = 1\n"
        );
        let r = Loaded::from_text(&text, "t.toml", "t")
            .unwrap()
            .run()
            .unwrap_or_else(|e| panic!("{final_potentials}: {e}"));
        let s = &r.summary;
        assert_eq!(s.outcome, Outcome::Collision, "{final_potentials}: {s:?}");
        // 1 m at 5 cm/s, nearly straight in 20 s of GEO relative motion: contact at 20 s;
        // with both craft at one potential their repulsion slows the last metre a little.
        let window = if final_potentials == "zero" {
            19.9..20.1
        } else {
            20.0..21.0
        };
        assert!(
            window.contains(&s.end_time_s),
            "{final_potentials}: {}",
            s.end_time_s
        );
        // It stops at the contact distance R_t + R_c = 2 m (the event's location), never
        // inside it.
        assert!(s.min_distance_m >= 2.0 - 1e-6, "{}", s.min_distance_m);
        assert!(s.min_distance_m <= 2.0 + 1e-3, "{}", s.min_distance_m);
        assert!(s.final_velocity_error_mps > 0.04);
    }
}
