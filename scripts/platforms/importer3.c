/* A bare FMI 3.0 importer of Gearbox.fmu for every platform: compiled with gcc against
 * binaries/x86_64-linux/Gearbox.so and with mingw-w64 against binaries/x86_64-windows/Gearbox.dll
 * (run under wine), by scripts/platforms/wine-tests.sh, which compares the two runs' outputs.
 * The FMI 3.0 counterpart of importer.c: the same modes, the same checks where FMI 3.0 has the
 * same call, and the FMI 3.0 additions (the four out-flags of fmi3DoStep, value counts, Model
 * Exchange through fmi3InstantiateModelExchange).
 *
 *   usage: importer3 <mode> <path/to/Gearbox.{so,dll}> <instantiationToken>
 *   modes: lifecycle  instantiate (bad and good), initialize, step, terminate, reset, free
 *          scenario   a fixed Co-Simulation run of both models and both solvers and a Model
 *                     Exchange run of both models (states set, derivatives read); prints every
 *                     output's, output derivative's and state derivative's IEEE-754 bit
 *                     pattern, so that two platforms' runs compare with cmp
 *          state      FMU state get/set and serialization: a restored state replays bit for
 *                     bit; a corrupted blob is rejected; prints the blob
 *          misuse     bad calls: fmi3Error with a log message, Terminated; a restored FMU
 *                     state resumes the run
 * Exit status 0 when every check holds, 1 when one failed, 2 when the library does not load.
 * The value references are those of modelDescription.xml; the script checks them there.
 * FMI 3.0 Co-Simulation has no input derivatives (fmi2SetRealInputDerivatives has no
 * successor), so the scenario's inputs are piecewise constant, unlike importer.c's ramps. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include "fmi3Functions.h"

static int failures = 0;
static int messages = 0;
#define CHECK(cond) do { if (!(cond)) { fprintf(stderr, "FAILED line %d: %s\n", __LINE__, #cond); failures++; } } while (0)

static int env_tag;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    messages++;
    if (env != &env_tag || !category || !message || !message[0]) {
        fprintf(stderr, "logger contract violated\n");
        failures++;
    }
    (void)status;
}

/* value references (modelDescription.xml) */
enum { VR_Q1 = 1, VR_Q2 = 2, VR_MODEL = 100, VR_SOLVER = 101, VR_BETA = 102, VR_PRELOAD = 151 };
static const fmi3ValueReference OUTPUTS[7] = {10, 11, 12, 13, 14, 15, 16};
static const fmi3ValueReference INPUTS[2] = {VR_Q1, VR_Q2};
#define NX_MAX 16 /* continuous states of the full chain (x[1]..x[16]) */

#define API(X) X(fmi3GetVersion) X(fmi3InstantiateCoSimulation) X(fmi3InstantiateModelExchange)  \
    X(fmi3InstantiateScheduledExecution) X(fmi3FreeInstance) X(fmi3EnterInitializationMode)        \
    X(fmi3ExitInitializationMode) X(fmi3SetFloat64) X(fmi3GetFloat64) X(fmi3SetInt32)             \
    X(fmi3GetInt32) X(fmi3SetBoolean) X(fmi3DoStep) X(fmi3Terminate) X(fmi3Reset)                 \
    X(fmi3GetFMUState) X(fmi3SetFMUState) X(fmi3FreeFMUState) X(fmi3SerializedFMUStateSize)       \
    X(fmi3SerializeFMUState) X(fmi3DeserializeFMUState) X(fmi3GetOutputDerivatives)               \
    X(fmi3GetDirectionalDerivative) X(fmi3UpdateDiscreteStates) X(fmi3EnterContinuousTimeMode)    \
    X(fmi3GetNumberOfContinuousStates) X(fmi3SetTime) X(fmi3SetContinuousStates)                  \
    X(fmi3GetContinuousStates) X(fmi3GetContinuousStateDerivatives)
#define DECLARE(name) static name##TYPE *api_##name;
API(DECLARE)

