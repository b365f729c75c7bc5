/* The whole communication step an importer makes, in instructions: a bare C importer dlopens the
 * FMU binary and runs N iterations of one case, so that valgrind --tool=callgrind gives the
 * instructions of a case as (total at N) - (total at 0), divided by N.
 *   usage: whole_step <path/to/Gearbox.so> <GUID> <case: step | whole> <N> <model: 1 | 2>
 *   step:  fmi2DoStep(h = 1 ms)
 *   whole: fmi2SetReal(Q1, Q2) + fmi2DoStep + fmi2GetReal of the 7 outputs
 * scripts/bench/whole_step.sh builds it and prints the figures.                               */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category;
    fprintf(stderr, "FMU: %s\n", message);
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(so, #name); if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc != 6) { fprintf(stderr, "usage: %s lib guid step|whole N model\n", argv[0]); return 2; }
    void *so = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!so) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    int whole = strcmp(argv[3], "whole") == 0;
    long n = atol(argv[4]);
    int model = atoi(argv[5]);
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal)
    LOAD(fmi2GetReal) LOAD(fmi2SetInteger) LOAD(fmi2DoStep)
    fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
    if (!c) return 2;
    const fmi2ValueReference vr_model = 100, vr_q[2] = {1, 2};
    const fmi2ValueReference vr_out[7] = {10, 11, 12, 13, 14, 15, 16};
    fmi2Real q[2] = {768.7e3, 7957.7}, y[7];
    int status = fmi2SetInteger(c, &vr_model, 1, &model);
    status |= fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    status |= fmi2EnterInitializationMode(c);
    status |= fmi2SetReal(c, vr_q, 2, q);
    status |= fmi2ExitInitializationMode(c);
    const double h = 1e-3;
    double t = 0.0, sum = 0.0;
    for (long i = 0; i < n; i++) {
        if (whole) {
            q[0] = 768.7e3 + (double)(i % 7);
            status |= fmi2SetReal(c, vr_q, 2, q);
        }
        status |= fmi2DoStep(c, t, h, fmi2True);
        t += h;
        if (whole) {
            status |= fmi2GetReal(c, vr_out, 7, y);
            sum += y[3];
        }
    }
    fmi2FreeInstance(c);
    printf("%s %ld status %d checksum %g\n", argv[3], n, status, sum);
    return status != 0;
}
