/* A bare FMI 2.0 importer of Gearbox.fmu for every platform: compiled with gcc against
 * binaries/linux64/Gearbox.so and with mingw-w64 against binaries/win64/Gearbox.dll (run under
 * wine), by scripts/platforms/wine-tests.sh, which compares the two runs' outputs.
 *
 *   usage: importer <mode> <path/to/Gearbox.{so,dll}> <GUID>
 *   modes: lifecycle  instantiate (bad and good), initialize, step, terminate, reset, free
 *          scenario   a fixed run of both models and both solvers; prints every output's
 *                     IEEE-754 bit pattern, so that two platforms' runs compare with cmp
 *          state      FMU state get/set and serialization: a restored state replays bit for
 *                     bit; a corrupted blob is rejected; prints the blob
 *          misuse     bad calls: fmi2Error with a log message and state Error; a restored
 *                     FMU state resumes the run
 * Exit status 0 when every check holds, 1 when one failed, 2 when the library does not load.
 * The value references are those of modelDescription.xml; the script checks them there. */
#include <stdarg.h>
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
#include "fmi2Functions.h"

static int failures = 0;
static int messages = 0;
#define CHECK(cond) do { if (!(cond)) { fprintf(stderr, "FAILED line %d: %s\n", __LINE__, #cond); failures++; } } while (0)

static int env_tag;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    messages++;
    if (env != &env_tag || !name || !category || !message || !message[0]) {
        fprintf(stderr, "logger contract violated\n");
        failures++;
    }
    (void)status;
}

/* value references (modelDescription.xml) */
enum { VR_Q1 = 1, VR_Q2 = 2, VR_MODEL = 100, VR_SOLVER = 101, VR_BETA = 102, VR_PRELOAD = 151 };
static const fmi2ValueReference OUTPUTS[7] = {10, 11, 12, 13, 14, 15, 16};
static const fmi2ValueReference INPUTS[2] = {VR_Q1, VR_Q2};

#define API(X) X(fmi2GetVersion) X(fmi2GetTypesPlatform) X(fmi2Instantiate) X(fmi2FreeInstance) \
    X(fmi2SetupExperiment) X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode)         \
    X(fmi2SetReal) X(fmi2GetReal) X(fmi2SetInteger) X(fmi2GetInteger) X(fmi2SetBoolean)          \
    X(fmi2DoStep) X(fmi2Terminate) X(fmi2Reset) X(fmi2GetFMUstate) X(fmi2SetFMUstate)            \
    X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate)                  \
    X(fmi2DeSerializeFMUstate) X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives)   \
    X(fmi2GetDirectionalDerivative)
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

static fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, &env_tag};
static const char *guid;

/* An initialized instance: model (1, 2), solver (1, 2), preloaded at rated torque. */
static fmi2Component start(int model, int solver) {
    fmi2Component c = api_fmi2Instantiate("gearbox", fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2False);
    CHECK(c != NULL);
    if (!c) exit(1);
    const fmi2ValueReference ints[2] = {VR_MODEL, VR_SOLVER};
    const fmi2Integer vals[2] = {model, solver};
    const fmi2ValueReference preload = VR_PRELOAD;
    const fmi2Boolean yes = fmi2True;
    const fmi2Real rated[2] = {768.7e3, 7957.7};
    CHECK(api_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
    CHECK(api_fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(api_fmi2SetInteger(c, ints, 2, vals) == fmi2OK);
    CHECK(api_fmi2SetBoolean(c, &preload, 1, &yes) == fmi2OK);
    CHECK(api_fmi2SetReal(c, INPUTS, 2, rated) == fmi2OK);
    CHECK(api_fmi2ExitInitializationMode(c) == fmi2OK);
    return c;
}

/* The load of step k: rated torques with slow and fast wiggles (as tests/importer.rs). */
static void load_at(int k, fmi2Real q[2]) {
    double x = (double)k;
    /* no libm: a platform's sin() may differ in the last bit; this input must not */
    double a = 0.013 * x - 6.283185307179586 * (double)(long)(0.013 * x / 6.283185307179586);
    double s = a - a * a * a / 6 + a * a * a * a * a / 120; /* a smooth, exactly reproducible wiggle */
    q[0] = 768.7e3 * (1.0 + 0.02 * s + 0.05 * ((k % 7) - 3) / 3.0);
    q[1] = 7957.7 * (1.0 + 0.01 * ((k % 11) - 5) / 5.0);
}

static void print_bits(const char *tag, int k, const fmi2Real *y, int n) {
    printf("%s %5d", tag, k);
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &y[i], sizeof b);
        printf(" %016llx", (unsigned long long)b);
    }
    printf("\n");
}