static void *open_library(const char *path) {
#ifdef _WIN32
    return (void *)LoadLibraryA(path);
#else
    return dlopen(path, RTLD_NOW | RTLD_LOCAL);
#endif
}

static void *symbol(void *lib, const char *name) {
#ifdef _WIN32
    return (void *)GetProcAddress((HMODULE)lib, name);
#else
    return dlsym(lib, name);
#endif
}

static int load(const char *path) {
    void *lib = open_library(path);
    if (!lib) {
#ifdef _WIN32
        fprintf(stderr, "LoadLibrary(%s) failed: error %lu\n", path, (unsigned long)GetLastError());
#else
        fprintf(stderr, "dlopen: %s\n", dlerror());
#endif
        return 0;
    }
#define LOAD(name) api_##name = (name##TYPE *)symbol(lib, #name); if (!api_##name) { fprintf(stderr, "missing %s\n", #name); return 0; }
    API(LOAD)
    return 1;
}

static const char *token;

static fmi3Instance instantiate_cs(fmi3Boolean logging_on) {
    return api_fmi3InstantiateCoSimulation("gearbox", token, "", fmi3False, logging_on, fmi3False,
                                           fmi3False, NULL, 0, &env_tag, logger, NULL);
}

/* Initialization of an instantiated instance: model (1, 2), solver (1, 2), preloaded at
 * rated torque. */
static void initialize(fmi3Instance c, int model, int solver) {
    const fmi3ValueReference ints[2] = {VR_MODEL, VR_SOLVER};
    const fmi3Int32 vals[2] = {model, solver};
    const fmi3ValueReference preload = VR_PRELOAD;
    const fmi3Boolean yes = fmi3True;
    const fmi3Float64 rated[2] = {768.7e3, 7957.7};
    CHECK(api_fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0) == fmi3OK);
    CHECK(api_fmi3SetInt32(c, ints, 2, vals, 2) == fmi3OK);
    CHECK(api_fmi3SetBoolean(c, &preload, 1, &yes, 1) == fmi3OK);
    CHECK(api_fmi3SetFloat64(c, INPUTS, 2, rated, 2) == fmi3OK);
    CHECK(api_fmi3ExitInitializationMode(c) == fmi3OK);
}

/* An initialized Co-Simulation instance. */
static fmi3Instance start(int model, int solver) {
    fmi3Instance c = instantiate_cs(fmi3False);
    CHECK(c != NULL);
    if (!c) exit(1);
    initialize(c, model, solver);
    return c;
}

/* One communication step from t to t + h: fmi3OK, and the four out-flags say that nothing
 * happened (no event mode requested, no termination, no early return, the whole step done). */
static int step(fmi3Instance c, double t, double h, double *last) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    fmi3Float64 reached = -1;
    fmi3Status s = api_fmi3DoStep(c, t, h, fmi3True, &event, &terminate, &early, &reached);
    CHECK(s == fmi3OK);
    CHECK(!event && !terminate && !early);
    CHECK(reached == t + h);
    if (last) *last = reached;
    return s == fmi3OK;
}

/* The load of step k: rated torques with slow and fast wiggles (as importer.c). */
static void load_at(int k, fmi3Float64 q[2]) {
    double x = (double)k;
    /* no libm: a platform's sin() may differ in the last bit; this input must not */
    double a = 0.013 * x - 6.283185307179586 * (double)(long)(0.013 * x / 6.283185307179586);
    double s = a - a * a * a / 6 + a * a * a * a * a / 120; /* a smooth, exactly reproducible wiggle */
    q[0] = 768.7e3 * (1.0 + 0.02 * s + 0.05 * ((k % 7) - 3) / 3.0);
    q[1] = 7957.7 * (1.0 + 0.01 * ((k % 11) - 5) / 5.0);
}

static void print_bits(const char *tag, int k, const fmi3Float64 *y, int n) {
    printf("%s %5d", tag, k);
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &y[i], sizeof b);
        printf(" %016llx", (unsigned long long)b);
    }
    printf("\n");
}

