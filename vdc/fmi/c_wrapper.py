"""The C of an exported FMU: the sampled model around the generated functions
(:mod:`vdc.fmi.model`), and the FMI 2.0 or 3.0 co-simulation API on it.

The model part is one instance struct and three operations: ``refresh`` (the outputs at the
current state with the current inputs: at a tick's start the controllers due sampled, not
committed; between ticks their held commands), ``advance`` (one plant step h: at a tick's
start the controllers' sample committed first, at its end their next measurement taken) and
the variable table (value reference → array and position). The API
parts only translate the FMI calls; functions an FMU of this kind does not offer (model
exchange, FMU states, derivatives, clocks) return an error with a message.
"""

from __future__ import annotations

import numpy as np

from vdc.fmi.model import STORAGE, FmuModel

__all__ = ["c_source"]

CORE = r"""
/* vdc FMU: @DESCRIPTION@ */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "@ID@_model.h"

#if defined(_WIN32)
#define VDC_EXPORT __declspec(dllexport)
#else
#define VDC_EXPORT __attribute__((visibility("default")))
#endif

#define N_U @N_U@
#define N_R @N_R@
#define N_X @N_X@
#define N_Y @N_Y@
#define N_P @N_P@
#define N_M @N_M@
#define N_H @N_H@
#define N_K @N_K@
#define N_MEAS @N_MEAS@
#define N_VR @N_VR@
#define HAS_CONTROLLERS @HAS_CONTROLLERS@
#define STEPS_PER_TICK @STEPS@
#define SIZE(n) ((n) > 0 ? (n) : 1)

static const double PLANT_STEP = @PLANT_STEP@;
enum { IN_U, IN_R, IN_X, IN_Y, IN_P, IN_A, IN_K };
typedef struct { int storage; int index; const char* name; } Slot;
static const Slot SLOTS[SIZE(N_VR)] = {@SLOTS@};
static const double U0[SIZE(N_U)] = {@U0@};
static const double DEFAULTS[SIZE(N_U)] = {@DEFAULTS@};
static const double R0[SIZE(N_R)] = {@R0@};
static const double X0[SIZE(N_X)] = {@X0@};
static const double M0[SIZE(N_M)] = {@M0@};
static const double H0[SIZE(N_H)] = {@H0@};
static const double K0[SIZE(N_K)] = {@K0@};
static const int MEASURED_ROWS[SIZE(N_MEAS)] = {@MEASURED@};
static const int COMMAND_ROWS[SIZE(N_H)] = {@COMMANDS@};

enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED };

typedef struct Model Model;
typedef void (*Report)(Model* model, int error, const char* message);
struct Model {
    double time;
    int phase;
    int stale;  /* the outputs must be computed again before they are read */
    double u[SIZE(N_U)], r[SIZE(N_R)], x[SIZE(N_X)], memory[SIZE(N_M)], held[SIZE(N_H)];
    double published[SIZE(N_P)], measured[SIZE(N_MEAS)], tick;
    int step_in_tick;  /* plant steps since the controllers' last sample */
    double y[SIZE(N_Y)], applied[SIZE(N_U)], published_now[SIZE(N_P)];
    double memory_now[SIZE(N_M)], held_now[SIZE(N_H)], scratch[SIZE(N_Y)], x_next[SIZE(N_X)];
    const casadi_real** arg;
    casadi_real** res;
    casadi_int* iw;
    casadi_real* w;
    Report report;
    void* environment;
    char* name;
    void* callbacks;
};

static void say(Model* model, int error, const char* format, ...) {
    char message[512];
    va_list arguments;
    va_start(arguments, format);
    vsnprintf(message, sizeof message, format, arguments);
    va_end(arguments);
    if (model->report) model->report(model, error, message);
}

typedef int (*Work)(casadi_int*, casadi_int*, casadi_int*, casadi_int*);

static void widen(Work work, casadi_int sizes[4]) {
    casadi_int found[4];
    work(&found[0], &found[1], &found[2], &found[3]);
    for (int i = 0; i < 4; ++i) if (found[i] > sizes[i]) sizes[i] = found[i];
}

static void reset_values(Model* model) {
    model->time = 0.0;
    model->tick = 0.0;
    model->step_in_tick = 0;
    memcpy(model->u, U0, sizeof model->u);
    memcpy(model->r, R0, sizeof model->r);
    memcpy(model->x, X0, sizeof model->x);
    memcpy(model->memory, M0, sizeof model->memory);
    memcpy(model->held, H0, sizeof model->held);
    memset(model->published, 0, sizeof model->published);
    memset(model->measured, 0, sizeof model->measured);
    model->stale = 1;
    model->phase = INSTANTIATED;
}

static Model* create(const char* name, Report report, void* environment) {
    Model* model = (Model*)calloc(1, sizeof(Model));
    if (!model) return NULL;
    casadi_int sizes[4] = {0, 0, 0, 0};
    widen(@ID@_step_work, sizes);
    widen(@ID@_outputs_work, sizes);
#if HAS_CONTROLLERS
    widen(@ID@_controllers_work, sizes);
#endif
    model->arg = (const casadi_real**)calloc(SIZE(sizes[0]), sizeof(casadi_real*));
    model->res = (casadi_real**)calloc(SIZE(sizes[1]), sizeof(casadi_real*));
    model->iw = (casadi_int*)calloc(SIZE(sizes[2]), sizeof(casadi_int));
    model->w = (casadi_real*)calloc(SIZE(sizes[3]), sizeof(casadi_real));
    model->name = (char*)malloc(strlen(name ? name : "vdc") + 1);
    if (!model->arg || !model->res || !model->iw || !model->w || !model->name) return NULL;
    strcpy(model->name, name ? name : "vdc");
    model->report = report;
    model->environment = environment;
    reset_values(model);
    return model;
}

static void destroy(Model* model) {
    if (!model) return;
    free(model->arg); free(model->res); free(model->iw); free(model->w); free(model->name);
    free(model);
}

static int sample_controllers(Model* model, double* memory, double* held, double* published) {
#if HAS_CONTROLLERS
    model->arg[0] = model->memory; model->arg[1] = model->held; model->arg[2] = model->published;
    model->arg[3] = model->measured; model->arg[4] = &model->tick; model->arg[5] = model->u;
    model->arg[6] = model->r;
    model->res[0] = memory; model->res[1] = held; model->res[2] = published;
    model->res[3] = model->applied;
    return @ID@_controllers(model->arg, model->res, model->iw, model->w, 0);
#else
    (void)memory; (void)held; (void)published;
    memcpy(model->applied, model->u, sizeof model->applied);
    return 0;
#endif
}

static int plant_outputs(Model* model, const double* u, double* y) {
    model->arg[0] = model->x; model->arg[1] = u;
    model->res[0] = y;
    return @ID@_outputs(model->arg, model->res, model->iw, model->w, 0);
}

static void measure(Model* model, const double* u) {
    plant_outputs(model, u, model->scratch);
    for (int i = 0; i < N_MEAS; ++i) model->measured[i] = model->scratch[MEASURED_ROWS[i]];
}

/* The plant inputs applied between ticks: the inputs, with the commands held. */
static void held_commands(Model* model) {
    memcpy(model->applied, model->u, sizeof model->applied);
    for (int i = 0; i < N_H; ++i) model->applied[COMMAND_ROWS[i]] = model->held[i];
    memcpy(model->published_now, model->published, sizeof model->published_now);
}

/* The controllers' commands at this instant: sampled (not committed) at a tick's start, else
   the ones held since. */
static int commands(Model* model) {
    if (model->step_in_tick == 0)
        return sample_controllers(model, model->memory_now, model->held_now, model->published_now);
    held_commands(model);
    return 0;
}

/* The outputs at the current state with the current inputs (nothing committed). */
static int refresh(Model* model) {
    if (!model->stale) return 0;
    if (commands(model) || plant_outputs(model, model->applied, model->y)) return 1;
    model->stale = 0;
    return 0;
}

static int all_finite(const double* values, int n) {
    for (int i = 0; i < n; ++i) if (!isfinite(values[i])) return 0;
    return 1;
}

/* One plant step h; at a tick's start the controllers' sample is committed first, at its end
   the controllers' next measurement is taken. */
static int advance(Model* model) {
    if (commands(model)) return 1;
    if (model->step_in_tick == 0) {
        memcpy(model->memory, model->memory_now, sizeof model->memory);
        memcpy(model->held, model->held_now, sizeof model->held);
        memcpy(model->published, model->published_now, sizeof model->published);
    }
    model->arg[0] = model->x; model->arg[1] = model->applied;
    model->res[0] = model->x_next; model->res[1] = NULL;
    if (@ID@_step(model->arg, model->res, model->iw, model->w, 0)) return 1;
    if (!all_finite(model->x_next, N_X)) {
        say(model, 1, "a state is not finite at t = %.6g s (the run left the model's range, "
            "or h is too long for RK4 here)", model->time + PLANT_STEP);
        return 1;
    }
    memcpy(model->x, model->x_next, sizeof model->x);
    model->step_in_tick += 1;
    if (model->step_in_tick == STEPS_PER_TICK) {
        if (HAS_CONTROLLERS) measure(model, model->applied);
        model->tick += 1.0;
        model->step_in_tick = 0;
    }
    model->time += PLANT_STEP;
    model->stale = 1;
    return 0;
}

static int enter_initialization(Model* model) {
    model->phase = INITIALIZATION;
    return 0;
}

static int exit_initialization(Model* model) {
    if (HAS_CONTROLLERS) measure(model, DEFAULTS);
    model->phase = STEPPING;
    model->stale = 1;
    return 0;
}

/* doStep over H: whole plant steps h, or an error naming h. */
static int do_step(Model* model, double start, double length) {
    if (model->phase != STEPPING) {
        say(model, 1, "doStep before the initialisation ended");
        return 1;
    }
    if (fabs(start - model->time) > 1e-9 * fmax(1.0, fabs(start))) {
        say(model, 1, "doStep from t = %.12g s, but the model is at t = %.12g s", start,
            model->time);
        return 1;
    }
    double steps = length / PLANT_STEP;
    long whole = lround(steps);
    if (whole < 1 || fabs(steps - (double)whole) > 1e-6) {
        say(model, 1, "the communication step %.12g s is not a whole multiple of the model's "
            "fixed step h = %.12g s", length, PLANT_STEP);
        return 1;
    }
    for (long i = 0; i < whole; ++i) if (advance(model)) return 1;
    model->time = start + length;  /* the master's clock, not an accumulated sum */
    return 0;
}

static int get_real(Model* model, unsigned int reference, double* value) {
    if (reference >= N_VR) {
        say(model, 1, "no variable has the value reference %u", reference);
        return 1;
    }
    Slot slot = SLOTS[reference];
    switch (slot.storage) {
        case IN_U: *value = model->u[slot.index]; return 0;
        case IN_R: *value = model->r[slot.index]; return 0;
        case IN_X: *value = model->x[slot.index]; return 0;
        case IN_K: *value = K0[slot.index]; return 0;
        default: break;
    }
    if (refresh(model)) return 1;
    switch (slot.storage) {
        case IN_Y: *value = model->y[slot.index]; return 0;
        case IN_P: *value = model->published_now[slot.index]; return 0;
        default: *value = model->applied[slot.index]; return 0;
    }
}

static int set_real(Model* model, unsigned int reference, double value) {
    if (reference >= N_VR) {
        say(model, 1, "no variable has the value reference %u", reference);
        return 1;
    }
    Slot slot = SLOTS[reference];
    switch (slot.storage) {
        case IN_U: model->u[slot.index] = value; model->stale = 1; return 0;
        case IN_R: model->r[slot.index] = value; model->stale = 1; return 0;
        case IN_X:
            if (model->phase == STEPPING || model->phase == TERMINATED) {
                say(model, 1, "%s is a state: it can be set only before the initialisation "
                    "ends (as the initial state)", slot.name);
                return 1;
            }
            model->x[slot.index] = value; model->stale = 1; return 0;
        case IN_K:
            if (value != K0[slot.index]) {
                say(model, 1, "%s is fixed at %.17g: the physics was generated with it; "
                    "export the FMU again with the value %.17g", slot.name, K0[slot.index],
                    value);
                return 1;
            }
            return 0;
        default:
            say(model, 1, "%s is an output and cannot be set", slot.name);
            return 1;
    }
}
"""

