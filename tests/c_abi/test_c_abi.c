/* Embedding test of the cablestab C API (issue 3): compiled with the system C
 * compiler against fmu/include/cablestab.h and linked to the shared library by
 * `cargo xtask test`. Checks the error paths itself and prints one solved pose as
 * "name value" lines, which tests/fmu/test_c_abi.py compares with the CLI. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cablestab.h"

static int failures = 0;

static void check(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "FAILED: %s\n", what);
        failures++;
    }
}

static void print4(const char *name, const double v[4]) {
    for (int i = 0; i < 4; i++) printf("%s%d %.17g\n", name, i + 1, v[i]);
}

int main(int argc, char **argv) {
    int model = argc > 1 && strcmp(argv[1], "straight") == 0 ? CABLESTAB_STRAIGHT : CABLESTAB_CATENARY;

    /* Error paths: a message, never a crash. */
    check(cablestab_robot_new("{\"tension_min\": -1}", model) == NULL, "negative T_min refused");
    check(strstr(cablestab_last_error(), "tension_min") != NULL, "error names tension_min");
    check(cablestab_robot_new("{not json", model) == NULL, "bad JSON refused");
    check(cablestab_robot_new(NULL, 7) == NULL, "unknown model refused");
    check(strstr(cablestab_last_error(), "model") != NULL, "error names the model");

    CablestabRobot *robot = cablestab_robot_new(NULL, model);
    check(robot != NULL, "paper robot created");
    if (robot == NULL) {
        fprintf(stderr, "%s\n", cablestab_last_error());
        return 1;
    }

    /* The paper's spiral at t = 0. */
    const double w = 0.2 * 3.14159265358979323846;
    CablestabPose pose = {{28.5, 20.0, 10.0}, {0.0, 10.0 * w, 0.0}, {-10.0 * w * w, 0.0, -0.2}, {0.0, 0.0, 0.0}};
    CablestabResult result;
    check(cablestab_solve(robot, &pose, &result) == 0, "pose solved");
    check(result.feasible == 1, "pose feasible");

    CablestabPose bad = pose;
    bad.position[0] = NAN;
    CablestabResult ignored;
    check(cablestab_solve(robot, &bad, &ignored) == -1, "NaN position refused");
    check(strstr(cablestab_last_error(), "x") != NULL, "error names x");
    check(cablestab_solve(robot, NULL, &ignored) == -1, "NULL pose refused");

    printf("feasible %d\n", result.feasible);
    print4("T", result.tension);
    print4("TB", result.tension_pulley);
    print4("H", result.horizontal_force);
    print4("L", result.length);
    print4("sag", result.sag);
    printf("omega_s %.17g\nf_v %.17g\nomega_d %.17g\n", result.omega_s, result.velocity_factor, result.omega_d);
    printf("R_Th %.17g\nR_sh %.17g\nR_Tv %.17g\nR_sv %.17g\n", result.r_th, result.r_sh, result.r_tv, result.r_sv);
    printf("residual %.17g\nz_M %.17g\n", result.residual, cablestab_robot_midline_top(robot));
    printf("version %s\n", cablestab_version());

    cablestab_robot_free(robot);
    cablestab_robot_free(NULL);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    return 0;
}
