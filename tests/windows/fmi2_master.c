/* A minimal FMI 2.0 co-simulation master in C, built twice by tests/test_windows.py:
 * with MinGW-w64 for Windows (run under Wine against the FMUs' win64 DLLs) and with
 * the host compiler (against their linux64 shared objects), so that both platforms'
 * binaries are driven by the same code and their results can be compared.
 *
 * C rather than Rust: a Rust program's std imports bcryptprimitives.dll, which Wine 8
 * lacks; this master imports only KERNEL32 and msvcrt.
 *
 * Value references are never compiled in: the harness reads them from
 * modelDescription.xml and passes them as arguments.
 *
 *   fmi2_master alone LIB GUID START STOP STEP ARG...
 *       ARG: set-int VR VALUE | set-real VR VALUE | set-string VR TEXT | get-int NAME VR
 *            | get-real NAME VR
 *       Sets are applied in initialization mode; gets are read after the last step.
 *   fmi2_master coupled PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID START STOP KEY=VR...
 *       The design-day loop (see run_coupled); KEY as in COUPLED_KEYS below.
 *   fmi2_master wrong-guid LIB GUID
 *       fmi2Instantiate with a GUID that differs from GUID must return NULL; with GUID
 *       it must succeed.
 *   fmi2_master bad-sequence LIB GUID VR
 *       fmi2DoStep and fmi2GetReal (of the Real VR) while only instantiated must
 *       return fmi2Error.
 *
 * fmuResourceLocation is the environment variable FMI2_RESOURCE_LOCATION, NULL if unset.
 *
 * Output: NAME=VALUE lines on stdout (reals with 17 significant digits), the FMU's
 * log messages as "log: ..." lines. Exit status 0 on success, 1 when a check or an
 * FMI call fails, 2 on bad usage.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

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
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization_mode;
    fmi2ExitInitializationModeTYPE *exit_initialization_mode;
    fmi2TerminateTYPE *terminate;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetStringTYPE *set_string;
    fmi2DoStepTYPE *do_step;
} Fmu;

static const char *status_name(fmi2Status s) {
    static const char *names[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error",
                                  "fmi2Fatal", "fmi2Pending"};
    return (unsigned)s < 6 ? names[s] : "unknown status";
}

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    printf("log: [%s] %s %s: ", status_name(status), instance ? instance : "?",
           category ? category : "?");
    va_start(args, message);
    vprintf(message, args);
    va_end(args);
    printf("\n");
    fflush(stdout);
}

static fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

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
    f->instantiate = (fmi2InstantiateTYPE *)need(f, "fmi2Instantiate");
    f->free_instance = (fmi2FreeInstanceTYPE *)need(f, "fmi2FreeInstance");
    f->setup_experiment = (fmi2SetupExperimentTYPE *)need(f, "fmi2SetupExperiment");
    f->enter_initialization_mode =
        (fmi2EnterInitializationModeTYPE *)need(f, "fmi2EnterInitializationMode");
    f->exit_initialization_mode =
        (fmi2ExitInitializationModeTYPE *)need(f, "fmi2ExitInitializationMode");
    f->terminate = (fmi2TerminateTYPE *)need(f, "fmi2Terminate");
    f->get_real = (fmi2GetRealTYPE *)need(f, "fmi2GetReal");
    f->get_integer = (fmi2GetIntegerTYPE *)need(f, "fmi2GetInteger");
    f->set_real = (fmi2SetRealTYPE *)need(f, "fmi2SetReal");
    f->set_integer = (fmi2SetIntegerTYPE *)need(f, "fmi2SetInteger");
    f->set_string = (fmi2SetStringTYPE *)need(f, "fmi2SetString");
    f->do_step = (fmi2DoStepTYPE *)need(f, "fmi2DoStep");
}

static void check(fmi2Status s, const char *what) {
    if (s != fmi2OK) {
        fprintf(stderr, "%s returned %s\n", what, status_name(s));
        exit(1);
    }
}

static fmi2Component instantiate(Fmu *f, const char *name, const char *guid) {
    /* fmuResourceLocation from the environment, NULL without: the URI a master on
     * this platform would give, so that each platform's decoding is exercised. */
    const char *resources = getenv("FMI2_RESOURCE_LOCATION");
    fmi2Component c = f->instantiate(name, fmi2CoSimulation, guid, resources, &callbacks,
                                     fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate(%s) returned NULL\n", f->path);
        exit(1);
    }
    return c;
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
    fprintf(stderr, "usage: fmi2_master alone|coupled|wrong-guid|bad-sequence ... "
                    "(see the comment at the top of fmi2_master.c)\n");
    return 2;
}

