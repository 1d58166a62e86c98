/* Steps an FMI 2.0 Co-Simulation unit through its built-in spiral and prints the
 * requested outputs, one line per step, as %.17g (exact round trip).
 *
 *   step_spiral LIBRARY GUID STEPS STEP_SIZE VR...
 *
 * The same source is compiled for Linux (dlopen) and for Windows (LoadLibrary, run
 * under wine by `cargo xtask test`), so that the outputs of each platform's binary
 * can be compared number by number (docs/fmu.md, "Platforms"). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library l, const char *name) { return (void *)GetProcAddress(l, name); }
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library l, const char *name) { return dlsym(l, name); }
#endif

typedef void *Component;
typedef void (*Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*release)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;

typedef Component (*Instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
typedef int (*SetupExperiment)(Component, int, double, double, int, double);
typedef int (*Simple)(Component);
typedef int (*DoStep)(Component, double, double, int);
typedef int (*GetReal)(Component, const unsigned int *, size_t, double *);
typedef void (*FreeInstance)(Component);

static void log_message(void *env, const char *name, int status, const char *category, const char *format, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fputc('\n', stderr);
}

static void *need(Library l, const char *name) {
    void *f = symbol(l, name);
    if (!f) {
        fprintf(stderr, "step_spiral: %s is not exported\n", name);
        exit(2);
    }
    return f;
}

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: step_spiral LIBRARY GUID STEPS STEP_SIZE VR...\n");
        return 2;
    }
    Library library = open_library(argv[1]);
    if (!library) {
        fprintf(stderr, "step_spiral: cannot load %s\n", argv[1]);
        return 2;
    }
    int steps = atoi(argv[3]);
    double h = atof(argv[4]);
    size_t n = (size_t)(argc - 5);
    unsigned int *vr = calloc(n, sizeof *vr);
    double *value = calloc(n, sizeof *value);
    for (size_t i = 0; i < n; i++) vr[i] = (unsigned int)strtoul(argv[5 + i], NULL, 10);

    Callbacks callbacks = {log_message, calloc, free, NULL, NULL};
    Component c = ((Instantiate)need(library, "fmi2Instantiate"))("harness", 1, argv[2], NULL, &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "step_spiral: fmi2Instantiate failed\n");
        return 1;
    }
    DoStep do_step = (DoStep)need(library, "fmi2DoStep");
    GetReal get_real = (GetReal)need(library, "fmi2GetReal");
    if (((SetupExperiment)need(library, "fmi2SetupExperiment"))(c, 0, 0.0, 0.0, 0, 0.0) != 0 ||
        ((Simple)need(library, "fmi2EnterInitializationMode"))(c) != 0 ||
        ((Simple)need(library, "fmi2ExitInitializationMode"))(c) > 1) {
        fprintf(stderr, "step_spiral: initialisation failed\n");
        return 1;
    }
    for (int k = 0; k < steps; k++) {
        int s = do_step(c, k * h, h, 1);
        if (s > 1 || get_real(c, vr, n, value) > 1) {
            fprintf(stderr, "step_spiral: step %d failed (status %d)\n", k, s);
            return 1;
        }
        printf("%.17g", (k + 1) * h);
        for (size_t i = 0; i < n; i++) printf(" %.17g", value[i]);
        printf("\n");
    }
    ((Simple)need(library, "fmi2Terminate"))(c);
    ((FreeInstance)need(library, "fmi2FreeInstance"))(c);
    free(vr);
    free(value);
    return 0;
}
