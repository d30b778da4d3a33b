/* FMI 2.0's fmi2CallbackLogger is variadic (a printf format plus arguments). Stable Rust cannot
 * define such a function, so this trampoline formats the message and passes it to Rust. */
#include <stdarg.h>
#include <stdio.h>

void harness_fmi2_log(void *env, const char *instance, int status, const char *category, const char *message);

void harness_fmi2_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    char text[8192];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message ? message : "", args);
    va_end(args);
    harness_fmi2_log(env, instance, status, category, text);
}