/* Model Exchange: an initialized instance in Continuous-Time Mode, its states set to a fixed
 * deflected and moving configuration, the derivatives read; then 200 explicit-Euler steps of
 * 1e-5 s driven by those derivatives under the varying load (the integration is this
 * importer's, pure IEEE arithmetic, so both platforms must agree bit for bit). */
static void scenario_me(int model) {
    char tag[32];
    snprintf(tag, sizeof tag, "me-m%d", model);
    fmi3Instance c = api_fmi3InstantiateModelExchange("gearbox", token, "", fmi3False, fmi3False,
                                                      &env_tag, logger);
    CHECK(c != NULL);
    if (!c) exit(1);
    initialize(c, model, 1);
    fmi3Boolean discrete_needed = fmi3True, terminate = fmi3True, nominals = fmi3True,
                values = fmi3True, next_defined = fmi3True;
    fmi3Float64 next = -1;
    CHECK(api_fmi3UpdateDiscreteStates(c, &discrete_needed, &terminate, &nominals, &values,
                                       &next_defined, &next) == fmi3OK);
    CHECK(!discrete_needed && !terminate && !next_defined);
    CHECK(api_fmi3EnterContinuousTimeMode(c) == fmi3OK);
    size_t nx = 0;
    CHECK(api_fmi3GetNumberOfContinuousStates(c, &nx) == fmi3OK);
    CHECK(nx == NX_MAX);
    if (nx != NX_MAX) exit(1);
    fmi3Float64 x[NX_MAX], dx[NX_MAX], q[2], y[7];
    CHECK(api_fmi3GetContinuousStates(c, x, nx) == fmi3OK);
    /* the preloaded start: every shaft at rest, so the speeds (x[9]..) are 0 */
    CHECK(x[8] == 0.0);
    CHECK(api_fmi3GetContinuousStateDerivatives(c, dx, nx) == fmi3OK);
    print_bits(tag, -1, dx, (int)nx);
    /* a fixed state: the preloaded deflections scaled by 1.1 (an extra 10 % twist), the rotor
     * at 2 rad/s and each deflection rate a multiple of 1e-3 rad/s */
    for (size_t i = 0; i < nx / 2; i++) x[i] *= 1.1;
    x[0] = 0.25;
    x[nx / 2] = 2.0;
    for (size_t i = nx / 2 + 1; i < nx; i++) x[i] = (model == 2 || i == nx / 2 + 1) ? 1e-3 * (double)(i - nx / 2) : 0.0;
    double t = 0, h = 1e-5;
    for (int k = 0; k < 200; k++) {
        load_at(k, q);
        CHECK(api_fmi3SetTime(c, t) == fmi3OK);
        CHECK(api_fmi3SetFloat64(c, INPUTS, 2, q, 2) == fmi3OK);
        CHECK(api_fmi3SetContinuousStates(c, x, nx) == fmi3OK);
        CHECK(api_fmi3GetContinuousStateDerivatives(c, dx, nx) == fmi3OK);
        /* kinematics: the angles' derivatives are the speeds (x[1..8]' = x[9..16]), exactly */
        CHECK(memcmp(dx, x + nx / 2, nx / 2 * sizeof dx[0]) == 0);
        if (k % 50 == 0 || k == 199) {
            print_bits(tag, k, dx, (int)nx);
            CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 7) == fmi3OK);
            print_bits("  y", k, y, 7);
        }
        for (size_t i = 0; i < nx; i++) x[i] += h * dx[i];
        t += h;
    }
    print_bits("  x", 200, x, (int)nx);
    CHECK(api_fmi3Terminate(c) == fmi3OK);
    api_fmi3FreeInstance(c);
}

