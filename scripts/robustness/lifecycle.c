/* A bare C importer for scripts/robustness.sh: dlopens the FMU binary, runs a full life cycle
 * through the FMI 2.0 C API (instantiate, initialize, 1000 steps, FMU state get/set,
 * serialize/deserialize, reset, rejected calls, free), then N instantiate/free cycles while
 * measuring the resident set. Run under valgrind memcheck with a small N, natively with
 * N = 10000 for the RSS figure.
 *   usage: lifecycle <path/to/Gearbox.so> <GUID> <cycles> <max RSS growth in KiB>        */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

static int failures = 0;
static int messages = 0;
#define CHECK(cond) do { if (!(cond)) { fprintf(stderr, "FAILED line %d: %s\n", __LINE__, #cond); failures++; } } while (0)

static int env_tag;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    messages++;
    if (env != &env_tag || !name || !category || !message) {
        fprintf(stderr, "logger contract violated\n");
        failures++;
        return;
    }
    char buf[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap); /* the FMU escapes '%', so no arguments are read */
    va_end(ap);
    (void)status;
    (void)buf;
}

static long rss_kib(void) {
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kib = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmRSS:", 6) == 0) kib = atol(line + 6);
    if (f) fclose(f);
    return kib;
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(so, #name); if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc != 5) { fprintf(stderr, "usage: %s lib guid cycles max_growth_kib\n", argv[0]); return 2; }
    const char *guid = argv[2];
    long cycles = atol(argv[3]), max_growth = atol(argv[4]);
    void *so = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!so) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi2GetVersion) LOAD(fmi2GetTypesPlatform) LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance)
    LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode)
    LOAD(fmi2SetReal) LOAD(fmi2GetReal) LOAD(fmi2SetBoolean) LOAD(fmi2DoStep) LOAD(fmi2Terminate) LOAD(fmi2Reset)
    LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate) LOAD(fmi2FreeFMUstate) LOAD(fmi2SerializedFMUstateSize)
    LOAD(fmi2SerializeFMUstate) LOAD(fmi2DeSerializeFMUstate) LOAD(fmi2SetRealInputDerivatives)

    CHECK(strcmp(fmi2GetVersion(), "2.0") == 0);
    CHECK(strcmp(fmi2GetTypesPlatform(), "default") == 0);
    fmi2CallbackFunctions cb = { logger, NULL, NULL, NULL, &env_tag };

    /* bad instantiations: NULL, with a message */
    CHECK(fmi2Instantiate("x", (fmi2Type)7, guid, "", &cb, fmi2False, fmi2False) == NULL);
    CHECK(fmi2Instantiate("x", fmi2ModelExchange, "{wrong}", "", &cb, fmi2False, fmi2False) == NULL);
    CHECK(fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", "", &cb, fmi2False, fmi2False) == NULL);
    CHECK(fmi2Instantiate("x", fmi2CoSimulation, guid, "", NULL, fmi2False, fmi2False) == NULL);

    /* a Model Exchange life cycle: initialize, continuous-time mode, states in, derivatives out */
    {
        LOAD(fmi2EnterContinuousTimeMode) LOAD(fmi2SetContinuousStates) LOAD(fmi2GetDerivatives)
        LOAD(fmi2GetContinuousStates) LOAD(fmi2SetTime)
        fmi2Component me = fmi2Instantiate("me", fmi2ModelExchange, guid, "", &cb, fmi2False, fmi2False);
        CHECK(me != NULL);
        fmi2Real x[16], dx[16];
        CHECK(fmi2SetupExperiment(me, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
        CHECK(fmi2EnterInitializationMode(me) == fmi2OK);
        CHECK(fmi2ExitInitializationMode(me) == fmi2OK);
        CHECK(fmi2EnterContinuousTimeMode(me) == fmi2OK);
        CHECK(fmi2GetContinuousStates(me, x, 16) == fmi2OK);
        x[1] = 1e-4;
        x[8] = 1.5;
        CHECK(fmi2SetTime(me, 0.5) == fmi2OK);
        CHECK(fmi2SetContinuousStates(me, x, 16) == fmi2OK);
        CHECK(fmi2GetDerivatives(me, dx, 16) == fmi2OK);
        CHECK(dx[0] == x[8]); /* der(theta_rotor) = omega_rotor */
        CHECK(fmi2GetDerivatives(me, dx, 15) == fmi2Error);
        fmi2FreeInstance(me);
    }

    fmi2Component c = fmi2Instantiate("gearbox", fmi2CoSimulation, guid, "file:///tmp", &cb, fmi2False, fmi2True);
    CHECK(c != NULL);
    const fmi2ValueReference q[2] = {1, 2}, out[7] = {10, 11, 12, 13, 14, 15, 16}, preload = 151;
    const fmi2Real load[2] = {768.7e3, 7957.7};
    const fmi2Boolean yes = fmi2True;
    fmi2Real y[7];
    CHECK(fmi2DoStep(c, 0, 1e-3, fmi2True) == fmi2Error); /* wrong state */
    /* the error ended the run (state Error, FMI 2.0 section 2.1.3): fmi2Reset starts it anew */
    CHECK(fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2Error);
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2SetBoolean(c, &preload, 1, &yes) == fmi2OK);
    CHECK(fmi2SetReal(c, q, 2, load) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    fmi2FMUstate s = NULL;
    double t = 0;
    for (int i = 0; i < 1000; i++) {
        if (i == 500) {
            CHECK(fmi2GetFMUstate(c, &s) == fmi2OK);
            const fmi2Integer one = 1;
            const fmi2Real slope = 1e3;
            CHECK(fmi2SetRealInputDerivatives(c, q, 1, &one, &slope) == fmi2OK);
        }
        CHECK(fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK);
        t += 1e-3;
    }
    CHECK(fmi2GetReal(c, out, 7, y) == fmi2OK);
    const fmi2Real nan = 0.0 / 0.0;
    /* each refusal puts the instance in state Error; the state taken before resumes it */
    fmi2FMUstate earlier = NULL;
    CHECK(fmi2GetFMUstate(c, &earlier) == fmi2OK);
    CHECK(fmi2SetReal(c, q, 1, &nan) == fmi2Error);
    CHECK(fmi2SetFMUstate(c, earlier) == fmi2OK);
    CHECK(fmi2DoStep(c, t, -1, fmi2True) == fmi2Error);
    CHECK(fmi2SetFMUstate(c, earlier) == fmi2OK);
    CHECK(fmi2GetReal(c, NULL, 7, y) == fmi2Error);
    CHECK(fmi2FreeFMUstate(c, &earlier) == fmi2OK && earlier == NULL);
    size_t n = 0;
    CHECK(fmi2SerializedFMUstateSize(c, s, &n) == fmi2OK);
    fmi2Byte *buf = malloc(n);
    CHECK(fmi2SerializeFMUstate(c, s, buf, n) == fmi2OK);
    fmi2FMUstate s2 = NULL;
    CHECK(fmi2DeSerializeFMUstate(c, buf, n, &s2) == fmi2OK);
    buf[n / 2] ^= 0x55;
    fmi2FMUstate s3 = NULL;
    CHECK(fmi2DeSerializeFMUstate(c, buf, n, &s3) == fmi2Error && s3 == NULL);
    free(buf);
    CHECK(fmi2SetFMUstate(c, s2) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.5, 1e-3, fmi2True) == fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &s) == fmi2OK && s == NULL);
    CHECK(fmi2Terminate(c) == fmi2OK);
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(fmi2DoStep(c, 0, 1e-3, fmi2True) == fmi2OK);
    fmi2FreeInstance(c); /* frees s2 too */
    CHECK(messages > 0);

    /* instantiate/free cycles: the resident set must not grow */
    long before = -1;
    for (long k = 0; k < cycles + 100; k++) {
        if (k == 100) before = rss_kib();
        fmi2Component d = fmi2Instantiate("cycle", fmi2CoSimulation, guid, "", &cb, fmi2False, fmi2False);
        CHECK(d != NULL);
        CHECK(fmi2SetupExperiment(d, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
        CHECK(fmi2EnterInitializationMode(d) == fmi2OK);
        CHECK(fmi2ExitInitializationMode(d) == fmi2OK);
        CHECK(fmi2DoStep(d, 0, 1e-3, fmi2True) == fmi2OK);
        fmi2FMUstate ds = NULL;
        CHECK(fmi2GetFMUstate(d, &ds) == fmi2OK);
        fmi2FreeInstance(d);
    }
    long after = rss_kib();
    printf("lifecycle: OK=%s, %d log messages, %ld instantiate/free cycles, RSS %ld -> %ld KiB (growth %ld KiB, limit %ld)\n",
           failures ? "no" : "yes", messages, cycles, before, after, after - before, max_growth);
    if (after - before > max_growth) { fprintf(stderr, "RSS grew by %ld KiB\n", after - before); failures++; }
    dlclose(so);
    return failures ? 1 : 0;
}
