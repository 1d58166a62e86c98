/* Embedding test of the cablestab C API: compiled with the system C compiler against
 * fmu/include/cablestab.h and linked to the shared library by `cargo xtask test`.
 * Usage: test_c_abi [straight|catenary] [robot JSON]. Checks the error paths itself,
 * then reads poses from stdin (12 numbers a line:
 * x y z vx vy vz ax ay az fex fey fez) and prints the pose record of each as CSV: a
 * header of the record's column names, then `status,values...,reason` per pose, which
 * tests/fmu/test_doors.py compares with `cablestab batch`. */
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

static void error_paths(int model) {
    check(cablestab_robot_new("{\"tension_min\": -1}", model) == NULL, "negative T_min refused");
    check(strstr(cablestab_last_error(), "tension_min") != NULL, "error names tension_min");
    check(cablestab_robot_new("{\"cable_stiffness\": -1}", model) == NULL, "negative EA refused");
    check(strstr(cablestab_last_error(), "cable_stiffness") != NULL, "error names cable_stiffness");
    check(cablestab_robot_new("{not json", model) == NULL, "bad JSON refused");
    check(cablestab_robot_new(NULL, 7) == NULL, "unknown model refused");
    check(strstr(cablestab_last_error(), "model") != NULL, "error names the model");
    check(cablestab_column_index("T1") >= 0, "T1 is a column");
    check(cablestab_column_index("no such column") == -1, "unknown column is -1");
    check(cablestab_column_name(CABLESTAB_RECORD_COLUMNS) == NULL, "no name past the end");
}

int main(int argc, char **argv) {
    int model = argc > 1 && strcmp(argv[1], "straight") == 0 ? CABLESTAB_STRAIGHT : CABLESTAB_CATENARY;
    error_paths(model);
    CablestabRobot *robot = cablestab_robot_new(argc > 2 ? argv[2] : NULL, model);
    check(robot != NULL, "paper robot created");
    if (robot == NULL) {
        fprintf(stderr, "%s\n", cablestab_last_error());
        return 1;
    }
    CablestabRecord record;
    CablestabPose bad = {{NAN, 20.0, 10.0}, {0}, {0}, {0}};
    check(cablestab_solve(robot, &bad, &record) == -1, "NaN position refused");
    check(strstr(cablestab_last_error(), "x") != NULL, "error names x");
    check(record.values[cablestab_column_index("feasible")] == 0.0, "refused pose has zeros");
    check(cablestab_solve(robot, NULL, &record) == -1, "NULL pose refused");

    printf("status");
    for (size_t i = 0; i < CABLESTAB_RECORD_COLUMNS; i++) printf(",%s", cablestab_column_name(i));
    printf(",reason\n");
    CablestabPose pose;
    double *p = pose.position, *v = pose.velocity, *a = pose.acceleration, *f = pose.external_force;
    while (scanf("%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &p[0], &p[1], &p[2], &v[0], &v[1], &v[2], &a[0],
                 &a[1], &a[2], &f[0], &f[1], &f[2]) == 12) {
        int status = cablestab_solve(robot, &pose, &record);
        printf("%d", status);
        for (size_t i = 0; i < CABLESTAB_RECORD_COLUMNS; i++) printf(",%.17g", record.values[i]);
        printf(",\"%s\"\n", record.reason);
    }
    printf("# z_M %.17g version %s\n", cablestab_robot_midline_top(robot), cablestab_version());
    cablestab_robot_free(robot);
    cablestab_robot_free(NULL);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    return 0;
}
