/*
 * Every refusal of the onboard library from C: each bad configuration field (starting from
 * the exported configuration CDOCK_CONFIG of config.h, one field changed per case), each bad
 * pointer, workspace, input and demand. Prints one line per case,
 * "CASE <label> got=<code> <name> want=<code> <name> ok|FAIL", then the bits of one cold
 * allocation ("ALLOCATION <field>=<hex> ...", the test compares them with cdock-core's) and
 * "DONE cases=N failed=M"; exits 1 if any case failed. A case also fails if a refused step or
 * allocation leaves *output anything but zeros.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config.h"

_Alignas(CDOCK_WORKSPACE_ALIGN) static unsigned char WS[CDOCK_WORKSPACE_SIZE + CDOCK_WORKSPACE_ALIGN];

static int cases = 0, failed = 0;

static void check(const char *label, cdock_status got, cdock_status want) {
    int ok = got == want;
    ++cases;
    if (!ok) {
        ++failed;
    }
    printf("CASE %s got=%d %s want=%d %s %s\n", label, (int)got, cdock_status_name(got), (int)want,
           cdock_status_name(want), ok ? "ok" : "FAIL");
}

/* cdock_init of `c` on the workspace, expecting `want`. */
static void init_case(const char *label, const cdock_config *c, cdock_status want) {
    check(label, cdock_init(c, WS, CDOCK_WORKSPACE_SIZE), want);
}

#define CONFIG_CASE(label, change, want)                                                     \
    do {                                                                                     \
        cdock_config c = CDOCK_CONFIG;                                                       \
        change;                                                                              \
        init_case(label, &c, want);                                                          \
    } while (0)

/* A valid input: the target on a GEO orbit, the chaser 50 m behind it on V-bar. */
static cdock_input valid_input(void) {
    cdock_input in;
    double r = 42164.0e3, v = 3074.6596;
    memset(&in, 0, sizeof in);
    in.t_s = 10.0;
    in.target_r_eci_m[0] = r;
    in.target_v_eci_mps[1] = v;
    in.chaser_r_eci_m[0] = r;
    in.chaser_r_eci_m[1] = -50.0;
    in.chaser_v_eci_mps[1] = v;
    in.chaser_mass_kg = 100.0;
    return in;
}

static int all_zero(const cdock_output *o) {
    static const cdock_output zero;
    return memcmp(o, &zero, sizeof zero) == 0;
}

/* cdock_step of `in` on workspace `ws`, expecting `want`; a refusal must zero *output. */
static void step_case(const char *label, void *ws, const cdock_input *in, cdock_status want) {
    cdock_output out;
    cdock_status got;
    memset(&out, 0xA5, sizeof out);
    got = cdock_step(ws, in, &out);
    if (got != CDOCK_OK && !all_zero(&out)) {
        printf("CASE %s output not zeroed FAIL\n", label);
        ++failed;
    }
    check(label, got, want);
}

#define INPUT_CASE(label, change, want)                                                      \
    do {                                                                                     \
        cdock_input in = valid_input();                                                      \
        change;                                                                              \
        step_case(label, WS, &in, want);                                                     \
    } while (0)

/* A valid demand: 20 uN along -T and 2 uN along +R, the target 50 m ahead on +T. */
static cdock_demand valid_demand(void) {
    cdock_demand d;
    memset(&d, 0, sizeof d);
    d.force_rtn_n[0] = 2e-6;
    d.force_rtn_n[1] = -2e-5;
    d.target_from_chaser_rtn_m[1] = 50.0;
    return d;
}

/* cdock_allocate of `d` on workspace `ws`, expecting `want`; a refusal must zero *output. */
static void allocate_case(const char *label, void *ws, const cdock_demand *d, cdock_status want) {
    cdock_output out;
    cdock_status got;
    memset(&out, 0xA5, sizeof out);
    got = cdock_allocate(ws, d, &out);
    if (got != CDOCK_OK && !all_zero(&out)) {
        printf("CASE %s output not zeroed FAIL\n", label);
        ++failed;
    }
    check(label, got, want);
}

#define DEMAND_CASE(label, change, want)                                                     \
    do {                                                                                     \
        cdock_demand d = valid_demand();                                                     \
        change;                                                                              \
        allocate_case(label, WS, &d, want);                                                  \
    } while (0)