static void scenario(void) {
    for (int model = 1; model <= 2; model++) {
        for (int solver = 1; solver <= 2; solver++) {
            char tag[32];
            snprintf(tag, sizeof tag, "m%d-s%d", model, solver);
            fmi2Component c = start(model, solver);
            double t = 0;
            fmi2Real y[7], q[2], dy[7];
            for (int k = 0; k < 2000; k++) {
                load_at(k, q);
                CHECK(api_fmi2SetReal(c, INPUTS, 2, q) == fmi2OK);
                if (k % 5 == 0) { /* ramps over some steps: first-order hold */
                    const fmi2Integer one[2] = {1, 1};
                    const fmi2Real slope[2] = {2e5, -1e3};
                    CHECK(api_fmi2SetRealInputDerivatives(c, INPUTS, 2, one, slope) == fmi2OK);
                }
                double h = (k % 3 == 0) ? 2e-3 : 1e-3; /* a varying step size */
                CHECK(api_fmi2DoStep(c, t, h, fmi2True) == fmi2OK);
                t += h;
                if (k % 50 == 49) {
                    CHECK(api_fmi2GetReal(c, OUTPUTS, 7, y) == fmi2OK);
                    print_bits(tag, k, y, 7);
                    const fmi2Integer order[7] = {1, 1, 1, 1, 1, 1, 1};
                    CHECK(api_fmi2GetRealOutputDerivatives(c, OUTPUTS, 7, order, dy) == fmi2OK);
                    print_bits("  d/dt", k, dy, 7);
                }
            }
            api_fmi2FreeInstance(c);
        }
    }
}

