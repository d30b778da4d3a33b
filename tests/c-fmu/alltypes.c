/* AllTypes: a test FMU shaped like the Reference FMUs' Feedthrough, written for the harness's
 * cross-tool tests (tests/python/test_all_types.py builds it with gcc). One input and one output
 * of every type the FMI version has, a Float64 array input and output sized by a structural
 * parameter (FMI 3.0), a parameter that makes it ask to end the simulation at a time
 * (terminate_at) and one that makes its Float64 output NaN from a time on (nan_at).
 *
 * Build: gcc -shared -fPIC -DFMI_VERSION=3 (or 2) alltypes.c -o AllTypes.so
 *
 * Each output is its input changed by the step count k (so every value moves, and the 64-bit
 * integers move past what a double holds), read at any time (direct feedthrough):
 *   Float64 = in + t        Float32 = in + (float)t     IntN / UIntN = in + k (Int16: 2 in + k)
 *   UInt64 = in - k         Boolean = in xor (k odd)    String = in + " " + k
 *   Binary = in bytes + byte k                          Enumeration = (in - 1 + k) mod 3 + 1
 *   y[i] = (i + 1) u[i] + t
 */
#include <math.h>
#include <stdlib.h>

#include "fmi.h"

#define N 3 /* the structural parameter n's only value */

typedef struct {
    Logging log;
    double time, terminate_at, nan_at;
    long k;
    bool terminate;
    float f32_in, f32_out;
    double f64_in, f64_out;
    int8_t i8_in, i8_out;
    uint8_t u8_in, u8_out;
    int16_t i16_in, i16_out;
    uint16_t u16_in, u16_out;
    int32_t i32_in, i32_out;
    uint32_t u32_in, u32_out;
    int64_t i64_in, i64_out;
    uint64_t u64_in, u64_out;
    bool b_in, b_out;
    char s_in[256], s_out[300];
    uint8_t bin_in[64], bin_out[65];
    size_t bin_in_n, bin_out_n;
    int64_t e_in, e_out;
    double u[N], y[N];
} Model;

static void reset(Model *m) {
    m->time = 0;
    m->k = 0;
    m->terminate = false;
    m->terminate_at = 1e9;
    m->nan_at = 1e9;
    m->f32_in = 1.5f;
    m->f64_in = 0.25;
    m->i8_in = -3;
    m->u8_in = 250;
    m->i16_in = -300;
    m->u16_in = 65000;
    m->i32_in = -7;
    m->u32_in = 4000000000u;
    m->i64_in = 9007199254740993LL;      /* 2^53 + 1: a double rounds it */
    m->u64_in = 18446744073709551615ULL; /* the UInt64 maximum */
    m->b_in = true;
    strcpy(m->s_in, "a,\"b\"");
    m->bin_in[0] = 0x0a;
    m->bin_in[1] = 0xff;
    m->bin_in_n = 2;
    m->e_in = 2;
    for (int i = 0; i < N; i++) m->u[i] = i + 1;
}

static void calculate(Model *m) {
    long k = m->k;
    m->f64_out = m->time >= m->nan_at ? NAN : m->f64_in + m->time;
    m->f32_out = m->f32_in + (float)m->time;
    m->i8_out = (int8_t)(m->i8_in + k);
    m->u8_out = (uint8_t)(m->u8_in + k);
    m->i16_out = (int16_t)(2 * m->i16_in + k);
    m->u16_out = (uint16_t)(m->u16_in + k);
    m->i32_out = m->i32_in + (int32_t)k;
    m->u32_out = m->u32_in + (uint32_t)k;
    m->i64_out = m->i64_in + k;
    m->u64_out = m->u64_in - (uint64_t)k;
    m->b_out = m->b_in ^ (k & 1);
    snprintf(m->s_out, sizeof m->s_out, "%s %ld", m->s_in, k);
    memcpy(m->bin_out, m->bin_in, m->bin_in_n);
    m->bin_out[m->bin_in_n] = (uint8_t)k;
    m->bin_out_n = m->bin_in_n + 1;
    m->e_out = ((m->e_in - 1 + k) % 3 + 3) % 3 + 1;
    for (int i = 0; i < N; i++) m->y[i] = (i + 1) * m->u[i] + m->time;
}

static void step(Model *m, double t, double h) {
    m->time = t + h;
    m->k += 1;
    if (m->time >= m->terminate_at - 1e-9 * h) m->terminate = true;
    calculate(m);
}

static Model *create(const char *name) {
    Model *m = calloc(1, sizeof(Model));
    if (!m) return NULL;
    snprintf(m->log.name, sizeof m->log.name, "%s", name ? name : "");
    reset(m);
    calculate(m);
    return m;
}

