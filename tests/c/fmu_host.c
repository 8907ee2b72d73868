/* fmu_host.c: a C host of an FMU that frees what it passed in, under AddressSanitizer
 * (tests/test_fmu_checks.py; with UndefinedBehaviorSanitizer too, tests/c/sanitize.py). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *,
                                   ...);
typedef struct {
    const fmi2CallbackLogger logger;
    void *(*const allocateMemory)(size_t, size_t);
    void (*const freeMemory)(void *);
    void (*const stepFinished)(void *, fmi2Status);
    void *const componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
    int newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    double nextEventTime;
} fmi2EventInfo;

fmi2Component fmi2Instantiate(const char *, int, const char *, const char *,
                              const fmi2CallbackFunctions *, int, int);
void fmi2FreeInstance(fmi2Component);
fmi2Status fmi2SetupExperiment(fmi2Component, int, double, double, int, double);
fmi2Status fmi2EnterInitializationMode(fmi2Component);
fmi2Status fmi2ExitInitializationMode(fmi2Component);
fmi2Status fmi2Terminate(fmi2Component);
fmi2Status fmi2Reset(fmi2Component);
fmi2Status fmi2GetReal(fmi2Component, const fmi2ValueReference *, size_t, double *);
fmi2Status fmi2SetReal(fmi2Component, const fmi2ValueReference *, size_t, const double *);
fmi2Status fmi2GetFMUstate(fmi2Component, fmi2FMUstate *);
fmi2Status fmi2SetFMUstate(fmi2Component, fmi2FMUstate);
fmi2Status fmi2FreeFMUstate(fmi2Component, fmi2FMUstate *);
fmi2Status fmi2SerializedFMUstateSize(fmi2Component, fmi2FMUstate, size_t *);
fmi2Status fmi2SerializeFMUstate(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
fmi2Status fmi2DeSerializeFMUstate(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
fmi2Status fmi2EnterEventMode(fmi2Component);
fmi2Status fmi2NewDiscreteStates(fmi2Component, fmi2EventInfo *);
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component);
fmi2Status fmi2CompletedIntegratorStep(fmi2Component, int, int *, int *);
fmi2Status fmi2SetTime(fmi2Component, double);
fmi2Status fmi2SetContinuousStates(fmi2Component, const double *, size_t);
fmi2Status fmi2GetDerivatives(fmi2Component, double *, size_t);
fmi2Status fmi2GetEventIndicators(fmi2Component, double *, size_t);
fmi2Status fmi2GetContinuousStates(fmi2Component, double *, size_t);

static int allocated, freed;

static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    char text[1024];
    va_list args;
    (void)env; (void)category;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    printf("log name=[%s] status=%d message=[%s]\n", name, (int)status, text);
}
static void *allocate(size_t n, size_t size) { ++allocated; return calloc(n, size); }
static void release(void *memory) { if (memory) ++freed; free(memory); }

static char *on_heap(const char *text) {
    char *copy = (char *)malloc(strlen(text) + 1);
    strcpy(copy, text);
    return copy;
}

#define CHECK(call, expected)                                                            \
    do {                                                                                 \
        if ((call) != (expected)) {                                                      \
            printf("FAILED line %d: %s\n", __LINE__, #call);                             \
            return 1;                                                                    \
        }                                                                                \
    } while (0)

int main(void) {
    const fmi2CallbackFunctions init = {logger, allocate, release, NULL, NULL};
    fmi2CallbackFunctions *callbacks = (fmi2CallbackFunctions *)malloc(sizeof init);
    char *name = on_heap(NAME), *guid = on_heap(GUID);
    fmi2ValueReference xr = VR_XR, ms = VR_MS, outputs[2] = {VR_BODY_ACC, VR_DER_VS};
    double value = 0.1, y[2], dx[4], z[N_Z > 0 ? N_Z : 1], x[4] = {0.01, 0.0, 0.5, 0.2};
    double nan_x[4] = {0.0, 0.0, 0.0, 0.0};
    fmi2EventInfo info;
    fmi2FMUstate state = NULL, restored = NULL;
    fmi2Byte *bytes;
    size_t size;
    int event, stop;
    fmi2Component c;

    memcpy(callbacks, &init, sizeof init);
    c = fmi2Instantiate(name, 0, guid, "", callbacks, 0, 0);
    /* what the caller owns is gone after the call: scribbled over, freed */
    memset(name, 'X', strlen(name));
    memset(guid, 'X', strlen(guid));
    memset(callbacks, 0xA5, sizeof init);
    free(name); free(guid); free(callbacks);
    CHECK(c != NULL, 1);

    CHECK(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
    CHECK(fmi2EnterInitializationMode(c), fmi2OK);
    CHECK(fmi2SetReal(c, &xr, 1, &value), fmi2OK);
    CHECK(fmi2ExitInitializationMode(c), fmi2OK);
    CHECK(fmi2NewDiscreteStates(c, &info), fmi2OK);
    CHECK(fmi2EnterContinuousTimeMode(c), fmi2OK);
    CHECK(fmi2SetTime(c, 0.01), fmi2OK);
    CHECK(fmi2SetContinuousStates(c, x, 4), fmi2OK);
    CHECK(fmi2GetDerivatives(c, dx, 4), fmi2OK);
    CHECK(fmi2GetDerivatives(c, dx, 3), fmi2Error);  /* a wrong size: logged */
    CHECK(fmi2GetEventIndicators(c, z, N_Z), fmi2OK);
    CHECK(fmi2GetReal(c, outputs, 2, y), fmi2OK);
    CHECK(fmi2CompletedIntegratorStep(c, 1, &event, &stop), fmi2OK);
    CHECK(fmi2SetReal(c, &ms, 1, &value), fmi2Error);  /* a fixed parameter: logged */

    CHECK(fmi2GetFMUstate(c, &state), fmi2OK);
    CHECK(fmi2SerializedFMUstateSize(c, state, &size), fmi2OK);
    bytes = (fmi2Byte *)malloc(size);
    CHECK(fmi2SerializeFMUstate(c, state, bytes, size), fmi2OK);
    CHECK(fmi2DeSerializeFMUstate(c, bytes, size, &restored), fmi2OK);
    free(bytes);

    nan_x[2] = NAN;  /* an evaluation error (logged): the error state */
    CHECK(fmi2SetContinuousStates(c, nan_x, 4), fmi2OK);
    CHECK(fmi2GetDerivatives(c, dx, 4), fmi2Error);
    CHECK(fmi2SetTime(c, 0.02), fmi2Error);  /* logged: not allowed in the error state */
    CHECK(fmi2SetFMUstate(c, restored), fmi2OK);  /* back to continuous-time mode */
    CHECK(fmi2GetContinuousStates(c, nan_x, 4), fmi2OK);
    CHECK(memcmp(nan_x, x, sizeof x), 0);
    CHECK(fmi2GetDerivatives(c, dx, 4), fmi2OK);
    CHECK(fmi2Reset(c), fmi2OK);  /* set on an instantiated instance: the values, then */
    CHECK(fmi2SetFMUstate(c, restored), fmi2OK);  /* initialized from them (as FMPy does) */
    CHECK(fmi2SetupExperiment(c, 0, 0.0, 0.01, 1, 1.0), fmi2OK);
    CHECK(fmi2EnterInitializationMode(c), fmi2OK);
    CHECK(fmi2ExitInitializationMode(c), fmi2OK);
    CHECK(fmi2NewDiscreteStates(c, &info), fmi2OK);
    CHECK(fmi2EnterContinuousTimeMode(c), fmi2OK);
    CHECK(fmi2GetContinuousStates(c, nan_x, 4), fmi2OK);
    CHECK(memcmp(nan_x, x, sizeof x), 0);
    CHECK(fmi2GetDerivatives(c, dx, 4), fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &state), fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &restored), fmi2OK);

    CHECK(fmi2EnterEventMode(c), fmi2OK);
    CHECK(fmi2NewDiscreteStates(c, &info), fmi2OK);
    CHECK(fmi2Terminate(c), fmi2OK);
    fmi2FreeInstance(c);
    printf("done allocated=%d freed=%d\n", allocated, freed);
    return allocated == freed && allocated > 0 ? 0 : 1;
}