FMI2 = r"""
typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated }
    fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void*);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* The message is the logger's format (with any % doubled): loggers that do not format, as
   FMPy's, show it as it is. */
static void report2(Model* model, int error, const char* message) {
    const fmi2CallbackFunctions* callbacks = (const fmi2CallbackFunctions*)model->callbacks;
    char format[1024];
    size_t n = 0;
    for (const char* c = message; *c && n + 2 < sizeof format; ++c) {
        if (*c == '%') format[n++] = '%';
        format[n++] = *c;
    }
    format[n] = '\0';
    if (callbacks && callbacks->logger)
        callbacks->logger(callbacks->componentEnvironment, model->name,
                          error ? fmi2Error : fmi2OK, error ? "logStatusError" : "logAll",
                          format);
}

static fmi2Status status2(int failed) { return failed ? fmi2Error : fmi2OK; }

static fmi2Status unsupported2(fmi2Component c, const char* what) {
    say((Model*)c, 1, "this FMU does not offer %s", what);
    return fmi2Error;
}

VDC_EXPORT const char* fmi2GetTypesPlatform(void) { return "default"; }
VDC_EXPORT const char* fmi2GetVersion(void) { return "2.0"; }
VDC_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                          const fmi2String categories[]) {
    (void)c; (void)on; (void)n; (void)categories; return fmi2OK;
}

VDC_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                         fmi2String resources, const fmi2CallbackFunctions* f,
                                         fmi2Boolean visible, fmi2Boolean logging) {
    (void)resources; (void)visible; (void)logging;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, "@TOKEN@") != 0) {
        if (f && f->logger) f->logger(f->componentEnvironment, name, fmi2Error, "logStatusError",
                                      "a co-simulation FMU with the guid @TOKEN@ was expected");
        return NULL;
    }
    Model* model = create(name, report2, NULL);
    if (model) model->callbacks = (void*)f;
    return model;
}

VDC_EXPORT void fmi2FreeInstance(fmi2Component c) { destroy((Model*)c); }

VDC_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined,
                                          fmi2Real tolerance, fmi2Real start,
                                          fmi2Boolean stop_defined, fmi2Real stop) {
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    ((Model*)c)->time = start;
    return fmi2OK;
}

VDC_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return status2(enter_initialization((Model*)c));
}
VDC_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return status2(exit_initialization((Model*)c));
}
VDC_EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
    ((Model*)c)->phase = TERMINATED; return fmi2OK;
}
VDC_EXPORT fmi2Status fmi2Reset(fmi2Component c) { reset_values((Model*)c); return fmi2OK; }

VDC_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                  fmi2Real value[]) {
    for (size_t i = 0; i < n; ++i) if (get_real((Model*)c, vr[i], &value[i])) return fmi2Error;
    return fmi2OK;
}
VDC_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                  const fmi2Real value[]) {
    for (size_t i = 0; i < n; ++i) if (set_real((Model*)c, vr[i], value[i])) return fmi2Error;
    return fmi2OK;
}

static fmi2Status none2(fmi2Component c, size_t n) {
    if (n == 0) return fmi2OK;
    say((Model*)c, 1, "this FMU has only Real variables");
    return fmi2Error;
}
#define VDC_NONE2(T, Name) \
VDC_EXPORT fmi2Status fmi2Get##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, \
                                    T value[]) { (void)vr; (void)value; return none2(c, n); } \
VDC_EXPORT fmi2Status fmi2Set##Name(fmi2Component c, const fmi2ValueReference vr[], size_t n, \
                                    const T value[]) { (void)vr; (void)value; return none2(c, n); }
VDC_NONE2(fmi2Integer, Integer)
VDC_NONE2(fmi2Boolean, Boolean)
VDC_NONE2(fmi2String, String)

VDC_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) {
    (void)s; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) {
    (void)s; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* n) {
    (void)s; (void)n; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[],
                                            size_t n) {
    (void)s; (void)b; (void)n; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n,
                                              fmi2FMUstate* s) {
    (void)s; (void)b; (void)n; return unsupported2(c, "FMU states");
}
VDC_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
        const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz,
        const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return unsupported2(c, "directional derivatives");
}
VDC_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t n, const fmi2Integer order[],
        const fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    return n ? unsupported2(c, "input derivatives") : fmi2OK;
}
VDC_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    return n ? unsupported2(c, "output derivatives") : fmi2OK;
}
VDC_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean reset) {
    (void)reset;
    return status2(do_step((Model*)c, t, h));
}
VDC_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported2(c, "cancelling"); }
VDC_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* v) {
    (void)s; (void)v; return unsupported2(c, "asynchronous status");
}
VDC_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
    if (s == fmi2LastSuccessfulTime) { *v = ((Model*)c)->time; return fmi2OK; }
    return unsupported2(c, "this status");
}
VDC_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2Integer* v) {
    (void)s; (void)v; return unsupported2(c, "this status");
}
VDC_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2Boolean* v) {
    if (s == fmi2Terminated) { *v = 0; return fmi2OK; }
    return unsupported2(c, "this status");
}
VDC_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                                          fmi2String* v) {
    (void)s; (void)v; return unsupported2(c, "this status");
}
"""

