/* A minimal FMI 3.0 co-simulation master in C, the FMI 3.0 counterpart of
 * fmi2_master.c, built twice by tests/test_windows_fmi3.py: with MinGW-w64 for Windows
 * (run under Wine against the FMI 3.0 archives' x86_64-windows DLLs) and with the host
 * compiler (against their x86_64-linux shared objects).
 *
 * Value references are never compiled in: the harness reads them from
 * modelDescription.xml and passes them as arguments.
 *
 *   fmi3_master coupled PLANT_LIB PLANT_TOKEN CONTROLLER_LIB CONTROLLER_TOKEN START STOP KEY=VR...
 *       The design-day loop of fmi2_master.c (see run_coupled); KEY as in COUPLED_KEYS.
 *   fmi3_master wrong-token LIB TOKEN
 *       fmi3InstantiateCoSimulation with a token that differs from TOKEN must return
 *       NULL; with TOKEN it must succeed.
 *   fmi3_master bad-sequence LIB TOKEN
 *       fmi3DoStep while only instantiated must return fmi3Error.
 *
 * resourcePath is the environment variable FMI3_RESOURCE_PATH, NULL if unset.
 *
 * Output: NAME=VALUE lines on stdout (reals with 17 significant digits), the FMU's
 * log messages as "log: ..." lines. Exit status 0 on success, 1 when a check or an
 * FMI call fails, 2 on bad usage.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library lib, const char *name) {
    return (void *)GetProcAddress(lib, name);
}
static void close_library(Library lib) { FreeLibrary(lib); }
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library lib, const char *name) { return dlsym(lib, name); }
static void close_library(Library lib) { dlclose(lib); }
#endif

typedef struct {
    const char *path;
    Library lib;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3FreeInstanceTYPE *free_instance;
    fmi3EnterInitializationModeTYPE *enter_initialization_mode;
    fmi3ExitInitializationModeTYPE *exit_initialization_mode;
    fmi3TerminateTYPE *terminate;
    fmi3GetFloat64TYPE *get_float64;
    fmi3GetInt32TYPE *get_int32;
    fmi3SetFloat64TYPE *set_float64;
    fmi3DoStepTYPE *do_step;
} Fmu;

static const char *status_name(fmi3Status s) {
    static const char *names[] = {"fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error",
                                  "fmi3Fatal"};
    return (unsigned)s < 5 ? names[s] : "unknown status";
}

/* FMI 3.0's logger takes the message as plain text, no format. */
static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    printf("log: [%s] %s %s: %s\n", status_name(status), env ? (const char *)env : "?",
           category ? category : "?", message ? message : "");
    fflush(stdout);
}

static void *need(Fmu *f, const char *name) {
    void *p = symbol(f->lib, name);
    if (!p) {
        fprintf(stderr, "%s: no symbol %s\n", f->path, name);
        exit(1);
    }
    return p;
}

static void load(Fmu *f, const char *path) {
    f->path = path;
    f->lib = open_library(path);
    if (!f->lib) {
        fprintf(stderr, "cannot load %s\n", path);
        exit(1);
    }
    f->instantiate = (fmi3InstantiateCoSimulationTYPE *)need(f, "fmi3InstantiateCoSimulation");
    f->free_instance = (fmi3FreeInstanceTYPE *)need(f, "fmi3FreeInstance");
    f->enter_initialization_mode =
        (fmi3EnterInitializationModeTYPE *)need(f, "fmi3EnterInitializationMode");
    f->exit_initialization_mode =
        (fmi3ExitInitializationModeTYPE *)need(f, "fmi3ExitInitializationMode");
    f->terminate = (fmi3TerminateTYPE *)need(f, "fmi3Terminate");
    f->get_float64 = (fmi3GetFloat64TYPE *)need(f, "fmi3GetFloat64");
    f->get_int32 = (fmi3GetInt32TYPE *)need(f, "fmi3GetInt32");
    f->set_float64 = (fmi3SetFloat64TYPE *)need(f, "fmi3SetFloat64");
    f->do_step = (fmi3DoStepTYPE *)need(f, "fmi3DoStep");
}

static void check(fmi3Status s, const char *what) {
    if (s != fmi3OK) {
        fprintf(stderr, "%s returned %s\n", what, status_name(s));
        exit(1);
    }
}

