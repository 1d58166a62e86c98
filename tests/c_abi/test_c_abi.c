/* Embedding test of the cablestab C API: compiled with the system C compiler against
 * fmu/include/cablestab.h and linked to the shared library by `cargo xtask test`.
 * Usage: test_c_abi [straight|catenary] [robot JSON] [speed-limit]. Checks the error paths itself,
 * then reads poses from stdin (12 numbers a line:
 * x y z vx vy vz ax ay az fex fey fez) and prints the pose record of each as CSV: a
 * header of the record's column names, then `status,values...,reason` per pose, which
 * tests/fmu/test_doors.py compares with `cablestab batch`; with `speed-limit` the columns
 * speed_limit, speed_limit_binding, speed_limit_cable follow the record, along each pose's
 * own path (cablestab_path_of_pose; zeros for a pose at rest), as `batch --speed-limit`. */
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

static void speed_limit_error_paths(const CablestabRobot *robot) {
    CablestabPath path = {{40, 30, 10}, {0, 0, 0}, 0, {0, 0, 0}, {0, 0, 0}};
    CablestabSpeedLimit limit;
    check(cablestab_speed_limit(robot, &path, &limit) == -1, "zero direction refused");
    check(strstr(cablestab_last_error(), "direction") != NULL, "error names the direction");
    check(limit.speed == 0.0 && limit.binding == 0, "refused limit has zeros");
    path.direction[0] = NAN;
    check(cablestab_speed_limit(robot, &path, &limit) == -1, "NaN direction refused");
    path.direction[0] = 1.0;
    path.curvature[1] = INFINITY;
    check(cablestab_speed_limit(robot, &path, &limit) == -1, "infinite curvature refused");
    check(strstr(cablestab_last_error(), "curvature") != NULL, "error names the curvature");
    path.curvature[1] = 0.0;
    check(cablestab_speed_limit(robot, &path, NULL) == -1, "NULL limit refused");
    check(cablestab_speed_limit(robot, &path, &limit) == 0, "a straight pass solved");
    check(limit.speed > 0.0 && limit.admissible_at_rest == 1, "the paper's robot moves at (40, 30, 10)");
    CablestabPose rest = {{40, 30, 10}, {0}, {0}, {0}};
    check(cablestab_path_of_pose(&rest, &path) == -1, "a pose at rest has no path");
    check(strstr(cablestab_last_error(), "velocity") != NULL, "error names the velocity");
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
    speed_limit_error_paths(robot);
    int speed_limit = argc > 3 && strcmp(argv[3], "speed-limit") == 0;

    printf("status");
    for (size_t i = 0; i < CABLESTAB_RECORD_COLUMNS; i++) printf(",%s", cablestab_column_name(i));
    if (speed_limit) printf(",speed_limit,speed_limit_binding,speed_limit_cable");
    printf(",reason\n");
    CablestabPose pose;
    double *p = pose.position, *v = pose.velocity, *a = pose.acceleration, *f = pose.external_force;
    while (scanf("%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &p[0], &p[1], &p[2], &v[0], &v[1], &v[2], &a[0],
                 &a[1], &a[2], &f[0], &f[1], &f[2]) == 12) {
        int status = cablestab_solve(robot, &pose, &record);
        printf("%d", status);
        for (size_t i = 0; i < CABLESTAB_RECORD_COLUMNS; i++) printf(",%.17g", record.values[i]);
        if (speed_limit) {
            CablestabPath path;
            CablestabSpeedLimit limit = {0, 0, 0, 0};
            if (cablestab_path_of_pose(&pose, &path) == 0) cablestab_speed_limit(robot, &path, &limit);
            printf(",%.17g,%d,%d", limit.speed, limit.binding, limit.cable);
        }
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
