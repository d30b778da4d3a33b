#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* One buffer per test (the instance environment), so parallel tests do not share state. */
typedef struct {
    char text[65536];
    size_t len;
    int count;
    int last_status;
} log_buffer;

static void append(log_buffer *b, const char *name, const char *category, int status, const char *line) {
    size_t room = sizeof(b->text) - b->len;
    int n = snprintf(b->text + b->len, room, "[%s|%s|%d] %s\n", name ? name : "", category ? category : "", status, line);
    if (n > 0) b->len += ((size_t)n < room) ? (size_t)n : room - 1;
    b->count++;
    b->last_status = status;
}

void fmi2_test_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    char line[4096];
    va_list ap;
    va_start(ap, message);
    vsnprintf(line, sizeof line, message, ap);
    va_end(ap);
    append((log_buffer *)env, instance, category, status, line);
}

void fmi3_test_logger(void *env, int status, const char *category, const char *message) {
    append((log_buffer *)env, "", category, status, message);
}