static void lifecycle(void) {
    CHECK(strcmp(api_fmi2GetVersion(), "2.0") == 0);
    CHECK(strcmp(api_fmi2GetTypesPlatform(), "default") == 0);
    CHECK(api_fmi2Instantiate("x", (fmi2Type)7, guid, "", &callbacks, fmi2False, fmi2False) == NULL);
    CHECK(api_fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", "", &callbacks, fmi2False, fmi2False) == NULL);
    CHECK(api_fmi2Instantiate("x", fmi2CoSimulation, guid, "", NULL, fmi2False, fmi2False) == NULL);
    for (int round = 0; round < 3; round++) {
        fmi2Component c = start(2, 1);
        double t = 0;
        for (int k = 0; k < 1000; k++, t += 1e-3) CHECK(api_fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK);
        fmi2Real y[7];
        CHECK(api_fmi2GetReal(c, OUTPUTS, 7, y) == fmi2OK);
        /* preloaded at rated load, held: the sun-shaft torque stays at Q1/i_p = 768.7e3/(1+111/23) */
        double m_static = 768.7e3 / (1.0 + 111.0 / 23.0);
        CHECK(y[3] > 0.99 * m_static && y[3] < 1.01 * m_static);
        CHECK(api_fmi2Terminate(c) == fmi2OK);
        CHECK(api_fmi2Reset(c) == fmi2OK);
        CHECK(api_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
        CHECK(api_fmi2EnterInitializationMode(c) == fmi2OK);
        CHECK(api_fmi2ExitInitializationMode(c) == fmi2OK);
        CHECK(api_fmi2DoStep(c, 0, 1e-3, fmi2True) == fmi2OK);
        CHECK(api_fmi2Terminate(c) == fmi2OK);
        api_fmi2FreeInstance(c);
    }
    /* two instances side by side are independent: interleaved, they agree bit for bit */
    fmi2Component a = start(2, 1), b = start(2, 1);
    fmi2Real ya[7], yb[7];
    CHECK(api_fmi2DoStep(a, 0, 1e-2, fmi2True) == fmi2OK);
    CHECK(api_fmi2DoStep(a, 1e-2, 1e-2, fmi2True) == fmi2OK);
    CHECK(api_fmi2DoStep(b, 0, 1e-2, fmi2True) == fmi2OK);
    CHECK(api_fmi2DoStep(b, 1e-2, 1e-2, fmi2True) == fmi2OK);
    CHECK(api_fmi2GetReal(a, OUTPUTS, 7, ya) == fmi2OK && api_fmi2GetReal(b, OUTPUTS, 7, yb) == fmi2OK);
    CHECK(memcmp(ya, yb, sizeof ya) == 0);
    api_fmi2FreeInstance(a);
    api_fmi2FreeInstance(b);
    api_fmi2FreeInstance(NULL); /* allowed, does nothing */
}

static void state(void) {
    fmi2Component c = start(2, 1);
    fmi2Real q[2], y[7], record[500][7];
    double t = 0;
    for (int k = 0; k < 500; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi2SetReal(c, INPUTS, 2, q) == fmi2OK);
        CHECK(api_fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK);
    }
    fmi2FMUstate s = NULL;
    CHECK(api_fmi2GetFMUstate(c, &s) == fmi2OK && s != NULL);
    size_t n = 0;
    CHECK(api_fmi2SerializedFMUstateSize(c, s, &n) == fmi2OK && n > 0);
    fmi2Byte *blob = malloc(n);
    CHECK(api_fmi2SerializeFMUstate(c, s, blob, n) == fmi2OK);
    printf("blob %zu bytes:", n);
    for (size_t i = 0; i < n; i++) printf("%s%02x", i % 32 ? "" : "\n", (unsigned char)blob[i]);
    printf("\n");
    double t_saved = t;
    for (int k = 500; k < 1000; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi2SetReal(c, INPUTS, 2, q) == fmi2OK);
        CHECK(api_fmi2DoStep(c, t, 1e-3, fmi2True) == fmi2OK);
        CHECK(api_fmi2GetReal(c, OUTPUTS, 7, record[k - 500]) == fmi2OK);
    }
    /* restore from the deserialized blob in a fresh instance: the same run, bit for bit */
    fmi2Component d = start(2, 1);
    fmi2FMUstate s2 = NULL;
    CHECK(api_fmi2DeSerializeFMUstate(d, blob, n, &s2) == fmi2OK && s2 != NULL);
    CHECK(api_fmi2SetFMUstate(d, s2) == fmi2OK);
    t = t_saved;
    int same = 1;
    for (int k = 500; k < 1000; k++, t += 1e-3) {
        load_at(k, q);
        CHECK(api_fmi2SetReal(d, INPUTS, 2, q) == fmi2OK);
        CHECK(api_fmi2DoStep(d, t, 1e-3, fmi2True) == fmi2OK);
        CHECK(api_fmi2GetReal(d, OUTPUTS, 7, y) == fmi2OK);
        same &= memcmp(y, record[k - 500], sizeof y) == 0;
    }
    CHECK(same);
    print_bits("replayed", 999, y, 7);
    /* a corrupted blob is rejected and leaves the state pointer NULL */
    blob[n / 2] ^= 0x55;
    fmi2FMUstate s3 = NULL;
    CHECK(api_fmi2DeSerializeFMUstate(d, blob, n, &s3) == fmi2Error && s3 == NULL);
    CHECK(api_fmi2DeSerializeFMUstate(d, blob, n / 2, &s3) == fmi2Error && s3 == NULL);
    free(blob);
    CHECK(api_fmi2FreeFMUstate(c, &s) == fmi2OK && s == NULL);
    CHECK(api_fmi2FreeFMUstate(d, &s2) == fmi2OK && s2 == NULL);
    api_fmi2FreeInstance(c);
    api_fmi2FreeInstance(d);
}