FMI3 = r"""
typedef void* fmi3Instance;
typedef void* fmi3InstanceEnvironment;
typedef void* fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char* fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte* fmi3Binary;
typedef bool fmi3Clock;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete,
               fmi3Dependent } fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged }
    fmi3IntervalQualifier;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String,
                                       fmi3String);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64,
        fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean*, fmi3Float64*);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

#define TIME_REFERENCE N_VR

static void report3(Model* model, int error, const char* message) {
    fmi3LogMessageCallback log = (fmi3LogMessageCallback)model->callbacks;
    if (log) log(model->environment, error ? fmi3Error : fmi3OK,
                 error ? "logStatusError" : "logAll", message);
}

static fmi3Status status3(int failed) { return failed ? fmi3Error : fmi3OK; }

static fmi3Status unsupported3(fmi3Instance i, const char* what) {
    if (i) say((Model*)i, 1, "this FMU does not offer %s", what);
    return fmi3Error;
}

VDC_EXPORT const char* fmi3GetVersion(void) { return "3.0"; }
VDC_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance i, fmi3Boolean on, size_t n,
                                          const fmi3String categories[]) {
    (void)i; (void)on; (void)n; (void)categories; return fmi3OK;
}

VDC_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token,
        fmi3String resources, fmi3Boolean visible, fmi3Boolean logging,
        fmi3InstanceEnvironment environment, fmi3LogMessageCallback log) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging;
    if (log) log(environment, fmi3Error, "logStatusError",
                 "this FMU is for co-simulation only");
    return NULL;
}

VDC_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token,
        fmi3String resources, fmi3Boolean visible, fmi3Boolean logging,
        fmi3Boolean event_mode, fmi3Boolean early_return,
        const fmi3ValueReference intermediate[], size_t n_intermediate,
        fmi3InstanceEnvironment environment, fmi3LogMessageCallback log,
        fmi3IntermediateUpdateCallback update) {
    (void)resources; (void)visible; (void)logging; (void)early_return; (void)intermediate;
    (void)n_intermediate; (void)update;
    if (!token || strcmp(token, "@TOKEN@") != 0 || event_mode) {
        if (log) log(environment, fmi3Error, "logStatusError",
                     "the instantiation token @TOKEN@, without event mode, was expected");
        return NULL;
    }
    Model* model = create(name, report3, environment);
    if (model) model->callbacks = (void*)log;
    return model;
}

VDC_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String name, fmi3String token,
        fmi3String resources, fmi3Boolean visible, fmi3Boolean logging,
        fmi3InstanceEnvironment environment, fmi3LogMessageCallback log,
        fmi3ClockUpdateCallback clock, fmi3LockPreemptionCallback lock,
        fmi3UnlockPreemptionCallback unlock) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging; (void)clock;
    (void)lock; (void)unlock;
    if (log) log(environment, fmi3Error, "logStatusError",
                 "this FMU is for co-simulation only");
    return NULL;
}

VDC_EXPORT void fmi3FreeInstance(fmi3Instance i) { destroy((Model*)i); }

VDC_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance i, fmi3Boolean tolerance_defined,
        fmi3Float64 tolerance, fmi3Float64 start, fmi3Boolean stop_defined, fmi3Float64 stop) {
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    ((Model*)i)->time = start;
    return status3(enter_initialization((Model*)i));
}
VDC_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance i) {
    return status3(exit_initialization((Model*)i));
}
VDC_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance i) { return unsupported3(i, "event mode"); }
VDC_EXPORT fmi3Status fmi3Terminate(fmi3Instance i) {
    ((Model*)i)->phase = TERMINATED; return fmi3OK;
}
VDC_EXPORT fmi3Status fmi3Reset(fmi3Instance i) { reset_values((Model*)i); return fmi3OK; }

VDC_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
                                     fmi3Float64 value[], size_t n_values) {
    if (n_values < n) return unsupported3(i, "arrays");
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] == TIME_REFERENCE) { value[k] = ((Model*)i)->time; continue; }
        if (get_real((Model*)i, vr[k], &value[k])) return fmi3Error;
    }
    return fmi3OK;
}
VDC_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
                                     const fmi3Float64 value[], size_t n_values) {
    if (n_values < n) return unsupported3(i, "arrays");
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] == TIME_REFERENCE) return unsupported3(i, "setting the time");
        if (set_real((Model*)i, vr[k], value[k])) return fmi3Error;
    }
    return fmi3OK;
}

static fmi3Status none3(fmi3Instance i, size_t n) {
    if (n == 0) return fmi3OK;
    say((Model*)i, 1, "this FMU has only Float64 variables");
    return fmi3Error;
}
#define VDC_NONE(T, Name) \
VDC_EXPORT fmi3Status fmi3Get##Name(fmi3Instance i, const fmi3ValueReference vr[], size_t n, \
                                    T value[], size_t n_values) { \
    (void)vr; (void)value; (void)n_values; return none3(i, n); } \
VDC_EXPORT fmi3Status fmi3Set##Name(fmi3Instance i, const fmi3ValueReference vr[], size_t n, \
                                    const T value[], size_t n_values) { \
    (void)vr; (void)value; (void)n_values; return none3(i, n); }
VDC_NONE(fmi3Float32, Float32)
VDC_NONE(fmi3Int8, Int8)
VDC_NONE(fmi3UInt8, UInt8)
VDC_NONE(fmi3Int16, Int16)
VDC_NONE(fmi3UInt16, UInt16)
VDC_NONE(fmi3Int32, Int32)
VDC_NONE(fmi3UInt32, UInt32)
VDC_NONE(fmi3Int64, Int64)
VDC_NONE(fmi3UInt64, UInt64)
VDC_NONE(fmi3Boolean, Boolean)
VDC_NONE(fmi3String, String)

VDC_EXPORT fmi3Status fmi3GetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
        size_t sizes[], fmi3Binary value[], size_t n_values) {
    (void)vr; (void)sizes; (void)value; (void)n_values; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3SetBinary(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
        const size_t sizes[], const fmi3Binary value[], size_t n_values) {
    (void)vr; (void)sizes; (void)value; (void)n_values; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3GetClock(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
                                   fmi3Clock value[]) {
    (void)vr; (void)value; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3SetClock(fmi3Instance i, const fmi3ValueReference vr[], size_t n,
                                   const fmi3Clock value[]) {
    (void)vr; (void)value; return none3(i, n);
}

VDC_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance i,
        fmi3ValueReference vr, size_t* n) {
    (void)vr; (void)n; return unsupported3(i, "variable dependencies");
}
VDC_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance i, fmi3ValueReference dependent,
        size_t element[], fmi3ValueReference independent[], size_t independent_element[],
        fmi3DependencyKind kind[], size_t n) {
    (void)dependent; (void)element; (void)independent; (void)independent_element; (void)kind;
    (void)n; return unsupported3(i, "variable dependencies");
}
VDC_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance i, fmi3FMUState* s) {
    (void)s; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance i, fmi3FMUState s) {
    (void)s; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance i, fmi3FMUState* s) {
    (void)s; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance i, fmi3FMUState s, size_t* n) {
    (void)s; (void)n; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance i, fmi3FMUState s, fmi3Byte b[],
                                            size_t n) {
    (void)s; (void)b; (void)n; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance i, const fmi3Byte b[], size_t n,
                                              fmi3FMUState* s) {
    (void)s; (void)b; (void)n; return unsupported3(i, "FMU states");
}
VDC_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance i,
        const fmi3ValueReference unknowns[], size_t n_unknowns,
        const fmi3ValueReference knowns[], size_t n_knowns, const fmi3Float64 seed[],
        size_t n_seed, fmi3Float64 sensitivity[], size_t n_sensitivity) {
    (void)unknowns; (void)n_unknowns; (void)knowns; (void)n_knowns; (void)seed; (void)n_seed;
    (void)sensitivity; (void)n_sensitivity; return unsupported3(i, "directional derivatives");
}
VDC_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance i,
        const fmi3ValueReference unknowns[], size_t n_unknowns,
        const fmi3ValueReference knowns[], size_t n_knowns, const fmi3Float64 seed[],
        size_t n_seed, fmi3Float64 sensitivity[], size_t n_sensitivity) {
    (void)unknowns; (void)n_unknowns; (void)knowns; (void)n_knowns; (void)seed; (void)n_seed;
    (void)sensitivity; (void)n_sensitivity; return unsupported3(i, "adjoint derivatives");
}
VDC_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance i) {
    return unsupported3(i, "structural parameters");
}
VDC_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance i) {
    return unsupported3(i, "structural parameters");
}
VDC_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, fmi3Float64 interval[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)interval; (void)q; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, fmi3UInt64 counter[], fmi3UInt64 resolution[], fmi3IntervalQualifier q[]) {
    (void)vr; (void)counter; (void)resolution; (void)q; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, fmi3Float64 shift[]) { (void)vr; (void)shift; return none3(i, n); }
VDC_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, fmi3UInt64 counter[], fmi3UInt64 resolution[]) {
    (void)vr; (void)counter; (void)resolution; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, const fmi3Float64 interval[]) { (void)vr; (void)interval; return none3(i, n); }
VDC_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, const fmi3UInt64 counter[], const fmi3UInt64 resolution[]) {
    (void)vr; (void)counter; (void)resolution; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, const fmi3Float64 shift[]) { (void)vr; (void)shift; return none3(i, n); }
VDC_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, const fmi3UInt64 counter[], const fmi3UInt64 resolution[]) {
    (void)vr; (void)counter; (void)resolution; return none3(i, n);
}
VDC_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance i) {
    return unsupported3(i, "discrete states");
}
VDC_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance i, fmi3Boolean* update,
        fmi3Boolean* nominals, fmi3Boolean* values, fmi3Boolean* terminate,
        fmi3Boolean* next_defined, fmi3Float64* next) {
    (void)update; (void)nominals; (void)values; (void)terminate; (void)next_defined; (void)next;
    return unsupported3(i, "discrete states");
}
VDC_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance i) {
    return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance i, fmi3Boolean no_set,
        fmi3Boolean* enter_event, fmi3Boolean* terminate) {
    (void)no_set; (void)enter_event; (void)terminate; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3SetTime(fmi3Instance i, fmi3Float64 t) {
    (void)t; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance i, const fmi3Float64 x[], size_t n) {
    (void)x; (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance i, fmi3Float64 d[],
                                                        size_t n) {
    (void)d; (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance i, fmi3Float64 e[], size_t n) {
    (void)e; (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance i, fmi3Float64 x[], size_t n) {
    (void)x; (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance i, fmi3Float64 x[],
                                                        size_t n) {
    (void)x; (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance i, size_t* n) {
    (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance i, size_t* n) {
    (void)n; return unsupported3(i, "model exchange");
}
VDC_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance i) { (void)i; return fmi3OK; }
VDC_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance i, const fmi3ValueReference vr[],
        size_t n, const fmi3Int32 order[], fmi3Float64 value[], size_t n_values) {
    (void)vr; (void)order; (void)value; (void)n_values;
    return n ? unsupported3(i, "output derivatives") : fmi3OK;
}
VDC_EXPORT fmi3Status fmi3DoStep(fmi3Instance i, fmi3Float64 t, fmi3Float64 h,
        fmi3Boolean no_set_prior, fmi3Boolean* event_needed, fmi3Boolean* terminate,
        fmi3Boolean* early_return, fmi3Float64* last_time) {
    (void)no_set_prior;
    int failed = do_step((Model*)i, t, h);
    if (event_needed) *event_needed = false;
    if (terminate) *terminate = false;
    if (early_return) *early_return = false;
    if (last_time) *last_time = ((Model*)i)->time;
    return status3(failed);
}
VDC_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance i, fmi3ValueReference clock,
                                                 fmi3Float64 t) {
    (void)clock; (void)t; return unsupported3(i, "scheduled execution");
}
"""