/* A case that holds when `same` is non-zero. */
static void same_case(const char *label, int same) {
    check(label, same ? CDOCK_OK : CDOCK_ERR_ALLOCATION, CDOCK_OK);
}

/* Prints a double's bits. */
static void print_bits(const char *name, double x) {
    unsigned long long u;
    memcpy(&u, &x, sizeof u);
    printf(" %s=%016llx", name, u);
}

int main(void) {
    const double nan = NAN, inf = INFINITY;
    cdock_input good = valid_input();
    cdock_output out;

    /* The exported configuration itself. */
    init_case("exported_config", &CDOCK_CONFIG, CDOCK_OK);

    /* The PTSMC: horizons (predefined times), exponents, scales, gains, mu, force limit. */
    CONFIG_CASE("t1_zero_horizon", c.ptsmc.t1_s = 0.0, CDOCK_ERR_CONFIG_T1);
    CONFIG_CASE("t1_negative", c.ptsmc.t1_s = -1.0, CDOCK_ERR_CONFIG_T1);
    CONFIG_CASE("t1_nan", c.ptsmc.t1_s = nan, CDOCK_ERR_CONFIG_T1);
    CONFIG_CASE("t1_inf", c.ptsmc.t1_s = inf, CDOCK_ERR_CONFIG_T1);
    CONFIG_CASE("t2_zero_horizon", c.ptsmc.t2_s = 0.0, CDOCK_ERR_CONFIG_T2);
    CONFIG_CASE("t2_nan", c.ptsmc.t2_s = nan, CDOCK_ERR_CONFIG_T2);
    CONFIG_CASE("m1_below_1", c.ptsmc.m1 = 0.5, CDOCK_ERR_CONFIG_M1);
    CONFIG_CASE("m1_nan", c.ptsmc.m1 = nan, CDOCK_ERR_CONFIG_M1);
    CONFIG_CASE("q1_zero", c.ptsmc.q1 = 0.0, CDOCK_ERR_CONFIG_Q1);
    CONFIG_CASE("q1_above_1_over_m1", c.ptsmc.q1 = 1.1 / c.ptsmc.m1, CDOCK_ERR_CONFIG_Q1);
    CONFIG_CASE("m2_nan", c.ptsmc.m2 = nan, CDOCK_ERR_CONFIG_M2);
    CONFIG_CASE("q2_negative", c.ptsmc.q2 = -0.1, CDOCK_ERR_CONFIG_Q2);
    CONFIG_CASE("length_scale_zero", c.ptsmc.length_scale_m = 0.0, CDOCK_ERR_CONFIG_LENGTH_SCALE);
    CONFIG_CASE("time_scale_nan", c.ptsmc.time_scale_s = nan, CDOCK_ERR_CONFIG_TIME_SCALE);
    CONFIG_CASE("gamma_negative", c.ptsmc.gamma_mps2 = -1e-8, CDOCK_ERR_CONFIG_GAMMA);
    CONFIG_CASE("boundary_layer_nan", c.ptsmc.boundary_layer = nan, CDOCK_ERR_CONFIG_BOUNDARY_LAYER);
    CONFIG_CASE("phi_radius_negative", c.ptsmc.phi_radius = -1e-4, CDOCK_ERR_CONFIG_PHI_RADIUS);
    CONFIG_CASE("mu_zero", c.ptsmc.mu_m3_s2 = 0.0, CDOCK_ERR_CONFIG_MU);
    CONFIG_CASE("use_force_limit_2", c.ptsmc.use_force_limit = 2, CDOCK_ERR_CONFIG_USE_FORCE_LIMIT);
    CONFIG_CASE("force_limit_negative",
                (c.ptsmc.use_force_limit = 1, c.ptsmc.force_limit_n[0] = 1e-3,
                 c.ptsmc.force_limit_n[1] = -1e-3, c.ptsmc.force_limit_n[2] = 1e-3),
                CDOCK_ERR_CONFIG_FORCE_LIMIT);
    CONFIG_CASE("force_limit_nan",
                (c.ptsmc.use_force_limit = 1, c.ptsmc.force_limit_n[0] = nan,
                 c.ptsmc.force_limit_n[1] = 1e-3, c.ptsmc.force_limit_n[2] = 1e-3),
                CDOCK_ERR_CONFIG_FORCE_LIMIT);
    CONFIG_CASE("force_limit_valid",
                (c.ptsmc.use_force_limit = 1, c.ptsmc.force_limit_n[0] = 1e-3,
                 c.ptsmc.force_limit_n[1] = 1e-3, c.ptsmc.force_limit_n[2] = 1e-3),
                CDOCK_OK);

    /* The reference. */
    CONFIG_CASE("docking_radius_target_zero", c.reference.radius_target_m = 0.0,
                CDOCK_ERR_CONFIG_DOCKING_RADIUS_TARGET);
    CONFIG_CASE("docking_radius_chaser_nan", c.reference.radius_chaser_m = nan,
                CDOCK_ERR_CONFIG_DOCKING_RADIUS_CHASER);
    CONFIG_CASE("docking_margin_negative", c.reference.margin_m = -0.1,
                CDOCK_ERR_CONFIG_DOCKING_MARGIN);
    CONFIG_CASE("docking_axis_not_unit", c.reference.axis_lvlh[1] = -1.1,
                CDOCK_ERR_CONFIG_DOCKING_AXIS);
    CONFIG_CASE("docking_axis_2e-9_long", c.reference.axis_lvlh[1] = -(1.0 + 2e-9),
                CDOCK_ERR_CONFIG_DOCKING_AXIS);
    CONFIG_CASE("docking_axis_5e-10_long_is_within", c.reference.axis_lvlh[1] = -(1.0 + 5e-10),
                CDOCK_OK);
    CONFIG_CASE("docking_axis_zero", c.reference.axis_lvlh[1] = 0.0, CDOCK_ERR_CONFIG_DOCKING_AXIS);
    CONFIG_CASE("docking_axis_nan", c.reference.axis_lvlh[0] = nan, CDOCK_ERR_CONFIG_DOCKING_AXIS);
    CONFIG_CASE("approach_7", c.reference.approach = 7, CDOCK_ERR_CONFIG_APPROACH);
    CONFIG_CASE("glide_start_nan",
                (c.reference.approach = CDOCK_APPROACH_GLIDE, c.reference.glide_start_lvlh_m[2] = nan,
                 c.reference.glide_duration_s = 3600.0),
                CDOCK_ERR_CONFIG_GLIDE_START);
    CONFIG_CASE("glide_duration_zero",
                (c.reference.approach = CDOCK_APPROACH_GLIDE, c.reference.glide_duration_s = 0.0),
                CDOCK_ERR_CONFIG_GLIDE_DURATION);
    CONFIG_CASE("glide_valid",
                (c.reference.approach = CDOCK_APPROACH_GLIDE, c.reference.glide_start_lvlh_m[1] = -50.0,
                 c.reference.glide_duration_s = 3600.0),
                CDOCK_OK);

    /* The thrusters. */
    CONFIG_CASE("zero_emitters", c.thruster_count = 0, CDOCK_ERR_CONFIG_THRUSTER_COUNT);
    CONFIG_CASE("13_emitters", c.thruster_count = CDOCK_MAX_THRUSTERS + 1,
                CDOCK_ERR_CONFIG_THRUSTER_COUNT);
    CONFIG_CASE("thruster_direction_half_length", c.thrusters[3].direction_body[1] = -0.5,
                CDOCK_ERR_CONFIG_THRUSTER_DIRECTION);
    CONFIG_CASE("thruster_direction_zero",
                memset(c.thrusters[0].direction_body, 0, sizeof c.thrusters[0].direction_body),
                CDOCK_ERR_CONFIG_THRUSTER_DIRECTION);
    CONFIG_CASE("thruster_direction_nan", c.thrusters[5].direction_body[2] = nan,
                CDOCK_ERR_CONFIG_THRUSTER_DIRECTION);
    CONFIG_CASE("thruster_current_max_negative", c.thrusters[0].current_max_a = -0.5e-3,
                CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX);
    CONFIG_CASE("thruster_current_max_nan", c.thrusters[1].current_max_a = nan,
                CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX);
    CONFIG_CASE("thruster_current_max_zero", c.thrusters[2].current_max_a = 0.0,
                CDOCK_ERR_CONFIG_THRUSTER_CURRENT_MAX);
    CONFIG_CASE("thruster_v_th_zero", c.thrusters[4].v_th_v = 0.0, CDOCK_ERR_CONFIG_THRUSTER_V_TH);
    CONFIG_CASE("thruster_q_over_m_negative", c.thrusters[5].q_over_m_c_per_kg = -5e5,
                CDOCK_ERR_CONFIG_THRUSTER_Q_OVER_M);
    CONFIG_CASE("unused_thruster_slot_is_not_read", c.thrusters[11].current_max_a = nan, CDOCK_OK);

    /* The Coulomb model. */
    CONFIG_CASE("sphere_radius_target_zero", c.coulomb.radius_target_m = 0.0,
                CDOCK_ERR_CONFIG_SPHERE_RADIUS_TARGET);
    CONFIG_CASE("sphere_radius_chaser_nan", c.coulomb.radius_chaser_m = nan,
                CDOCK_ERR_CONFIG_SPHERE_RADIUS_CHASER);
    CONFIG_CASE("coulomb_constant_negative", c.coulomb.coulomb_constant_n_m2_c2 = -8.99e9,
                CDOCK_ERR_CONFIG_COULOMB_CONSTANT);
    CONFIG_CASE("coulomb_model_3", c.coulomb.model = 3, CDOCK_ERR_CONFIG_COULOMB_MODEL);
    CONFIG_CASE("debye_length_zero",
                (c.coulomb.model = CDOCK_COULOMB_DEBYE, c.coulomb.debye_length_m = 0.0),
                CDOCK_ERR_CONFIG_DEBYE_LENGTH);
    CONFIG_CASE("debye_length_unused_by_point_charges",
                (c.coulomb.model = CDOCK_COULOMB_POINT, c.coulomb.debye_length_m = nan), CDOCK_OK);

    /* The allocator. */
    CONFIG_CASE("chaser_voltage_max_negative", c.allocator.chaser_voltage_max_v = -1.0,
                CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX);
    CONFIG_CASE("chaser_voltage_max_nan", c.allocator.chaser_voltage_max_v = nan,
                CDOCK_ERR_CONFIG_CHASER_VOLTAGE_MAX);
    CONFIG_CASE("target_voltage_max_inf", c.allocator.target_voltage_max_v = inf,
                CDOCK_ERR_CONFIG_TARGET_VOLTAGE_MAX);
    CONFIG_CASE("gun_kind_5", c.allocator.gun_kind = 5, CDOCK_ERR_CONFIG_GUN_KIND);
    CONFIG_CASE("gun_beam_energy_zero",
                (c.allocator.gun_kind = CDOCK_GUN_ELECTRON, c.allocator.gun_beam_energy_ev = 0.0),
                CDOCK_ERR_CONFIG_GUN_BEAM_ENERGY);
    CONFIG_CASE("gun_current_max_nan",
                (c.allocator.gun_kind = CDOCK_GUN_ION, c.allocator.gun_current_max_a = nan),
                CDOCK_ERR_CONFIG_GUN_CURRENT_MAX);
    CONFIG_CASE("gun_numbers_unused_without_gun",
                (c.allocator.gun_kind = CDOCK_GUN_NONE, c.allocator.gun_current_max_a = nan), CDOCK_OK);
    CONFIG_CASE("objective_2", c.allocator.objective = 2, CDOCK_ERR_CONFIG_OBJECTIVE);
    CONFIG_CASE("gun_weight_zero", c.allocator.gun_weight = 0.0, CDOCK_ERR_CONFIG_GUN_WEIGHT);
    CONFIG_CASE("grid_points_2", c.allocator.grid_points = 2, CDOCK_ERR_CONFIG_GRID_POINTS);
    CONFIG_CASE("grid_points_65", c.allocator.grid_points = 65, CDOCK_ERR_CONFIG_GRID_POINTS);
    CONFIG_CASE("search_tolerance_zero", c.allocator.search_tolerance_v = 0.0,
                CDOCK_ERR_CONFIG_SEARCH_TOLERANCE);

    /* The potential rules. */
    CONFIG_CASE("final_distance_negative", c.rules.final_distance_m = -1.0,
                CDOCK_ERR_CONFIG_FINAL_DISTANCE);
    CONFIG_CASE("final_distance_nan", c.rules.final_distance_m = nan, CDOCK_ERR_CONFIG_FINAL_DISTANCE);
    CONFIG_CASE("safe_potential_difference_negative", c.rules.safe_potential_difference_v = -1.0,
                CDOCK_ERR_CONFIG_SAFE_POTENTIAL_DIFFERENCE);
    CONFIG_CASE("final_potentials_2", c.rules.final_potentials = 2, CDOCK_ERR_CONFIG_FINAL_POTENTIALS);
    CONFIG_CASE("environment_current_nan", c.rules.environment_current_a = nan,
                CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT);
    CONFIG_CASE("environment_current_inf", c.rules.environment_current_a = -inf,
                CDOCK_ERR_CONFIG_ENVIRONMENT_CURRENT);

    /* The first bad field in the order of the struct is the one named. */
    CONFIG_CASE("first_bad_field_named",
                (c.rules.final_distance_m = nan, c.ptsmc.t2_s = -1.0, c.thruster_count = 0),
                CDOCK_ERR_CONFIG_T2);

    /* Pointers and the workspace of cdock_init. */
    check("init_null_config", cdock_init(NULL, WS, CDOCK_WORKSPACE_SIZE), CDOCK_ERR_NULL_CONFIG);
    check("init_null_workspace", cdock_init(&CDOCK_CONFIG, NULL, CDOCK_WORKSPACE_SIZE),
          CDOCK_ERR_NULL_WORKSPACE);
    check("init_misaligned_workspace", cdock_init(&CDOCK_CONFIG, WS + 1, CDOCK_WORKSPACE_SIZE),
          CDOCK_ERR_WORKSPACE_MISALIGNED);
    check("init_workspace_one_byte_short", cdock_init(&CDOCK_CONFIG, WS, CDOCK_WORKSPACE_SIZE - 1),
          CDOCK_ERR_WORKSPACE_TOO_SMALL);
    check("init_workspace_size_zero", cdock_init(&CDOCK_CONFIG, WS, 0), CDOCK_ERR_WORKSPACE_TOO_SMALL);

    /* Uninitialised workspaces: zeros, garbage, and one whose last init failed. */
    memset(WS, 0, sizeof WS);
    step_case("step_zeroed_workspace", WS, &good, CDOCK_ERR_WORKSPACE_UNINITIALISED);
    memset(WS, 0xA5, sizeof WS);
    step_case("step_garbage_workspace", WS, &good, CDOCK_ERR_WORKSPACE_UNINITIALISED);
    init_case("init_before_failed_init", &CDOCK_CONFIG, CDOCK_OK);
    step_case("step_after_init", WS, &good, CDOCK_OK);
    CONFIG_CASE("failed_init_t1_nan", c.ptsmc.t1_s = nan, CDOCK_ERR_CONFIG_T1);
    step_case("step_after_failed_init", WS, &good, CDOCK_ERR_WORKSPACE_UNINITIALISED);

    /* Pointers and the workspace of cdock_step. */
    init_case("init_for_steps", &CDOCK_CONFIG, CDOCK_OK);
    check("step_null_workspace", cdock_step(NULL, &good, &out), CDOCK_ERR_NULL_WORKSPACE);
    check("step_null_input", cdock_step(WS, NULL, &out), CDOCK_ERR_NULL_INPUT);
    check("step_null_output", cdock_step(WS, &good, NULL), CDOCK_ERR_NULL_OUTPUT);
    step_case("step_misaligned_workspace", WS + 4, &good, CDOCK_ERR_WORKSPACE_MISALIGNED);

    /* Bad inputs. */
    INPUT_CASE("input_time_nan", in.t_s = nan, CDOCK_ERR_INPUT_TIME);
    INPUT_CASE("input_time_inf", in.t_s = inf, CDOCK_ERR_INPUT_TIME);
    INPUT_CASE("input_target_r_nan", in.target_r_eci_m[1] = nan, CDOCK_ERR_INPUT_TARGET_STATE);
    INPUT_CASE("input_target_v_inf", in.target_v_eci_mps[2] = inf, CDOCK_ERR_INPUT_TARGET_STATE);
    INPUT_CASE("input_target_r_zero", in.target_r_eci_m[0] = 0.0, CDOCK_ERR_INPUT_TARGET_STATE);
    INPUT_CASE("input_chaser_r_nan", in.chaser_r_eci_m[0] = nan, CDOCK_ERR_INPUT_CHASER_STATE);
    INPUT_CASE("input_chaser_v_nan", in.chaser_v_eci_mps[1] = nan, CDOCK_ERR_INPUT_CHASER_STATE);
    INPUT_CASE("input_chaser_r_zero", (in.chaser_r_eci_m[0] = 0.0, in.chaser_r_eci_m[1] = 0.0),
               CDOCK_ERR_INPUT_CHASER_STATE);
    INPUT_CASE("input_mass_zero", in.chaser_mass_kg = 0.0, CDOCK_ERR_INPUT_MASS);
    INPUT_CASE("input_mass_negative", in.chaser_mass_kg = -100.0, CDOCK_ERR_INPUT_MASS);
    INPUT_CASE("input_mass_nan", in.chaser_mass_kg = nan, CDOCK_ERR_INPUT_MASS);
    INPUT_CASE("input_chaser_at_rest_no_rtn_frame", in.chaser_v_eci_mps[1] = 0.0,
               CDOCK_ERR_INPUT_GEOMETRY);
    /* Finite but far outside the controller's scales: a chaser 1 km/s faster than the
     * target makes tau |sigma| about 1e5, and Phi_2's exp(|z|^(m2 q2)) would overflow. */
    INPUT_CASE("input_velocity_error_overflows_phi", in.chaser_v_eci_mps[1] += 1000.0,
               CDOCK_ERR_CONTROL);
    INPUT_CASE("input_spheres_intersect",
               (in.chaser_r_eci_m[0] = in.target_r_eci_m[0], in.chaser_r_eci_m[1] = -1.0),
               CDOCK_ERR_ALLOCATION);
    /* The workspace is still usable after refused steps. */
    step_case("step_after_refusals", WS, &good, CDOCK_OK);

    /* cdock_allocate: pointers and the workspace. */
    {
        cdock_demand d = valid_demand();
        cdock_output a1, a2, s1, s2;
        int k;
        check("allocate_null_workspace", cdock_allocate(NULL, &d, &out), CDOCK_ERR_NULL_WORKSPACE);
        check("allocate_null_demand", cdock_allocate(WS, NULL, &out), CDOCK_ERR_NULL_DEMAND);
        check("allocate_null_output", cdock_allocate(WS, &d, NULL), CDOCK_ERR_NULL_OUTPUT);
        allocate_case("allocate_misaligned_workspace", WS + 4, &d, CDOCK_ERR_WORKSPACE_MISALIGNED);
        memset(WS, 0, sizeof WS);
        allocate_case("allocate_zeroed_workspace", WS, &d, CDOCK_ERR_WORKSPACE_UNINITIALISED);

        /* Bad demands. */
        init_case("init_for_allocations", &CDOCK_CONFIG, CDOCK_OK);
        DEMAND_CASE("demand_force_nan", d.force_rtn_n[2] = nan, CDOCK_ERR_DEMAND_FORCE);
        DEMAND_CASE("demand_force_inf", d.force_rtn_n[0] = -inf, CDOCK_ERR_DEMAND_FORCE);
        DEMAND_CASE("demand_position_nan", d.target_from_chaser_rtn_m[0] = nan,
                    CDOCK_ERR_DEMAND_POSITION);
        DEMAND_CASE("demand_position_inf", d.target_from_chaser_rtn_m[1] = inf,
                    CDOCK_ERR_DEMAND_POSITION);
        DEMAND_CASE("demand_spheres_intersect", d.target_from_chaser_rtn_m[1] = 0.5,
                    CDOCK_ERR_DEMAND_POSITION);
        DEMAND_CASE("demand_environment_current_nan", d.environment_current_a = nan,
                    CDOCK_ERR_DEMAND_ENVIRONMENT_CURRENT);
        DEMAND_CASE("demand_use_limit_2", d.use_potential_difference_limit = 2,
                    CDOCK_ERR_DEMAND_USE_POTENTIAL_DIFFERENCE_LIMIT);
        DEMAND_CASE("demand_limit_negative",
                    (d.use_potential_difference_limit = CDOCK_POTENTIAL_DIFFERENCE_LIMITED,
                     d.max_potential_difference_v = -1.0),
                    CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT);
        DEMAND_CASE("demand_limit_nan",
                    (d.use_potential_difference_limit = CDOCK_POTENTIAL_DIFFERENCE_LIMITED,
                     d.max_potential_difference_v = nan),
                    CDOCK_ERR_DEMAND_POTENTIAL_DIFFERENCE_LIMIT);
        DEMAND_CASE("demand_limit_unused_when_free", d.max_potential_difference_v = nan, CDOCK_OK);
        DEMAND_CASE("demand_limit_zero",
                    (d.use_potential_difference_limit = CDOCK_POTENTIAL_DIFFERENCE_LIMITED,
                     d.max_potential_difference_v = 0.0),
                    CDOCK_OK);
        DEMAND_CASE("demand_first_bad_field_named",
                    (d.environment_current_a = nan, d.force_rtn_n[1] = nan), CDOCK_ERR_DEMAND_FORCE);

        /* Cold whatever came before, and the next step as after cdock_init: an allocation
         * right after cdock_init equals one after two steps, and a step after an allocation
         * of (nearly) its own demand equals the first step after cdock_init, bit for bit
         * (that both are cold searches is checked by src/state.rs's unit test). */
        init_case("init_for_cold_checks", &CDOCK_CONFIG, CDOCK_OK);
        check("allocate_after_init", cdock_allocate(WS, &d, &a1), CDOCK_OK);
        init_case("init_again", &CDOCK_CONFIG, CDOCK_OK);
        check("first_step", cdock_step(WS, &good, &s1), CDOCK_OK);
        check("second_step", cdock_step(WS, &good, &s2), CDOCK_OK);
        check("allocate_after_steps", cdock_allocate(WS, &d, &a2), CDOCK_OK);
        same_case("allocation_is_cold_after_steps", memcmp(&a1, &a2, sizeof a1) == 0);
        {
            /* The first step's demand: its force (mass x command) and, to a few parts per
             * million, the target's position in the chaser's RTN frame (50 m ahead). */
            cdock_demand own = valid_demand();
            for (k = 0; k < 3; ++k) {
                own.force_rtn_n[k] = good.chaser_mass_kg * s1.accel_rtn_mps2[k];
            }
            own.target_from_chaser_rtn_m[0] = -50.0 * 50.0 / good.target_r_eci_m[0];
            check("allocate_own_demand", cdock_allocate(WS, &own, &a2), CDOCK_OK);
        }
        check("step_after_allocation", cdock_step(WS, &good, &s2), CDOCK_OK);
        same_case("step_after_allocation_is_cold", memcmp(&s1, &s2, sizeof s1) == 0);
        same_case("allocation_controller_fields_zero",
                  a1.accel_rtn_mps2[0] == 0.0 && a1.demand_rtn_mps2[1] == 0.0 &&
                      a1.sigma[2] == 0.0 && a1.xi[5] == 0.0 && a1.saturated == 0u);

        /* The allocation's bits, for the test's comparison with cdock-core. */
        printf("ALLOCATION");
        print_bits("chaser_potential_v", a1.chaser_potential_v);
        print_bits("target_potential_v", a1.target_potential_v);
        print_bits("gun_current_a", a1.gun_current_a);
        for (k = 0; k < 6; ++k) {
            char name[32];
            snprintf(name, sizeof name, "thruster_positive_a[%d]", k);
            print_bits(name, a1.thruster_positive_a[k]);
            snprintf(name, sizeof name, "thruster_negative_a[%d]", k);
            print_bits(name, a1.thruster_negative_a[k]);
        }
        for (k = 0; k < 3; ++k) {
            char name[32];
            snprintf(name, sizeof name, "force_rtn_n[%d]", k);
            print_bits(name, a1.force_rtn_n[k]);
        }
        print_bits("objective", a1.objective);
        printf(" allocation_status=%u thruster_count=%u\n", a1.allocation_status, a1.thruster_count);
    }

    /* Names. */
    check("name_of_ok", strcmp(cdock_status_name(CDOCK_OK), "CDOCK_OK") == 0 ? CDOCK_OK : -1, CDOCK_OK);
    check("name_of_unknown",
          strcmp(cdock_status_name(9999), "CDOCK_UNKNOWN_STATUS") == 0 ? CDOCK_OK : -1, CDOCK_OK);

    printf("DONE cases=%d failed=%d\n", cases, failed);
    return failed == 0 ? 0 : 1;
}
