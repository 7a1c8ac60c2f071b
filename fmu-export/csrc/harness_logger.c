/* The FMI logger is variadic, which stable Rust cannot define; this shim formats
 * the message like a real master would (vsnprintf) and hands the result to the
 * Rust recorder. Compiled only with the `harness` feature (tests). */
#include <stdarg.h>
#include <stdio.h>

typedef void (*record_fn)(void *sink, const char *instance, int status,
                          const char *category, const char *message);

struct harness_env {
    record_fn record;
    void *sink;
};

void fmu_export_harness_logger(void *env, const char *instance, int status,
                               const char *category, const char *message, ...) {
    char buf[8192];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    struct harness_env *e = (struct harness_env *)env;
    e->record(e->sink, instance ? instance : "(null)", status,
              category ? category : "(null)", buf);
}
