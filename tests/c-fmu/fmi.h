/* The FMI 2.0 or 3.0 types (FMI_VERSION selects) and the logging of the C test FMUs. The
 * standard's headers are not used: the types are declared here as the standard defines them.
 * A model's struct starts with a `Logging` member, so that any instance pointer reaches its
 * logger. */
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXPORT __attribute__((visibility("default")))

typedef struct {
    char name[64];
    void *env;
    void *logger; /* FMI 3.0: the log callback; FMI 2.0: the callback functions */
} Logging;

#if FMI_VERSION == 3
typedef void *fmi3Instance;
typedef uint32_t fmi3ValueReference;
typedef const char *fmi3String;
typedef const uint8_t *fmi3Binary;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3Log)(void *env, fmi3Status status, fmi3String category, fmi3String message);
typedef fmi3Status Status;
#define STATUS_OK fmi3OK
#define STATUS_ERROR fmi3Error
#else
typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef struct {
    void (*logger)(void *env, fmi2String instance, fmi2Status status, fmi2String category, fmi2String message, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Status Status;
#define STATUS_OK fmi2OK
#define STATUS_ERROR fmi2Error
#endif

/* Log a message of `status` through the instance's logger. */
static void say(void *instance, Status status, const char *fmt, ...) {
    Logging *l = instance;
    if (!l || !l->logger) return;
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    const char *category = status == STATUS_OK ? "logEvents" : "logStatusError";
#if FMI_VERSION == 3
    ((fmi3Log)l->logger)(l->env, status, category, text);
#else
    const fmi2CallbackFunctions *f = l->logger;
    f->logger(f->componentEnvironment, l->name, status, category, "%s", text);
#endif
}

#define fail(instance, ...) (say((instance), STATUS_ERROR, __VA_ARGS__), STATUS_ERROR)

/* Instances are calloc'ed models; only co-simulation is offered. */
#if FMI_VERSION == 3
EXPORT const char *fmi3GetVersion(void) { return "3.0"; }
EXPORT fmi3Instance fmi3InstantiateModelExchange(void) { return NULL; }
EXPORT fmi3Instance fmi3InstantiateScheduledExecution(void) { return NULL; }
EXPORT void fmi3FreeInstance(fmi3Instance i) { free(i); }
EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance i, bool on, size_t n, const fmi3String c[]) {
    (void)i; (void)on; (void)n; (void)c;
    return fmi3OK;
}
#else
EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}
#endif
