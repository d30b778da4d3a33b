/* The bare loop of bench/chain.py: a chain of N instances of one co-simulation FMU stepped by
 * nothing but the calls a master has to make, so that its time per FMU-step is the time inside
 * the FMU (and the FMU's own call overhead). A master's own share per FMU-step is its figure
 * minus this one.
 *
 * Each step is Jacobi, as the harness's: instance i > 0 is given instance i - 1's output of the
 * step before (one set), every instance steps, and every output another instance reads is got
 * (one get each, all but the last instance's). The last instance's output, which nothing reads
 * between steps, is got once after the last step (inside the timing): what fmpy's container and
 * the harness (since it reads observed-only outputs at the observer's rows) do.
 *
 * Build: gcc -O2 bare.c -o bare -ldl
 * Usage: bare LIBRARY FMI_VERSION TOKEN INPUT_VR OUTPUT_VR N STEPS STEP_SIZE U0 (the first input)
 * Prints: µs per FMU-step and the last instance's last output (the caller checks it). */
#include <dlfcn.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *Instance;
typedef int Status; /* fmi2Status / fmi3Status: 0 is OK, 1 Warning, 2 Discard, 3 Error, ... */

/* FMI 2.0 */
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} Callbacks2;
typedef Instance (*Instantiate2)(const char *, int, const char *, const char *, const Callbacks2 *, int, int);
typedef Status (*Setup2)(Instance, int, double, double, int, double);
typedef Status (*Init2)(Instance);
typedef Status (*DoStep2)(Instance, double, double, int);
typedef Status (*Real2)(Instance, const unsigned *, size_t, double *);

/* FMI 3.0 */
typedef Instance (*Instantiate3)(const char *, const char *, const char *, bool, bool, bool, bool, const uint32_t *, size_t, void *,
                                 void *, void *);
typedef Status (*Enter3)(Instance, bool, double, double, bool, double);
typedef Status (*Init3)(Instance);
typedef Status (*DoStep3)(Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef Status (*Float3)(Instance, const uint32_t *, size_t, double *, size_t);

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "bare: %s not found: %s\n", name, dlerror());
        exit(2);
    }
    return f;
}

#define CHECK(call, what)                                                                     \
    do {                                                                                      \
        Status s_ = (call);                                                                   \
        if (s_ > 1) {                                                                         \
            fprintf(stderr, "bare: %s returned status %d (instance %d, step %ld)\n", what, s_, i, k); \
            return 1;                                                                         \
        }                                                                                     \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 10) {
        fprintf(stderr, "usage: bare LIBRARY FMI_VERSION TOKEN INPUT_VR OUTPUT_VR N STEPS STEP_SIZE U0\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "bare: %s\n", dlerror());
        return 2;
    }
    int version = atoi(argv[2]);
    const char *token = argv[3];
    unsigned in = (unsigned)atoi(argv[4]), out = (unsigned)atoi(argv[5]);
    int n = atoi(argv[6]);
    long steps = atol(argv[7]);
    double h = atof(argv[8]), u0 = atof(argv[9]);
    if (n < 1 || steps < 1 || !(h > 0) || (version != 2 && version != 3)) {
        fprintf(stderr, "bare: bad arguments\n");
        return 2;
    }
    Instance *c = calloc((size_t)n, sizeof *c);
    double *y = calloc((size_t)n, sizeof *y);
    int i = 0;
    long k = -1;
    char name[32];
    struct timespec t0, t1;
    if (version == 2) {
        Callbacks2 callbacks = {NULL, calloc, free, NULL, NULL};
        Instantiate2 instantiate = (Instantiate2)symbol(lib, "fmi2Instantiate");
        Setup2 setup = (Setup2)symbol(lib, "fmi2SetupExperiment");
        Init2 enter = (Init2)symbol(lib, "fmi2EnterInitializationMode"), exit_ = (Init2)symbol(lib, "fmi2ExitInitializationMode");
        DoStep2 step = (DoStep2)symbol(lib, "fmi2DoStep");
        Real2 set = (Real2)symbol(lib, "fmi2SetReal"), get = (Real2)symbol(lib, "fmi2GetReal");
        for (i = 0; i < n; i++) {
            snprintf(name, sizeof name, "g%d", i + 1);
            c[i] = instantiate(name, 1, token, NULL, &callbacks, 0, 0);
            if (!c[i]) {
                fprintf(stderr, "bare: fmi2Instantiate failed\n");
                return 1;
            }
            if (i == 0) CHECK(set(c[i], &in, 1, &u0), "fmi2SetReal");
            CHECK(setup(c[i], 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
            CHECK(enter(c[i]), "fmi2EnterInitializationMode");
            CHECK(exit_(c[i]), "fmi2ExitInitializationMode");
            CHECK(get(c[i], &out, 1, &y[i]), "fmi2GetReal");
        }
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (k = 0; k < steps; k++) {
            double t = (double)k * h;
            for (i = 1; i < n; i++) CHECK(set(c[i], &in, 1, &y[i - 1]), "fmi2SetReal");
            for (i = 0; i < n; i++) CHECK(step(c[i], t, h, 1), "fmi2DoStep");
            for (i = 0; i + 1 < n; i++) CHECK(get(c[i], &out, 1, &y[i]), "fmi2GetReal");
        }
        CHECK(get(c[n - 1], &out, 1, &y[n - 1]), "fmi2GetReal");
        clock_gettime(CLOCK_MONOTONIC, &t1);
    } else {
        Instantiate3 instantiate = (Instantiate3)symbol(lib, "fmi3InstantiateCoSimulation");
        Enter3 enter = (Enter3)symbol(lib, "fmi3EnterInitializationMode");
        Init3 exit_ = (Init3)symbol(lib, "fmi3ExitInitializationMode");
        DoStep3 step = (DoStep3)symbol(lib, "fmi3DoStep");
        Float3 set = (Float3)symbol(lib, "fmi3SetFloat64"), get = (Float3)symbol(lib, "fmi3GetFloat64");
        bool event, terminate, early;
        double last;
        for (i = 0; i < n; i++) {
            snprintf(name, sizeof name, "g%d", i + 1);
            c[i] = instantiate(name, token, NULL, false, false, false, false, NULL, 0, NULL, NULL, NULL);
            if (!c[i]) {
                fprintf(stderr, "bare: fmi3InstantiateCoSimulation failed\n");
                return 1;
            }
            if (i == 0) CHECK(set(c[i], &in, 1, &u0, 1), "fmi3SetFloat64");
            CHECK(enter(c[i], false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode");
            CHECK(exit_(c[i]), "fmi3ExitInitializationMode");
            CHECK(get(c[i], &out, 1, &y[i], 1), "fmi3GetFloat64");
        }
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (k = 0; k < steps; k++) {
            double t = (double)k * h;
            for (i = 1; i < n; i++) CHECK(set(c[i], &in, 1, &y[i - 1], 1), "fmi3SetFloat64");
            for (i = 0; i < n; i++) CHECK(step(c[i], t, h, true, &event, &terminate, &early, &last), "fmi3DoStep");
            for (i = 0; i + 1 < n; i++) CHECK(get(c[i], &out, 1, &y[i], 1), "fmi3GetFloat64");
        }
        CHECK(get(c[n - 1], &out, 1, &y[n - 1], 1), "fmi3GetFloat64");
        clock_gettime(CLOCK_MONOTONIC, &t1);
    }
    double seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    printf("%.6f %.17g\n", seconds * 1e6 / ((double)steps * n), y[n - 1]);
    return 0;
}