static fmi3Instance try_instantiate(Fmu *f, const char *name, const char *token) {
    /* The instance name doubles as the logger's environment, for the log lines. */
    return f->instantiate(name, token, getenv("FMI3_RESOURCE_PATH"), fmi3False, fmi3False,
                          fmi3False, fmi3False, NULL, 0, (fmi3InstanceEnvironment)name,
                          log_message, NULL);
}

static fmi3Instance instantiate(Fmu *f, const char *name, const char *token) {
    fmi3Instance c = try_instantiate(f, name, token);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation(%s) returned NULL\n", f->path);
        exit(1);
    }
    return c;
}

/* One step with its four results: the step must be whole, without events. */
static void step(Fmu *f, fmi3Instance c, double t, double h, const char *what) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    fmi3Float64 last = -1.0;
    check(f->do_step(c, t, h, fmi3True, &event, &terminate, &early, &last), what);
    if (event || terminate || early || last != t + h) {
        fprintf(stderr, "%s: eventHandlingNeeded %d, terminateSimulation %d, earlyReturn %d, "
                        "lastSuccessfulTime %.17g after a step to %.17g\n",
                what, event, terminate, early, last, t + h);
        exit(1);
    }
}

static unsigned long parse_ulong(const char *s) {
    char *end;
    unsigned long v = strtoul(s, &end, 10);
    if (*s == '\0' || *end != '\0') {
        fprintf(stderr, "not a value reference: %s\n", s);
        exit(2);
    }
    return v;
}

static double parse_double(const char *s) {
    char *end;
    double v = strtod(s, &end);
    if (*s == '\0' || *end != '\0') {
        fprintf(stderr, "not a number: %s\n", s);
        exit(2);
    }
    return v;
}

static int usage(void) {
    fprintf(stderr, "usage: fmi3_master coupled|wrong-token|bad-sequence ... "
                    "(see the comment at the top of fmi3_master.c)\n");
    return 2;
}

/* Value references the coupled run needs, given on the command line as KEY=VR. */
static const char *COUPLED_KEYS[] = {
    "plant.I_av", "plant.beta", "plant.sun_zenith", "plant.u_cmd", "plant.E_net",
    "plant.linkage.beta_min", "plant.linkage.beta_max", "controller.I_av",
    "controller.beta", "controller.sun_zenith", "controller.u_cmd", "controller.switches",
    "controller.beta_min", "controller.beta_max",
};
enum {
    P_I_AV, P_BETA, P_SUN_ZENITH, P_U_CMD, P_E_NET, P_BETA_MIN, P_BETA_MAX,
    C_I_AV, C_BETA, C_SUN_ZENITH, C_U_CMD, C_SWITCHES, C_BETA_MIN, C_BETA_MAX, N_KEYS
};

/* The design day as fmi2_master.c runs it, Gauss-Seidel at a 1 s communication step;
 * fmi3EnterInitializationMode takes the experiment, and the controller's beta limits
 * are set while it is instantiated. */