static int set_text(Model *m, const char *text) {
    if (!text || strlen(text) >= sizeof m->s_in) return 0;
    strcpy(m->s_in, text);
    return 1;
}

__attribute__((unused)) static int set_bytes(Model *m, const uint8_t *bytes, size_t n) {
    if (n >= sizeof m->bin_in || (n > 0 && !bytes)) return 0;
    memcpy(m->bin_in, bytes, n);
    m->bin_in_n = n;
    return 1;
}

#if FMI_VERSION == 3
/* ---------------------------------------------------------------- FMI 3.0 */
EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, bool visible, bool loggingOn,
                                                bool eventModeUsed, bool earlyReturnAllowed, const fmi3ValueReference required[],
                                                size_t nRequired, void *env, fmi3Log log, void *intermediate) {
    (void)resources; (void)visible; (void)loggingOn; (void)eventModeUsed; (void)earlyReturnAllowed; (void)required; (void)nRequired;
    (void)intermediate;
    if (!token || strcmp(token, "{8c4e810f-3df3-4a00-8276-176fa3c9f003}") != 0) {
        if (log) log(env, fmi3Error, "logStatusError", "wrong instantiation token");
        return NULL;
    }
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
    calculate(m);
    return fmi3OK;
}
EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance i) {
    calculate(i);
    return fmi3OK;
}
EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance i) { (void)i; return fmi3OK; }
EXPORT fmi3Status fmi3Terminate(fmi3Instance i) { (void)i; return fmi3OK; }
EXPORT fmi3Status fmi3Reset(fmi3Instance i) {
    reset(i);
    calculate(i);
    return fmi3OK;
}
EXPORT fmi3Status fmi3DoStep(fmi3Instance i, double t, double h, bool noSetPrior, bool *eventNeeded, bool *terminate, bool *early,
                             double *last) {
    (void)noSetPrior;
    Model *m = i;
    if (!(h > 0)) return fail(m, "communication step %g is not positive", h);
    step(m, t, h);
    *eventNeeded = false;
    *terminate = m->terminate;
    *early = false;
    *last = m->time;
    return fmi3OK;
}

