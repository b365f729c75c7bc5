/* A bare C importer for scripts/robustness.sh: loads an FMU binary, instantiates and frees one
 * Co-Simulation instance and unloads the binary again, `cycles` times, as importers do that load
 * the FMU once per simulation run (fmpy's simulate_fmu). Under valgrind, heap that the binary
 * keeps only from static memory shows as lost at each dlclose.
 *   reload LIB GUID CYCLES                                                                    */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)status; (void)category;
    fprintf(stderr, "%s: %s\n", name, message);
}

int main(int argc, char **argv) {
    if (argc != 4) { fprintf(stderr, "usage: %s lib guid cycles\n", argv[0]); return 2; }
    long cycles = atol(argv[3]);
    for (long k = 0; k < cycles; k++) {
        void *so = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
        if (!so) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
        fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)dlsym(so, "fmi2Instantiate");
        fmi2FreeInstanceTYPE *free_instance = (fmi2FreeInstanceTYPE *)dlsym(so, "fmi2FreeInstance");
        if (!instantiate || !free_instance) { fprintf(stderr, "dlsym: %s\n", dlerror()); return 2; }
        fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
        fmi2Component c = instantiate("reload", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
        if (!c) { fprintf(stderr, "fmi2Instantiate failed in cycle %ld\n", k); return 1; }
        free_instance(c);
        if (dlclose(so) != 0) { fprintf(stderr, "dlclose: %s\n", dlerror()); return 1; }
    }
    printf("reload: %ld load/instantiate/free/unload cycles of %s\n", cycles, argv[1]);
    return 0;
}
