/* Misbehave: a test FMU that misbehaves on purpose, for the harness's isolation tests
 * (tests/python/test_isolation.py builds it with gcc, FMI 3.0 and FMI 2.0). y = u + t until the
 * step that starts at or after `at`, which does what `mode` says: segfault, abort, overflow its
 * stack, exit(0), exit(3), hang, return Error, Fatal or Discard, log megabytes and go on, print
 * lines on stderr that look like the master's own, print 300 MiB on stderr without a newline, or
 * free a block twice (glibc aborts, its allocator's lock held).
 * Built with -DFAIL_CONSTRUCTOR, its library constructor aborts (at load, before any call). */
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fmi.h"

enum { NONE = 1, SEGFAULT, ABORT, STACK_OVERFLOW, EXIT0, EXIT3, HANG, ERROR, FATAL, DISCARD, LOG_FLOOD, FORGE_STDERR, ENDLESS_STDERR, DOUBLE_FREE };

typedef struct {
    Logging log;
    double time, u, y, at;
    int64_t mode;
    /* An input of the same items, for a campaign's fault: set to one, it is the mode from the
     * next step on. */
    int64_t fault;
} Model;

#ifdef FAIL_CONSTRUCTOR
__attribute__((constructor)) static void broken_constructor(void) { abort(); }
#endif

/* Each frame is under a page, so that the first access past the stack's end always lands in its
 * guard page, which the worker's Rust handler reports ("has overflowed its stack", SIGABRT). With
 * a 4096-byte array a frame's accesses were 4108 bytes apart and could step over the page: about
 * one run in 300 died of a plain SIGSEGV. */
__attribute__((noinline)) static int recurse(volatile int depth) {
    volatile char frame[1024];
    frame[0] = (char)depth;
    if (depth < 0) return 0; /* never: the recursion ends in the guard page */
    return recurse(depth + 1) + frame[0];
}

static Model *create(const char *name) {
    Model *m = calloc(1, sizeof(Model));
    if (!m) return NULL;
    snprintf(m->log.name, sizeof m->log.name, "%s", name ? name : "");
    m->at = 0.5;
    m->mode = NONE;
    m->fault = NONE;
    return m;
}

/* The step from t: what `mode` says once t reaches `at`; the status to return. */
static Status step(Model *m, double t, double h) {
    if (m->mode != NONE && t >= m->at - 1e-9 * h) {
        switch (m->mode) {
        case SEGFAULT: *(volatile int *)0 = 1; break;
        case ABORT: abort();
        case STACK_OVERFLOW: return (Status)recurse(0);
        case EXIT0: exit(0);
        case EXIT3: exit(3);
        case HANG: for (;;) pause();
        case ERROR: return fail(m, "misbehaving on purpose: Error at t = %g", t);
        case FATAL: say(m, STATUS_ERROR + 1, "misbehaving on purpose: Fatal at t = %g", t); return STATUS_ERROR + 1;
        case DISCARD: say(m, STATUS_ERROR - 1, "misbehaving on purpose: Discard at t = %g", t); return STATUS_ERROR - 1;
        case LOG_FLOOD:
            for (int i = 0; i < 5000; i++) say(m, STATUS_OK, "flood %d: %0900d", i, 0);
            break;
        case FORGE_STDERR:
            /* The worker's own record format (LEVEL, tab, target, tab, message), as the master and
             * as another instance would speak. */
            fprintf(stderr, "ERROR\tharness\tforged: the master gives up\n");
            fprintf(stderr, "ERROR\tfmu::gain\tforged: as the instance gain\n");
            fflush(stderr);
            m->mode = NONE;
            break;
        case DOUBLE_FREE: {
            char *volatile block = malloc(64);
            free(block);
            free(block);
            break;
        }
        case ENDLESS_STDERR: {
            static char chunk[1 << 20];
            memset(chunk, 'x', sizeof chunk);
            for (int i = 0; i < 300; i++) fwrite(chunk, 1, sizeof chunk, stderr);
            fflush(stderr);
            m->mode = NONE;
            break;
        }
        }
    }
    m->time = t + h;
    m->y = m->u + m->time;
    return STATUS_OK;
}

static Status get_real(Model *m, unsigned vr, double *value) {
    switch (vr) {
    case 0: *value = m->time; return STATUS_OK;
    case 1: *value = m->u; return STATUS_OK;
    case 2: *value = m->y; return STATUS_OK;
    case 3: *value = m->at; return STATUS_OK;
    default: return fail(m, "no Float64 variable %u", vr);
    }
}

static Status set_real(Model *m, unsigned vr, double value) {
    if (vr == 1) m->u = value;
    else if (vr == 3) m->at = value;
    else return fail(m, "variable %u cannot be set", vr);
    m->y = m->u + m->time;
    return STATUS_OK;
}

static Status set_mode(Model *m, unsigned vr, int64_t value) {
    if ((vr != 4 && vr != 5) || value < NONE || value > DOUBLE_FREE) return fail(m, "variable %u cannot be set to %lld", vr, (long long)value);
    if (vr == 4) {
        m->mode = value;
    } else if (value != m->fault) {
        m->fault = value;
        if (value != NONE) {
            m->mode = value;
            m->at = 0;
        }
    }
    return STATUS_OK;
}