static void scenario(void) {
    for (int model = 1; model <= 2; model++) {
        for (int solver = 1; solver <= 2; solver++) {
            char tag[32];
            snprintf(tag, sizeof tag, "m%d-s%d", model, solver);
            fmi3Instance c = start(model, solver);
            double t = 0, last = 0;
            fmi3Float64 y[7], q[2], dy[7];
            for (int k = 0; k < 2000; k++) {
                load_at(k, q);
                CHECK(api_fmi3SetFloat64(c, INPUTS, 2, q, 2) == fmi3OK);
                double h = (k % 3 == 0) ? 2e-3 : 1e-3; /* a varying step size */
                step(c, t, h, &last);
                t += h;
                if (k % 50 == 49) {
                    CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 7) == fmi3OK);
                    print_bits(tag, k, y, 7);
                    const fmi3Int32 order[7] = {1, 1, 1, 1, 1, 1, 1};
                    CHECK(api_fmi3GetOutputDerivatives(c, OUTPUTS, 7, order, dy, 7) == fmi3OK);
                    print_bits("  d/dt", k, dy, 7);
                    print_bits("  t", k, &last, 1);
                }
            }
            CHECK(api_fmi3Terminate(c) == fmi3OK);
            api_fmi3FreeInstance(c);
        }
    }
    for (int model = 1; model <= 2; model++) scenario_me(model);
}

static void lifecycle(void) {
    CHECK(strcmp(api_fmi3GetVersion(), "3.0") == 0);
    CHECK(api_fmi3InstantiateCoSimulation("x", "{wrong}", "", fmi3False, fmi3False, fmi3False,
                                          fmi3False, NULL, 0, &env_tag, logger, NULL) == NULL);
    CHECK(api_fmi3InstantiateCoSimulation("x", NULL, "", fmi3False, fmi3False, fmi3False,
                                          fmi3False, NULL, 0, &env_tag, logger, NULL) == NULL);
    CHECK(api_fmi3InstantiateModelExchange("x", "{wrong}", "", fmi3False, fmi3False, &env_tag,
                                           logger) == NULL);
    CHECK(api_fmi3InstantiateScheduledExecution("x", token, "", fmi3False, fmi3False, &env_tag,
                                                logger, NULL, NULL, NULL) == NULL);
    for (int round = 0; round < 3; round++) {
        fmi3Instance c = start(2, 1);
        double t = 0;
        for (int k = 0; k < 1000; k++, t += 1e-3) step(c, t, 1e-3, NULL);
        fmi3Float64 y[7];
        CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 7) == fmi3OK);
        /* preloaded at rated load, held: the sun-shaft torque stays at Q1/i_p = 768.7e3/(1+111/23) */
        double m_static = 768.7e3 / (1.0 + 111.0 / 23.0);
        CHECK(y[3] > 0.99 * m_static && y[3] < 1.01 * m_static);
        CHECK(api_fmi3Terminate(c) == fmi3OK);
        CHECK(api_fmi3Reset(c) == fmi3OK);
        CHECK(api_fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0) == fmi3OK);
        CHECK(api_fmi3ExitInitializationMode(c) == fmi3OK);
        step(c, 0, 1e-3, NULL);
        CHECK(api_fmi3Terminate(c) == fmi3OK);
        api_fmi3FreeInstance(c);
    }
    /* two instances side by side are independent: interleaved, they agree bit for bit */
    fmi3Instance a = start(2, 1), b = start(2, 1);
    fmi3Float64 ya[7], yb[7];
    step(a, 0, 1e-2, NULL);
    step(a, 1e-2, 1e-2, NULL);
    step(b, 0, 1e-2, NULL);
    step(b, 1e-2, 1e-2, NULL);
    CHECK(api_fmi3GetFloat64(a, OUTPUTS, 7, ya, 7) == fmi3OK && api_fmi3GetFloat64(b, OUTPUTS, 7, yb, 7) == fmi3OK);
    CHECK(memcmp(ya, yb, sizeof ya) == 0);
    api_fmi3FreeInstance(a);
    api_fmi3FreeInstance(b);
    api_fmi3FreeInstance(NULL); /* allowed, does nothing */
}

