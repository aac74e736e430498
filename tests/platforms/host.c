/* A minimal FMI 2.0 Co-Simulation host, the same source for every platform
 * (dlopen on Linux, LoadLibrary on Windows), with the standard's C types
 * (fmi2FunctionTypes.h, from FMPy's copy of the standard's headers).
 *
 *   host LIBRARY GUID OP...
 *
 * runs the operations in order; test_dist.py resolves variable names to
 * value references from modelDescription.xml. Operations:
 *   inst              fmi2Instantiate (Co-Simulation, the given GUID)
 *   init              setupExperiment(t=0) and enterInitializationMode
 *   i:VR=V  r:VR=V    fmi2SetInteger / fmi2SetReal, which must return fmi2OK
 *   refuse-i:VR=V     fmi2SetInteger that must return fmi2Error with a
 *   refuse-r:VR=V     message through the logger (likewise fmi2SetReal)
 *   exit              exitInitializationMode
 *   out:VR,VR,...     the outputs printed after steps
 *   step:DT:N:EVERY   N steps of DT; prints time and outputs every EVERY steps
 *                     (step k of the run starts at k*DT, the same product on
 *                     every platform)
 *   skip:K            K steps were done before (a restored state)
 *   save:FILE         serialize the FMU state into FILE
 *   load:FILE         deserialize FILE and set it as the FMU state
 *   wrong-guid        fmi2Instantiate with a wrong GUID: must give NULL and
 *                     a message through the logger
 * Values are printed as the hexadecimal bits of the doubles (exact, and the
 * same text from every C library). Exit status 0 only if every check held. */