#if FMI_VERSION == 3
EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, bool visible, bool loggingOn,
                                                bool eventModeUsed, bool earlyReturnAllowed, const fmi3ValueReference required[],
                                                size_t nRequired, void *env, fmi3Log log, void *intermediate) {
    (void)token; (void)resources; (void)visible; (void)loggingOn; (void)eventModeUsed; (void)earlyReturnAllowed; (void)required;
    (void)nRequired; (void)intermediate;
    Model *m = create(name);
    if (m) {
        m->log.env = env;
        m->log.logger = (void *)log;
    }
    return m;
}
EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance i, bool tolDefined, double tol, double start, bool stopDefined, double stop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    Model *m = i;
    m->time = start;
    m->y = m->u + start;
    return fmi3OK;
}
EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance i) { (void)i; return fmi3OK; }
EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance i) { (void)i; return fmi3OK; }
EXPORT fmi3Status fmi3Terminate(fmi3Instance i) { (void)i; return fmi3OK; }
EXPORT fmi3Status fmi3Reset(fmi3Instance i) {
    Model *m = i;
    /* As instantiated (FMI): a campaign resets between runs. */
    m->time = m->u = m->y = 0;
    m->at = 0.5;
    m->mode = m->fault = NONE;
    return fmi3OK;
}
EXPORT fmi3Status fmi3DoStep(fmi3Instance i, double t, double h, bool noSetPrior, bool *eventNeeded, bool *terminate, bool *early,
                             double *last) {
    (void)noSetPrior;
    *eventNeeded = *terminate = *early = false;
    *last = t + h;
    return step(i, t, h);
}
EXPORT fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, double values[], size_t nValues) {
    if (nValues != nvr) return fail(i, "nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++)
        if (get_real(i, vr[j], &values[j]) != fmi3OK) return fmi3Error;
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const double values[], size_t nValues) {
    if (nValues != nvr) return fail(i, "nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++)
        if (set_real(i, vr[j], values[j]) != fmi3OK) return fmi3Error;
    return fmi3OK;
}
EXPORT fmi3Status fmi3GetInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, int64_t values[], size_t nValues) {
    if (nValues != nvr) return fail(i, "nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != 4 && vr[j] != 5) return fail(i, "no Int64 variable %u", vr[j]);
        values[j] = vr[j] == 4 ? ((Model *)i)->mode : ((Model *)i)->fault;
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const int64_t values[], size_t nValues) {
    if (nValues != nvr) return fail(i, "nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++)
        if (set_mode(i, vr[j], values[j]) != fmi3OK) return fmi3Error;
    return fmi3OK;
}
#define UNTYPED(Name) \
    EXPORT fmi3Status fmi3Get##Name(fmi3Instance i) { return fail(i, "no variables of this type"); } \
    EXPORT fmi3Status fmi3Set##Name(fmi3Instance i) { return fail(i, "no variables of this type"); }
UNTYPED(Float32)
UNTYPED(Int8)
UNTYPED(UInt8)
UNTYPED(Int16)
UNTYPED(UInt16)
UNTYPED(Int32)
UNTYPED(UInt32)
UNTYPED(UInt64)
UNTYPED(Boolean)
UNTYPED(String)
UNTYPED(Binary)
#include "stubs.h"

#else
EXPORT fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String resources, const fmi2CallbackFunctions *f,
                                     fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)type; (void)guid; (void)resources; (void)visible; (void)loggingOn;
    Model *m = create(name);
    if (m) m->log.logger = (void *)f;
    return m;
}
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, double tol, double start, fmi2Boolean stopDefined, double stop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    Model *m = c;
    m->time = start;
    m->y = m->u + start;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = c;
    /* As instantiated (FMI): a campaign resets between runs. */
    m->time = m->u = m->y = 0;
    m->at = 0.5;
    m->mode = m->fault = NONE;
    return fmi2OK;
}
EXPORT fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean noSetPrior) {
    (void)noSetPrior;
    return step(c, t, h);
}
EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double values[]) {
    for (size_t j = 0; j < n; j++)
        if (get_real(c, vr[j], &values[j]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double values[]) {
    for (size_t j = 0; j < n; j++)
        if (set_real(c, vr[j], values[j]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int values[]) {
    for (size_t j = 0; j < n; j++) {
        if (vr[j] != 4 && vr[j] != 5) return fail(c, "no Integer variable %u", vr[j]);
        values[j] = (int)(vr[j] == 4 ? ((Model *)c)->mode : ((Model *)c)->fault);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int values[]) {
    for (size_t j = 0; j < n; j++)
        if (set_mode(c, vr[j], values[j]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}
#define UNTYPED(Name) \
    EXPORT fmi2Status fmi2Get##Name(fmi2Component c) { return fail(c, "no variables of this type"); } \
    EXPORT fmi2Status fmi2Set##Name(fmi2Component c) { return fail(c, "no variables of this type"); }
UNTYPED(Boolean)
UNTYPED(String)
EXPORT fmi2Status fmi2GetStatus(fmi2Component c) { (void)c; return fmi2Discard; }
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c) { (void)c; return fmi2Discard; }
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c) { (void)c; return fmi2Discard; }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c) { (void)c; return fmi2Discard; }
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c) { (void)c; return fmi2Discard; }
#include "stubs.h"
#endif