static void state(void) {
    fmi3Instance c = start(2, 1);
    fmi3Float64 q[2], y[7], record[500][7];
    double t = 0;
    for (int k = 0; k < 500; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi3SetFloat64(c, INPUTS, 2, q, 2) == fmi3OK);
        step(c, t, 1e-3, NULL);
    }
    fmi3FMUState s = NULL;
    CHECK(api_fmi3GetFMUState(c, &s) == fmi3OK && s != NULL);
    size_t n = 0;
    CHECK(api_fmi3SerializedFMUStateSize(c, s, &n) == fmi3OK && n > 0);
    if (n == 0) exit(1);
    fmi3Byte *blob = malloc(n);
    if (!blob) exit(1);
    CHECK(api_fmi3SerializeFMUState(c, s, blob, n) == fmi3OK);
    printf("blob %zu bytes:", n);
    for (size_t i = 0; i < n; i++) printf("%s%02x", i % 32 ? "" : "\n", (unsigned char)blob[i]);
    printf("\n");
    double t_saved = t;
    for (int k = 500; k < 1000; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi3SetFloat64(c, INPUTS, 2, q, 2) == fmi3OK);
        step(c, t, 1e-3, NULL);
        CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, record[k - 500], 7) == fmi3OK);
    }
    /* the in-memory state set back on the same instance: the same run, bit for bit */
    CHECK(api_fmi3SetFMUState(c, s) == fmi3OK);
    t = t_saved;
    int same = 1;
    for (int k = 500; k < 1000; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi3SetFloat64(c, INPUTS, 2, q, 2) == fmi3OK);
        step(c, t, 1e-3, NULL);
        CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 7) == fmi3OK);
        same &= memcmp(y, record[k - 500], sizeof y) == 0;
    }
    CHECK(same);
    /* restore from the deserialized blob in a fresh instance: the same run, bit for bit */
    fmi3Instance d = start(2, 1);
    fmi3FMUState s2 = NULL;
    CHECK(api_fmi3DeserializeFMUState(d, blob, n, &s2) == fmi3OK && s2 != NULL);
    CHECK(api_fmi3SetFMUState(d, s2) == fmi3OK);
    t = t_saved;
    same = 1;
    for (int k = 500; k < 1000; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi3SetFloat64(d, INPUTS, 2, q, 2) == fmi3OK);
        step(d, t, 1e-3, NULL);
        CHECK(api_fmi3GetFloat64(d, OUTPUTS, 7, y, 7) == fmi3OK);
        same &= memcmp(y, record[k - 500], sizeof y) == 0;
    }
    CHECK(same);
    print_bits("replayed", 999, y, 7);
    /* a corrupted or truncated blob is rejected and leaves the state pointer NULL */
    blob[n / 2] ^= 0x55;
    fmi3FMUState s3 = NULL;
    CHECK(api_fmi3DeserializeFMUState(d, blob, n, &s3) == fmi3Error && s3 == NULL);
    CHECK(api_fmi3DeserializeFMUState(d, blob, n / 2, &s3) == fmi3Error && s3 == NULL);
    free(blob);
    CHECK(api_fmi3FreeFMUState(c, &s) == fmi3OK && s == NULL);
    CHECK(api_fmi3FreeFMUState(d, &s2) == fmi3OK && s2 == NULL);
    api_fmi3FreeInstance(c);
    api_fmi3FreeInstance(d);
}