static int run_alone(int argc, char **argv) {
    Fmu f;
    fmi2Component c;
    double start, stop, step;
    long i, n;
    int a;
    if (argc < 5) return usage();
    load(&f, argv[0]);
    start = parse_double(argv[2]);
    stop = parse_double(argv[3]);
    step = parse_double(argv[4]);
    c = instantiate(&f, "alone", argv[1]);
    check(f.setup_experiment(c, fmi2False, 0.0, start, fmi2True, stop), "fmi2SetupExperiment");
    check(f.enter_initialization_mode(c), "fmi2EnterInitializationMode");
    for (a = 5; a < argc;) {
        if (a + 2 >= argc) return usage();
        if (!strcmp(argv[a], "set-int")) {
            fmi2ValueReference vr = (fmi2ValueReference)parse_ulong(argv[a + 1]);
            fmi2Integer v = (fmi2Integer)parse_double(argv[a + 2]);
            check(f.set_integer(c, &vr, 1, &v), "fmi2SetInteger");
        } else if (!strcmp(argv[a], "set-real")) {
            fmi2ValueReference vr = (fmi2ValueReference)parse_ulong(argv[a + 1]);
            fmi2Real v = parse_double(argv[a + 2]);
            check(f.set_real(c, &vr, 1, &v), "fmi2SetReal");
        } else if (!strcmp(argv[a], "set-string")) {
            fmi2ValueReference vr = (fmi2ValueReference)parse_ulong(argv[a + 1]);
            fmi2String v = argv[a + 2];
            check(f.set_string(c, &vr, 1, &v), "fmi2SetString");
        } else if (strcmp(argv[a], "get-int") && strcmp(argv[a], "get-real")) {
            return usage();
        }
        a += 3;
    }
    check(f.exit_initialization_mode(c), "fmi2ExitInitializationMode");
    /* Communication points as start + i*step, without accumulated round-off. */
    n = (long)((stop - start) / step + 0.5);
    for (i = 0; i < n; i++) {
        check(f.do_step(c, start + i * step, step, fmi2True), "fmi2DoStep");
    }
    for (a = 5; a < argc; a += 3) {
        if (!strcmp(argv[a], "get-int")) {
            fmi2ValueReference vr = (fmi2ValueReference)parse_ulong(argv[a + 2]);
            fmi2Integer v;
            check(f.get_integer(c, &vr, 1, &v), "fmi2GetInteger");
            printf("%s=%d\n", argv[a + 1], v);
        } else if (!strcmp(argv[a], "get-real")) {
            fmi2ValueReference vr = (fmi2ValueReference)parse_ulong(argv[a + 2]);
            fmi2Real v;
            check(f.get_real(c, &vr, 1, &v), "fmi2GetReal");
            printf("%s=%.17g\n", argv[a + 1], v);
        }
    }
    check(f.terminate(c), "fmi2Terminate");
    f.free_instance(c);
    close_library(f.lib);
    return 0;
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

/* The design day, Gauss-Seidel at a 1 s communication step: the plant's I_av, beta and
 * sun_zenith go to the controller, the controller steps, its u_cmd goes to the plant,
 * the plant steps (substepping internally). The controller's beta limits are the
 * plant's linkage limits, as the project's masters set them. */
static int run_coupled(int argc, char **argv) {
    Fmu p, k;
    fmi2Component pc, kc;
    fmi2ValueReference vr[N_KEYS];
    int have[N_KEYS] = {0};
    double start, stop, limits[2], coupled[3], u_cmd, e_net;
    fmi2Integer switches;
    long i, n;
    int a, j;
    if (argc < 6) return usage();
    for (a = 6; a < argc; a++) {
        const char *eq = strchr(argv[a], '=');
        for (j = 0; eq && j < N_KEYS; j++) {
            if (strlen(COUPLED_KEYS[j]) == (size_t)(eq - argv[a]) &&
                !strncmp(argv[a], COUPLED_KEYS[j], (size_t)(eq - argv[a]))) {
                vr[j] = (fmi2ValueReference)parse_ulong(eq + 1);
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
    check(p.setup_experiment(pc, fmi2False, 0.0, start, fmi2True, stop), "plant fmi2SetupExperiment");
    check(p.enter_initialization_mode(pc), "plant fmi2EnterInitializationMode");
    check(p.exit_initialization_mode(pc), "plant fmi2ExitInitializationMode");
    check(p.get_real(pc, &vr[P_BETA_MIN], 1, &limits[0]), "plant fmi2GetReal");
    check(p.get_real(pc, &vr[P_BETA_MAX], 1, &limits[1]), "plant fmi2GetReal");
    check(p.get_real(pc, &vr[P_I_AV], 3, coupled), "plant fmi2GetReal");

    kc = instantiate(&k, "controller", argv[3]);
    check(k.setup_experiment(kc, fmi2False, 0.0, start, fmi2True, stop), "controller fmi2SetupExperiment");
    check(k.set_real(kc, &vr[C_BETA_MIN], 1, &limits[0]), "controller fmi2SetReal");
    check(k.set_real(kc, &vr[C_BETA_MAX], 1, &limits[1]), "controller fmi2SetReal");
    check(k.enter_initialization_mode(kc), "controller fmi2EnterInitializationMode");
    check(k.set_real(kc, &vr[C_I_AV], 3, coupled), "controller fmi2SetReal");
    check(k.exit_initialization_mode(kc), "controller fmi2ExitInitializationMode");

    n = (long)(stop - start + 0.5);
    for (i = 0; i < n; i++) {
        double t = start + (double)i;
        check(p.get_real(pc, &vr[P_I_AV], 3, coupled), "plant fmi2GetReal");
        check(k.set_real(kc, &vr[C_I_AV], 3, coupled), "controller fmi2SetReal");
        check(k.do_step(kc, t, 1.0, fmi2True), "controller fmi2DoStep");
        check(k.get_real(kc, &vr[C_U_CMD], 1, &u_cmd), "controller fmi2GetReal");
        check(p.set_real(pc, &vr[P_U_CMD], 1, &u_cmd), "plant fmi2SetReal");
        check(p.do_step(pc, t, 1.0, fmi2True), "plant fmi2DoStep");
    }
    check(p.get_real(pc, &vr[P_E_NET], 1, &e_net), "plant fmi2GetReal");
    check(k.get_integer(kc, &vr[C_SWITCHES], 1, &switches), "controller fmi2GetInteger");
    printf("E_net=%.17g\nswitches=%d\n", e_net, switches);
    check(k.terminate(kc), "controller fmi2Terminate");
    check(p.terminate(pc), "plant fmi2Terminate");
    k.free_instance(kc);
    p.free_instance(pc);
    close_library(k.lib);
    close_library(p.lib);
    return 0;
}

static int run_wrong_guid(int argc, char **argv) {
    Fmu f;
    fmi2Component c;
    char wrong[128];
    size_t len;
    if (argc != 2 || (len = strlen(argv[1])) < 3 || len >= sizeof wrong) return usage();
    load(&f, argv[0]);
    /* The right GUID with one hex digit changed. */
    memcpy(wrong, argv[1], len + 1);
    wrong[1] = wrong[1] == '0' ? '1' : '0';
    c = f.instantiate("wrong", fmi2CoSimulation, wrong, NULL, &callbacks, fmi2False, fmi2False);
    if (c) {
        fprintf(stderr, "fmi2Instantiate accepted the wrong GUID %s\n", wrong);
        f.free_instance(c);
        return 1;
    }
    printf("wrong_guid=refused\n");
    c = instantiate(&f, "right", argv[1]);
    printf("right_guid=accepted\n");
    f.free_instance(c);
    close_library(f.lib);
    return 0;
}

static int run_bad_sequence(int argc, char **argv) {
    Fmu f;
    fmi2Component c;
    fmi2Status s;
    fmi2ValueReference vr;
    fmi2Real v;
    int bad = 0;
    if (argc != 3) return usage();
    vr = (fmi2ValueReference)parse_ulong(argv[2]);
    load(&f, argv[0]);
    /* A fresh instance for each illegal call: after the first fmi2Error an instance
     * is in the error state, where fmi2GetReal is allowed. */
    c = instantiate(&f, "sequence", argv[1]);
    s = f.do_step(c, 0.0, 1.0, fmi2True);
    printf("doStep_before_initialization=%s\n", status_name(s));
    bad |= s != fmi2Error;
    f.free_instance(c);
    c = instantiate(&f, "sequence", argv[1]);
    s = f.get_real(c, &vr, 1, &v);
    printf("getReal_while_instantiated=%s\n", status_name(s));
    bad |= s != fmi2Error;
    f.free_instance(c);
    close_library(f.lib);
    return bad;
}

int main(int argc, char **argv) {
    if (argc < 2) return usage();
    if (!strcmp(argv[1], "alone")) return run_alone(argc - 2, argv + 2);
    if (!strcmp(argv[1], "coupled")) return run_coupled(argc - 2, argv + 2);
    if (!strcmp(argv[1], "wrong-guid")) return run_wrong_guid(argc - 2, argv + 2);
    if (!strcmp(argv[1], "bad-sequence")) return run_bad_sequence(argc - 2, argv + 2);
    return usage();
}