#define __USE_MINGW_ANSI_STDIO 1
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) {
    return (void *)GetProcAddress((HMODULE)lib, name);
}
static unsigned long load_error(void) { return GetLastError(); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
static unsigned long load_error(void) { return 0; }
#endif

static void *lib;
static fmi2Component c;
static int messages; /* logger calls since the last check */
static int refused;  /* after fmi2Error only fmi2FreeInstance (and a few others) */

static void fail(const char *what, const char *arg) {
    fprintf(stderr, "host: %s %s\n", what, arg ? arg : "");
    exit(1);
}

static void *fn(const char *name) {
    void *f = symbol(lib, name);
    if (!f) fail("missing export", name);
    return f;
}
#define FN(name) ((name##TYPE *)fn(#name))

/* The variadic logger of the standard: formats the message with its arguments. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[4096];
    va_list args;
    (void)env;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    printf("log %d %s %s: %s\n", (int)status, instance ? instance : "?",
           category ? category : "?", text);
    messages++;
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static fmi2ValueReference outputs[256];
static size_t n_outputs;

static void print_bits(double x) {
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    printf(" %016" PRIx64, bits);
}

static void print_outputs(double t) {
    double values[256];
    if (n_outputs && FN(fmi2GetReal)(c, outputs, n_outputs, values) != fmi2OK)
        fail("fmi2GetReal failed", NULL);
    printf("t");
    print_bits(t);
    for (size_t i = 0; i < n_outputs; i++) print_bits(values[i]);
    printf("\n");
}

static void parse_set(const char *arg, fmi2ValueReference *vr, double *value) {
    char *end;
    *vr = (fmi2ValueReference)strtoul(arg, &end, 10);
    if (*end != '=') fail("expected VR=VALUE:", arg);
    *value = strtod(end + 1, NULL);
}

/* Sets one value; `refused`: the call must fail with fmi2Error and a message. */
static void set(const char *arg, int integer, int refused) {
    fmi2ValueReference vr;
    double x;
    fmi2Status s;
    parse_set(arg, &vr, &x);
    messages = 0;
    if (integer) {
        fmi2Integer v = (fmi2Integer)x;
        s = FN(fmi2SetInteger)(c, &vr, 1, &v);
    } else {
        s = FN(fmi2SetReal)(c, &vr, 1, &x);
    }
    if (refused) {
        if (s != fmi2Error) fail("a refused set did not return fmi2Error:", arg);
        if (messages == 0) fail("a refused set logged no message:", arg);
        printf("refused %s\n", arg);
        refused = 1;
    } else if (s != fmi2OK) {
        fail("set failed:", arg);
    }
}

static void save(const char *file) {
    fmi2FMUstate state = NULL;
    size_t size;
    if (FN(fmi2GetFMUstate)(c, &state) != fmi2OK) fail("fmi2GetFMUstate failed", NULL);
    if (FN(fmi2SerializedFMUstateSize)(c, state, &size) != fmi2OK) fail("state size", NULL);
    char *bytes = malloc(size);
    if (FN(fmi2SerializeFMUstate)(c, state, bytes, size) != fmi2OK) fail("serialize", NULL);
    FILE *f = fopen(file, "wb");
    if (!f || fwrite(bytes, 1, size, f) != size || fclose(f) != 0) fail("write", file);
    free(bytes);
    FN(fmi2FreeFMUstate)(c, &state);
}

static void load(const char *file) {
    FILE *f = fopen(file, "rb");
    if (!f) fail("open", file);
    fseek(f, 0, SEEK_END);
    size_t size = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    char *bytes = malloc(size);
    if (fread(bytes, 1, size, f) != size) fail("read", file);
    fclose(f);
    fmi2FMUstate state = NULL;
    if (FN(fmi2DeSerializeFMUstate)(c, bytes, size, &state) != fmi2OK) fail("deserialize", file);
    if (FN(fmi2SetFMUstate)(c, state) != fmi2OK) fail("fmi2SetFMUstate failed", file);
    FN(fmi2FreeFMUstate)(c, &state);
    free(bytes);
}

int main(int argc, char **argv) {
    long done = 0; /* steps done so far */
    if (argc < 3) fail("usage: host LIBRARY GUID OP...", NULL);
    lib = open_library(argv[1]);
    if (!lib) {
#ifndef _WIN32
        fprintf(stderr, "host: %s\n", dlerror());
#endif
        fprintf(stderr, "host: cannot load %s (error %lu)\n", argv[1], load_error());
        return 1;
    }
    const char *guid = argv[2];
    printf("platform %s\n", FN(fmi2GetTypesPlatform)());
    for (int i = 3; i < argc; i++) {
        const char *op = argv[i];
        if (!strcmp(op, "inst")) {
            c = FN(fmi2Instantiate)("host", fmi2CoSimulation, guid, "file:///", &callbacks,
                                    fmi2False, fmi2False);
            if (!c) fail("fmi2Instantiate failed", NULL);
        } else if (!strcmp(op, "wrong-guid")) {
            messages = 0;
            fmi2Component w = FN(fmi2Instantiate)("host", fmi2CoSimulation,
                                                  "{00000000-0000-0000-0000-000000000000}",
                                                  "file:///", &callbacks, fmi2False, fmi2False);
            if (w) fail("an instance with a wrong GUID", NULL);
            if (messages == 0) fail("a wrong GUID logged no message", NULL);
            printf("refused wrong-guid\n");
        } else if (!strcmp(op, "init")) {
            if (FN(fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
                FN(fmi2EnterInitializationMode)(c) != fmi2OK)
                fail("initialisation failed", NULL);
        } else if (!strcmp(op, "exit")) {
            if (FN(fmi2ExitInitializationMode)(c) != fmi2OK) fail("exitInitializationMode", NULL);
        } else if (!strncmp(op, "i:", 2)) {
            set(op + 2, 1, 0);
        } else if (!strncmp(op, "r:", 2)) {
            set(op + 2, 0, 0);
        } else if (!strncmp(op, "refuse-i:", 9)) {
            set(op + 9, 1, 1);
        } else if (!strncmp(op, "refuse-r:", 9)) {
            set(op + 9, 0, 1);
        } else if (!strncmp(op, "out:", 4)) {
            const char *p = op + 4;
            n_outputs = 0;
            while (*p && n_outputs < 256) {
                char *end;
                outputs[n_outputs++] = (fmi2ValueReference)strtoul(p, &end, 10);
                p = *end == ',' ? end + 1 : end;
            }
        } else if (!strncmp(op, "step:", 5)) {
            double dt;
            long n, every;
            if (sscanf(op + 5, "%lf:%ld:%ld", &dt, &n, &every) != 3) fail("bad step", op);
            for (long k = 1; k <= n; k++, done++) {
                if (FN(fmi2DoStep)(c, (double)done * dt, dt, fmi2True) != fmi2OK)
                    fail("fmi2DoStep failed", op);
                if (k % every == 0) print_outputs((double)(done + 1) * dt);
            }
        } else if (!strncmp(op, "skip:", 5)) {
            done = strtol(op + 5, NULL, 10);
        } else if (!strncmp(op, "save:", 5)) {
            save(op + 5);
        } else if (!strncmp(op, "load:", 5)) {
            load(op + 5);
        } else {
            fail("unknown operation", op);
        }
    }
    if (c) {
        if (!refused) FN(fmi2Terminate)(c);
        FN(fmi2FreeInstance)(c);
    }
    return 0;
}