static void misuse(void) {
    fmi3Instance c = instantiate_cs(fmi3True);
    CHECK(c != NULL);
    if (!c) return;
    fmi3Float64 y[7];
    fmi3Boolean event, terminate, early;
    fmi3Float64 reached;
    int before = messages, rejected = 0;
    fmi3FMUState saved = NULL;
    /* Every rejected call is fmi3Error and makes the instance Terminated (FMI 3.0 section
     * 2.3.1), where fmi3Terminate is refused; restoring the FMU state taken before the call
     * resumes the run. */
#define REJECTED(call) do { \
        CHECK((call) == fmi3Error); rejected++; \
        CHECK(api_fmi3Terminate(c) == fmi3Error); \
        CHECK(api_fmi3SetFMUState(c, saved) == fmi3OK); \
    } while (0)
    CHECK(api_fmi3GetFMUState(c, &saved) == fmi3OK);
    REJECTED(api_fmi3DoStep(c, 0, 1e-3, fmi3True, &event, &terminate, &early, &reached)); /* not initialized */
    CHECK(api_fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0) == fmi3OK);
    CHECK(api_fmi3ExitInitializationMode(c) == fmi3OK);
    CHECK(api_fmi3GetFMUState(c, &saved) == fmi3OK); /* overwrites the saved state */
    REJECTED(api_fmi3ExitInitializationMode(c)); /* not in Initialization Mode any more */
    const fmi3Float64 nan = strtod("nan", NULL), inf = strtod("inf", NULL);
    REJECTED(api_fmi3SetFloat64(c, INPUTS, 1, &nan, 1));
    REJECTED(api_fmi3SetFloat64(c, INPUTS, 1, &inf, 1));
    const fmi3ValueReference unknown = 9999;
    REJECTED(api_fmi3GetFloat64(c, &unknown, 1, y, 1));
    REJECTED(api_fmi3GetFloat64(c, NULL, 7, y, 7));
    REJECTED(api_fmi3GetFloat64(c, OUTPUTS, 7, NULL, 7));
    REJECTED(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 6)); /* nValues does not match the variables */
    REJECTED(api_fmi3DoStep(c, 0, -1, fmi3True, &event, &terminate, &early, &reached));
    REJECTED(api_fmi3DoStep(c, 0, nan, fmi3True, &event, &terminate, &early, &reached));
    REJECTED(api_fmi3DoStep(c, 5.0, 1e-3, fmi3True, &event, &terminate, &early, &reached)); /* not the current time */
    REJECTED(api_fmi3DoStep(c, 0, 1e-3, fmi3True, NULL, NULL, NULL, NULL)); /* NULL out-flags */
    const fmi3ValueReference model = VR_MODEL;
    const fmi3Int32 three = 3;
    REJECTED(api_fmi3SetInt32(c, &model, 1, &three, 1)); /* fixed after initialization */
    const fmi3Int32 order2[1] = {2};
    REJECTED(api_fmi3GetOutputDerivatives(c, OUTPUTS, 1, order2, y, 1)); /* beyond maxOutputDerivativeOrder */
    const fmi3Float64 seed = 1;
    REJECTED(api_fmi3GetDirectionalDerivative(c, &unknown, 1, INPUTS, 1, &seed, 1, y, 1));
    REJECTED(api_fmi3GetFMUState(c, NULL));
    REJECTED(api_fmi3SetFMUState(c, NULL));
    REJECTED(api_fmi3DeserializeFMUState(c, NULL, 10, NULL));
    CHECK(api_fmi3DoStep(NULL, 0, 1e-3, fmi3True, &event, &terminate, &early, &reached) == fmi3Error);
    CHECK(api_fmi3GetFloat64(NULL, OUTPUTS, 7, y, 7) == fmi3Error);
    /* each rejected call and each refused fmi3Terminate logged why */
    CHECK(messages >= before + 2 * rejected);
    /* restored after each, the instance steps on */
    step(c, 0, 1e-3, NULL);
    CHECK(api_fmi3GetFloat64(c, OUTPUTS, 7, y, 7) == fmi3OK);
    CHECK(api_fmi3FreeFMUState(c, &saved) == fmi3OK);
    api_fmi3FreeInstance(c);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s lifecycle|scenario|state|misuse <library> <instantiationToken>\n", argv[0]);
        return 2;
    }
    token = argv[3];
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* "\n", not "\r\n": the outputs compare with cmp */
#endif
    if (!load(argv[2])) return 2;
    const char *mode = argv[1];
    if (strcmp(mode, "lifecycle") == 0) lifecycle();
    else if (strcmp(mode, "scenario") == 0) scenario();
    else if (strcmp(mode, "state") == 0) state();
    else if (strcmp(mode, "misuse") == 0) misuse();
    else { fprintf(stderr, "unknown mode %s\n", mode); return 2; }
    fprintf(stderr, "%s: %s, %d log messages\n", mode, failures ? "FAILED" : "OK", messages);
    return failures ? 1 : 0;
}