static int run_coupled(int argc, char **argv) {
    Fmu p, k;
    fmi3Instance pc, kc;
    fmi3ValueReference vr[N_KEYS];
    int have[N_KEYS] = {0};
    double start, stop, limits[2], coupled[3], u_cmd, e_net;
    fmi3Int32 switches;
    long i, n;
    int a, j;
    if (argc < 6) return usage();
    for (a = 6; a < argc; a++) {
        const char *eq = strchr(argv[a], '=');
        for (j = 0; eq && j < N_KEYS; j++) {
            if (strlen(COUPLED_KEYS[j]) == (size_t)(eq - argv[a]) &&
                !strncmp(argv[a], COUPLED_KEYS[j], (size_t)(eq - argv[a]))) {
                vr[j] = (fmi3ValueReference)parse_ulong(eq + 1);
                have[j] = 1;
                break;
            }
        }
        if (!eq || j == N_KEYS) {
            fprintf(stderr, "unknown argument %s\n", argv[a]);
            return 2;
        }
    }
    for (j = 0; j < N_KEYS; j++) {
        if (!have[j]) {
            fprintf(stderr, "missing %s=VR\n", COUPLED_KEYS[j]);
            return 2;
        }
    }
    load(&p, argv[0]);
    load(&k, argv[2]);
    start = parse_double(argv[4]);
    stop = parse_double(argv[5]);

    pc = instantiate(&p, "plant", argv[1]);
    check(p.enter_initialization_mode(pc, fmi3False, 0.0, start, fmi3True, stop),
          "plant fmi3EnterInitializationMode");
    check(p.exit_initialization_mode(pc), "plant fmi3ExitInitializationMode");
    check(p.get_float64(pc, &vr[P_BETA_MIN], 1, &limits[0], 1), "plant fmi3GetFloat64");
    check(p.get_float64(pc, &vr[P_BETA_MAX], 1, &limits[1], 1), "plant fmi3GetFloat64");
    check(p.get_float64(pc, &vr[P_I_AV], 3, coupled, 3), "plant fmi3GetFloat64");

    kc = instantiate(&k, "controller", argv[3]);
    check(k.set_float64(kc, &vr[C_BETA_MIN], 1, &limits[0], 1), "controller fmi3SetFloat64");
    check(k.set_float64(kc, &vr[C_BETA_MAX], 1, &limits[1], 1), "controller fmi3SetFloat64");
    check(k.enter_initialization_mode(kc, fmi3False, 0.0, start, fmi3True, stop),
          "controller fmi3EnterInitializationMode");
    check(k.set_float64(kc, &vr[C_I_AV], 3, coupled, 3), "controller fmi3SetFloat64");
    check(k.exit_initialization_mode(kc), "controller fmi3ExitInitializationMode");

    n = (long)(stop - start + 0.5);
    for (i = 0; i < n; i++) {
        double t = start + (double)i;
        check(p.get_float64(pc, &vr[P_I_AV], 3, coupled, 3), "plant fmi3GetFloat64");
        check(k.set_float64(kc, &vr[C_I_AV], 3, coupled, 3), "controller fmi3SetFloat64");
        step(&k, kc, t, 1.0, "controller fmi3DoStep");
        check(k.get_float64(kc, &vr[C_U_CMD], 1, &u_cmd, 1), "controller fmi3GetFloat64");
        check(p.set_float64(pc, &vr[P_U_CMD], 1, &u_cmd, 1), "plant fmi3SetFloat64");
        step(&p, pc, t, 1.0, "plant fmi3DoStep");
    }
    check(p.get_float64(pc, &vr[P_E_NET], 1, &e_net, 1), "plant fmi3GetFloat64");
    check(k.get_int32(kc, &vr[C_SWITCHES], 1, &switches, 1), "controller fmi3GetInt32");
    printf("E_net=%.17g\nswitches=%d\n", e_net, (int)switches);
    check(k.terminate(kc), "controller fmi3Terminate");
    check(p.terminate(pc), "plant fmi3Terminate");
    k.free_instance(kc);
    p.free_instance(pc);
    close_library(k.lib);
    close_library(p.lib);
    return 0;
}

static int run_wrong_token(int argc, char **argv) {
    Fmu f;
    fmi3Instance c;
    char wrong[128];
    size_t len;
    if (argc != 2 || (len = strlen(argv[1])) < 3 || len >= sizeof wrong) return usage();
    load(&f, argv[0]);
    /* The right token with one hex digit changed. */
    memcpy(wrong, argv[1], len + 1);
    wrong[1] = wrong[1] == '0' ? '1' : '0';
    c = try_instantiate(&f, "wrong", wrong);
    if (c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation accepted the wrong token %s\n", wrong);
        f.free_instance(c);
        return 1;
    }
    printf("wrong_token=refused\n");
    c = instantiate(&f, "right", argv[1]);
    printf("right_token=accepted\n");
    f.free_instance(c);
    close_library(f.lib);
    return 0;
}

static int run_bad_sequence(int argc, char **argv) {
    Fmu f;
    fmi3Instance c;
    fmi3Status s;
    fmi3Boolean event, terminate, early;
    fmi3Float64 last;
    if (argc != 2) return usage();
    load(&f, argv[0]);
    c = instantiate(&f, "sequence", argv[1]);
    s = f.do_step(c, 0.0, 1.0, fmi3True, &event, &terminate, &early, &last);
    printf("doStep_before_initialization=%s\n", status_name(s));
    f.free_instance(c);
    close_library(f.lib);
    return s != fmi3Error;
}

int main(int argc, char **argv) {
    if (argc < 2) return usage();
    if (!strcmp(argv[1], "coupled")) return run_coupled(argc - 2, argv + 2);
    if (!strcmp(argv[1], "wrong-token")) return run_wrong_token(argc - 2, argv + 2);
    if (!strcmp(argv[1], "bad-sequence")) return run_bad_sequence(argc - 2, argv + 2);
    return usage();
}