STORAGE_NAMES = dict(zip(STORAGE, ("IN_U", "IN_R", "IN_X", "IN_Y", "IN_P", "IN_A", "IN_K"),
                         strict=True))


def _numbers(values) -> str:
    values = np.asarray(values, dtype=float).ravel()
    return ", ".join(repr(float(v)) for v in values) if values.size else "0"


def _text(value: str) -> str:
    return value.replace("\\", "\\\\").replace('"', '\\"')


def c_source(model: FmuModel, version: str, token: str) -> str:
    """The FMU's C: the sampled model and the API of FMI ``version``.

    Parameters
    ----------
    model : FmuModel
        The FMU's content.
    version : str
        ``"2.0"`` or ``"3.0"``.
    token : str
        The guid (2.0) or instantiation token (3.0) the model description states.
    """
    slots = ", ".join(f'{{{STORAGE_NAMES[v.storage]}, {v.index}, "{_text(v.name)}"}}'
                      for v in model.variables) or "{0, 0, \"\"}"
    parameters = [v.start for v in model.variables if v.storage == "k"]
    replacements = {
        "@DESCRIPTION@": model.description.replace("*/", "* /"), "@ID@": model.identifier,
        "@N_U@": str(model.initial["u"].size), "@N_R@": str(model.initial["r"].size),
        "@N_X@": str(model.initial["x"].size), "@N_Y@": str(model.size("y")),
        "@N_P@": str(model.initial["published"].size),
        "@N_M@": str(model.initial["memory"].size), "@N_H@": str(model.initial["held"].size),
        "@N_K@": str(len(parameters)), "@N_MEAS@": str(len(model.measured_rows)),
        "@N_VR@": str(len(model.variables)),
        "@HAS_CONTROLLERS@": "1" if model.has_controllers else "0",
        "@STEPS@": str(model.steps_per_tick), "@PLANT_STEP@": repr(model.plant_step),
        "@SLOTS@": slots,
        "@COMMANDS@": ", ".join(map(str, model.command_rows)) or "0",
        "@U0@": _numbers(model.initial["u"]), "@DEFAULTS@": _numbers(model.initial["defaults"]),
        "@R0@": _numbers(model.initial["r"]), "@X0@": _numbers(model.initial["x"]),
        "@M0@": _numbers(model.initial["memory"]), "@H0@": _numbers(model.initial["held"]),
        "@K0@": _numbers(parameters),
        "@MEASURED@": ", ".join(map(str, model.measured_rows)) or "0",
        "@TOKEN@": _text(token),
    }
    text = CORE + (FMI2 if version == "2.0" else FMI3)
    for key, value in replacements.items():
        text = text.replace(key, value)
    return text