/* Getters and setters of the scalar types: the input (settable) and the output. */
#define SCALAR(T, Name, in, out, vr_in, vr_out)                                                                          \
    EXPORT fmi3Status fmi3Get##Name(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, T values[], size_t nValues) { \
        Model *m = i;                                                                                                    \
        calculate(m);                                                                                                    \
        if (nValues != nvr) return fail(m, "fmi3Get" #Name ": nValues %zu for %zu scalars", nValues, nvr);               \
        for (size_t j = 0; j < nvr; j++) {                                                                               \
            if (vr[j] == vr_in) values[j] = m->in;                                                                       \
            else if (vr[j] == vr_out) values[j] = m->out;                                                                \
            else return fail(m, "fmi3Get" #Name ": no variable %u of this type", vr[j]);                                 \
        }                                                                                                                \
        return fmi3OK;                                                                                                   \
    }                                                                                                                    \
    EXPORT fmi3Status fmi3Set##Name(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const T values[], size_t nValues) { \
        Model *m = i;                                                                                                    \
        if (nValues != nvr) return fail(m, "fmi3Set" #Name ": nValues %zu for %zu scalars", nValues, nvr);               \
        for (size_t j = 0; j < nvr; j++) {                                                                               \
            if (vr[j] == vr_in) m->in = values[j];                                                                       \
            else return fail(m, "fmi3Set" #Name ": variable %u cannot be set", vr[j]);                                   \
        }                                                                                                                \
        return fmi3OK;                                                                                                   \
    }

SCALAR(float, Float32, f32_in, f32_out, 1, 2)
SCALAR(int8_t, Int8, i8_in, i8_out, 5, 6)
SCALAR(uint8_t, UInt8, u8_in, u8_out, 7, 8)
SCALAR(int16_t, Int16, i16_in, i16_out, 9, 10)
SCALAR(uint16_t, UInt16, u16_in, u16_out, 11, 12)
SCALAR(int32_t, Int32, i32_in, i32_out, 13, 14)
SCALAR(uint32_t, UInt32, u32_in, u32_out, 15, 16)
SCALAR(bool, Boolean, b_in, b_out, 21, 22)

/* Int64 also carries the enumerations (27, 28); UInt64 the structural parameter n (29). */
EXPORT fmi3Status fmi3GetInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, int64_t values[], size_t nValues) {
    Model *m = i;
    calculate(m);
    if (nValues != nvr) return fail(m, "fmi3GetInt64: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        switch (vr[j]) {
        case 17: values[j] = m->i64_in; break;
        case 18: values[j] = m->i64_out; break;
        case 27: values[j] = m->e_in; break;
        case 28: values[j] = m->e_out; break;
        default: return fail(m, "fmi3GetInt64: no variable %u of this type", vr[j]);
        }
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const int64_t values[], size_t nValues) {
    Model *m = i;
    if (nValues != nvr) return fail(m, "fmi3SetInt64: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == 17) m->i64_in = values[j];
        else if (vr[j] == 27 && values[j] >= 1 && values[j] <= 3) m->e_in = values[j];
        else return fail(m, "fmi3SetInt64: variable %u cannot be set to %lld", vr[j], (long long)values[j]);
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3GetUInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, uint64_t values[], size_t nValues) {
    Model *m = i;
    calculate(m);
    if (nValues != nvr) return fail(m, "fmi3GetUInt64: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        switch (vr[j]) {
        case 19: values[j] = m->u64_in; break;
        case 20: values[j] = m->u64_out; break;
        case 29: values[j] = N; break;
        default: return fail(m, "fmi3GetUInt64: no variable %u of this type", vr[j]);
        }
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetUInt64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const uint64_t values[], size_t nValues) {
    Model *m = i;
    if (nValues != nvr) return fail(m, "fmi3SetUInt64: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == 19) m->u64_in = values[j];
        else if (vr[j] == 29 && values[j] == N) continue;
        else return fail(m, "fmi3SetUInt64: variable %u cannot be set", vr[j]);
    }
    return fmi3OK;
}

/* Float64: time, the scalar pair, the arrays u and y (N values each), the two parameters. */
EXPORT fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, double values[], size_t nValues) {
    Model *m = i;
    calculate(m);
    size_t at = 0;
    for (size_t j = 0; j < nvr; j++) {
        size_t need = (vr[j] == 30 || vr[j] == 31) ? N : 1;
        if (at + need > nValues) return fail(m, "fmi3GetFloat64: expected nValues >= %zu but was %zu", at + need, nValues);
        switch (vr[j]) {
        case 0: values[at] = m->time; break;
        case 3: values[at] = m->f64_in; break;
        case 4: values[at] = m->f64_out; break;
        case 30: memcpy(values + at, m->u, sizeof m->u); break;
        case 31: memcpy(values + at, m->y, sizeof m->y); break;
        case 32: values[at] = m->terminate_at; break;
        case 33: values[at] = m->nan_at; break;
        default: return fail(m, "fmi3GetFloat64: no variable %u of this type", vr[j]);
        }
        at += need;
    }
    if (at != nValues) return fail(m, "fmi3GetFloat64: %zu values for nValues %zu", at, nValues);
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const double values[], size_t nValues) {
    Model *m = i;
    size_t at = 0;
    for (size_t j = 0; j < nvr; j++) {
        size_t need = vr[j] == 30 ? N : 1;
        if (at + need > nValues) return fail(m, "fmi3SetFloat64: expected nValues >= %zu but was %zu", at + need, nValues);
        switch (vr[j]) {
        case 3: m->f64_in = values[at]; break;
        case 30: memcpy(m->u, values + at, sizeof m->u); break;
        case 32: m->terminate_at = values[at]; break;
        case 33: m->nan_at = values[at]; break;
        default: return fail(m, "fmi3SetFloat64: variable %u cannot be set", vr[j]);
        }
        at += need;
    }
    if (at != nValues) return fail(m, "fmi3SetFloat64: %zu values for nValues %zu", at, nValues);
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetString(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, fmi3String values[], size_t nValues) {
    Model *m = i;
    calculate(m);
    if (nValues != nvr) return fail(m, "fmi3GetString: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == 23) values[j] = m->s_in;
        else if (vr[j] == 24) values[j] = m->s_out;
        else return fail(m, "fmi3GetString: no variable %u of this type", vr[j]);
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetString(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const fmi3String values[], size_t nValues) {
    Model *m = i;
    if (nValues != nvr) return fail(m, "fmi3SetString: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] != 23 || !set_text(m, values[j])) return fail(m, "fmi3SetString: variable %u cannot be set", vr[j]);
    return fmi3OK;
}
EXPORT fmi3Status fmi3GetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, size_t sizes[], fmi3Binary values[],
                                size_t nValues) {
    Model *m = i;
    calculate(m);
    if (nValues != nvr) return fail(m, "fmi3GetBinary: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == 25) { values[j] = m->bin_in; sizes[j] = m->bin_in_n; }
        else if (vr[j] == 26) { values[j] = m->bin_out; sizes[j] = m->bin_out_n; }
        else return fail(m, "fmi3GetBinary: no variable %u of this type", vr[j]);
    }
    return fmi3OK;
}
EXPORT fmi3Status fmi3SetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[], const fmi3Binary values[],
                                size_t nValues) {
    Model *m = i;
    if (nValues != nvr) return fail(m, "fmi3SetBinary: nValues %zu for %zu scalars", nValues, nvr);
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] != 25 || !set_bytes(m, values[j], sizes[j])) return fail(m, "fmi3SetBinary: variable %u cannot be set", vr[j]);
    return fmi3OK;
}

#include "stubs.h"

#else
/* ---------------------------------------------------------------- FMI 2.0 */
EXPORT fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String resources, const fmi2CallbackFunctions *f,
                                     fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)resources; (void)visible; (void)loggingOn;
    if (type != 1 || !guid || strcmp(guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f002}") != 0) return NULL;
    Model *m = create(name);
    if (m) m->log.logger = (void *)f; /* the callbacks outlive the instance (FMI 2.0) */
    return m;
}
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, double tol, double start, fmi2Boolean stopDefined, double stop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    ((Model *)c)->time = start;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { calculate(c); return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { calculate(c); return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { reset(c); calculate(c); return fmi2OK; }
EXPORT fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean noSetPrior) {
    (void)noSetPrior;
    Model *m = c;
    if (!(h > 0)) return fail(m, "communication step %g is not positive", h);
    step(m, t, h);
    return m->terminate ? fmi2Discard : fmi2OK;
}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, fmi2StatusKind s, fmi2Boolean *value) {
    if (s != fmi2Terminated) return fmi2Discard;
    *value = ((Model *)c)->terminate;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, fmi2StatusKind s, double *value) {
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = ((Model *)c)->time;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, fmi2StatusKind s, fmi2Status *value) { (void)c; (void)s; (void)value; return fmi2Discard; }
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, fmi2StatusKind s, int *value) { (void)c; (void)s; (void)value; return fmi2Discard; }
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, fmi2StatusKind s, fmi2String *value) { (void)c; (void)s; (void)value; return fmi2Discard; }