static void misuse(void) {
    fmi2Component c = api_fmi2Instantiate("gearbox", fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2True);
    CHECK(c != NULL);
    if (!c) return;
    fmi2Real y[7];
    int before = messages, rejected = 0;
    fmi2FMUstate saved = NULL;
    /* Every rejected call is fmi2Error and puts the instance in state Error (FMI 2.0 section
     * 2.1.3), where `probe`, allowed before, is refused too; restoring the FMU state taken
     * before the call resumes the run. */
#define REJECTED(call, probe) do { \
        CHECK((call) == fmi2Error); rejected++; \
        CHECK((probe) == fmi2Error); \
        CHECK(api_fmi2SetFMUstate(c, saved) == fmi2OK); \
    } while (0)
#define INSTANTIATED_PROBE api_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0)
#define STEP_PROBE api_fmi2DoStep(c, 0, 1e-3, fmi2True)
    CHECK(api_fmi2GetFMUstate(c, &saved) == fmi2OK);
    REJECTED(api_fmi2DoStep(c, 0, 1e-3, fmi2True), INSTANTIATED_PROBE); /* not initialized */
    CHECK(api_fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK);
    CHECK(api_fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(api_fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(api_fmi2GetFMUstate(c, &saved) == fmi2OK); /* overwrites the saved state (section 2.1.8) */
    const fmi2Real nan = strtod("nan", NULL), inf = strtod("inf", NULL);
    REJECTED(api_fmi2SetReal(c, INPUTS, 1, &nan), STEP_PROBE);
    REJECTED(api_fmi2SetReal(c, INPUTS, 1, &inf), STEP_PROBE);
    const fmi2ValueReference unknown = 9999;
    REJECTED(api_fmi2GetReal(c, &unknown, 1, y), STEP_PROBE);
    REJECTED(api_fmi2GetReal(c, NULL, 7, y), STEP_PROBE);
    REJECTED(api_fmi2GetReal(c, OUTPUTS, 7, NULL), STEP_PROBE);
    REJECTED(api_fmi2DoStep(c, 0, -1, fmi2True), STEP_PROBE);
    REJECTED(api_fmi2DoStep(c, 0, nan, fmi2True), STEP_PROBE);
    REJECTED(api_fmi2DoStep(c, 5.0, 1e-3, fmi2True), STEP_PROBE); /* not the current time */
    const fmi2ValueReference model = VR_MODEL;
    const fmi2Integer three = 3;
    REJECTED(api_fmi2SetInteger(c, &model, 1, &three), STEP_PROBE); /* fixed after initialization */
    REJECTED(api_fmi2GetDirectionalDerivative(c, &unknown, 1, INPUTS, 1, y, y), STEP_PROBE);
    REJECTED(api_fmi2GetFMUstate(c, NULL), STEP_PROBE);
    REJECTED(api_fmi2SetFMUstate(c, NULL), STEP_PROBE);
    REJECTED(api_fmi2DeSerializeFMUstate(c, NULL, 10, NULL), STEP_PROBE);
    CHECK(api_fmi2DoStep(NULL, 0, 1e-3, fmi2True) == fmi2Error);
    CHECK(api_fmi2GetReal(NULL, OUTPUTS, 7, y) == fmi2Error);
    CHECK(messages >= before + 2 * rejected); /* each rejected call and each probe logged why */
    /* restored after each, the instance steps on */
    CHECK(api_fmi2DoStep(c, 0, 1e-3, fmi2True) == fmi2OK);
    CHECK(api_fmi2GetReal(c, OUTPUTS, 7, y) == fmi2OK);
    CHECK(api_fmi2FreeFMUstate(c, &saved) == fmi2OK);
    api_fmi2FreeInstance(c);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s lifecycle|scenario|state|misuse <library> <GUID>\n", argv[0]);
        return 2;
    }
    guid = argv[3];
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
