/* Native benchmark harness (issue 3, "Speed"): loads the FMU's shared library the way
 * an importer does (dlopen + dlsym of the FMI 2.0 functions) and times single
 * Co-Simulation steps with catenary cables along the paper's spiral.
 *
 *   gcc -std=c99 -O2 -o target/c_abi/bench_step tests/c_abi/bench_step.c -ldl -lm
 *   target/c_abi/bench_step target/release/libcablestab_fmu.so "$(unzip -p target/fmu/CableRobot.fmu \
 *       modelDescription.xml | grep -o 'guid="[^"]*"' | cut -d'"' -f2)" [steps]
 *
 * Prints the median and the 10th/90th percentiles of (a) fmi2DoStep alone with the
 * built-in spiral and (b) fmi2SetReal of the 12 inputs + fmi2DoStep + fmi2GetReal of
 * all outputs, with the spiral given as inputs. 1 ms steps; the unit is reset every
 * 10 s of simulated time (not timed). Built by `cargo xtask test` so that it stays
 * compilable; run by hand. */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *Component;
typedef int (*Status0)(Component);
typedef struct {
    void *logger, *allocate, *free, *step_finished, *env;
} Callbacks;

static void *symbol(void *library, const char *name) {
    void *f = dlsym(library, name);
    if (!f) {
        fprintf(stderr, "missing %s\n", name);
        exit(2);
    }
    return f;
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report(const char *label, double *times, int n) {
    qsort(times, n, sizeof *times, compare);
    printf("%-48s median %.2f us  (p10 %.2f, p90 %.2f, n = %d)\n", label, 1e6 * times[n / 2], 1e6 * times[n / 10],
           1e6 * times[9 * n / 10], n);
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s libcablestab_fmu.so GUID [steps]\n", argv[0]);
        return 2;
    }
    int steps = argc > 3 ? atoi(argv[3]) : 20000;
    void *library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int) =
        (Component(*)(const char *, int, const char *, const char *, const Callbacks *, int, int))symbol(library, "fmi2Instantiate");
    int (*setup)(Component, int, double, double, int, double) =
        (int (*)(Component, int, double, double, int, double))symbol(library, "fmi2SetupExperiment");
    Status0 enter = (Status0)symbol(library, "fmi2EnterInitializationMode");
    Status0 exit_init = (Status0)symbol(library, "fmi2ExitInitializationMode");
    Status0 reset = (Status0)symbol(library, "fmi2Reset");
    int (*set_integer)(Component, const unsigned *, size_t, const int *) =
        (int (*)(Component, const unsigned *, size_t, const int *))symbol(library, "fmi2SetInteger");
    int (*set_real)(Component, const unsigned *, size_t, const double *) =
        (int (*)(Component, const unsigned *, size_t, const double *))symbol(library, "fmi2SetReal");
    int (*get_real)(Component, const unsigned *, size_t, double *) =
        (int (*)(Component, const unsigned *, size_t, double *))symbol(library, "fmi2GetReal");
    int (*do_step)(Component, double, double, int) = (int (*)(Component, double, double, int))symbol(library, "fmi2DoStep");
    void (*free_instance)(Component) = (void (*)(Component))symbol(library, "fmi2FreeInstance");

    /* Value references of modelDescription.xml: trajectory_source 27, inputs 35..46,
     * cable_stiffness 47, omega_min 48, speed_limit_outputs 49, outputs 50..104 (the 49
     * columns of the pose record, pose_x/y/z, then the speed limit's three, 0 while
     * speed_limit_outputs is false). */
    const unsigned source_vr = 27;
    unsigned inputs[12], outputs[55];
    for (int i = 0; i < 12; i++) inputs[i] = 35 + i;
    for (int i = 0; i < 55; i++) outputs[i] = 50 + i;
    double values[55];
    double *times = malloc(sizeof(double) * steps);
    const double h = 1e-3, w = 0.2 * 3.14159265358979323846;
    Callbacks callbacks = {0};

    for (int with_inputs = 0; with_inputs <= 1; with_inputs++) {
        Component c = instantiate("bench", 1, argv[2], "", &callbacks, 0, 0);
        if (!c) {
            fprintf(stderr, "fmi2Instantiate failed (wrong GUID?)\n");
            return 1;
        }
        int source = with_inputs ? 0 : 1;
        double t = 0.0;
        for (int k = 0; k < steps; k++) {
            if (k == 0 || t >= 10.0 - h) {
                if (k > 0) reset(c);
                setup(c, 0, 0.0, 0.0, 0, 0.0);
                enter(c);
                set_integer(c, &source_vr, 1, &source);
                exit_init(c);
                t = 0.0;
            }
            double u[12] = {10 * cos(w * t) + 18.5, 10 * sin(w * t) + 20, 10 - 0.1 * t * t,
                            -10 * w * sin(w * t), 10 * w * cos(w * t), -0.2 * t,
                            -10 * w * w * cos(w * t), -10 * w * w * sin(w * t), -0.2,
                            0, 0, 0};
            double start = now();
            int status = 0;
            if (with_inputs) status |= set_real(c, inputs, 12, u);
            status |= do_step(c, t, h, 1);
            if (with_inputs) status |= get_real(c, outputs, 37, values);
            times[k] = now() - start;
            if (status != 0) {
                fprintf(stderr, "step %d failed\n", k);
                return 1;
            }
            t += h;
        }
        report(with_inputs ? "fmi2SetReal(12) + fmi2DoStep + fmi2GetReal(37)" : "fmi2DoStep (built-in spiral)", times, steps);
        free_instance(c);
    }
    free(times);
    return 0;
}