/* Real: 1 in, 2 out, 11 terminate_at, 12 nan_at; Integer 3, 4 and the enumeration 9, 10;
 * Boolean 5, 6; String 7, 8. */
EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double values[]) {
    Model *m = c;
    calculate(m);
    for (size_t j = 0; j < n; j++) {
        switch (vr[j]) {
        case 1: values[j] = m->f64_in; break;
        case 2: values[j] = m->f64_out; break;
        case 11: values[j] = m->terminate_at; break;
        case 12: values[j] = m->nan_at; break;
        default: return fail(m, "fmi2GetReal: no variable %u of this type", vr[j]);
        }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double values[]) {
    Model *m = c;
    for (size_t j = 0; j < n; j++) {
        switch (vr[j]) {
        case 1: m->f64_in = values[j]; break;
        case 11: m->terminate_at = values[j]; break;
        case 12: m->nan_at = values[j]; break;
        default: return fail(m, "fmi2SetReal: variable %u cannot be set", vr[j]);
        }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int values[]) {
    Model *m = c;
    calculate(m);
    for (size_t j = 0; j < n; j++) {
        switch (vr[j]) {
        case 3: values[j] = m->i32_in; break;
        case 4: values[j] = m->i32_out; break;
        case 9: values[j] = (int)m->e_in; break;
        case 10: values[j] = (int)m->e_out; break;
        default: return fail(m, "fmi2GetInteger: no variable %u of this type", vr[j]);
        }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int values[]) {
    Model *m = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] == 3) m->i32_in = values[j];
        else if (vr[j] == 9 && values[j] >= 1 && values[j] <= 3) m->e_in = values[j];
        else return fail(m, "fmi2SetInteger: variable %u cannot be set to %d", vr[j], values[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean values[]) {
    Model *m = c;
    calculate(m);
    for (size_t j = 0; j < n; j++) {
        if (vr[j] == 5) values[j] = m->b_in;
        else if (vr[j] == 6) values[j] = m->b_out;
        else return fail(m, "fmi2GetBoolean: no variable %u of this type", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean values[]) {
    Model *m = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] == 5) m->b_in = values[j] != 0;
        else return fail(m, "fmi2SetBoolean: variable %u cannot be set", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String values[]) {
    Model *m = c;
    calculate(m);
    for (size_t j = 0; j < n; j++) {
        if (vr[j] == 7) values[j] = m->s_in;
        else if (vr[j] == 8) values[j] = m->s_out;
        else return fail(m, "fmi2GetString: no variable %u of this type", vr[j]);
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String values[]) {
    Model *m = c;
    for (size_t j = 0; j < n; j++)
        if (vr[j] != 7 || !set_text(m, values[j])) return fail(m, "fmi2SetString: variable %u cannot be set", vr[j]);
    return fmi2OK;
}

#include "stubs.h"
#endif
