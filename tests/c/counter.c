/* Counter: a test FMU with Integer, Boolean and Real inputs and outputs, exporting the FMI 2.0 and
 * the FMI 3.0 Co-Simulation functions from one library (the test packages it under either model
 * description). Written for tests/cli/cli_typed_connections.rs; nothing else of the project uses it.
 *
 * Variables (value references): n_in 0 (Integer), b_in 1 (Boolean), x_in 2 (Real) inputs;
 * n_out 3, b_out 4, x_out 5 outputs; offset 6 (Integer parameter, start 1). After k steps:
 *   n_out = n_in + offset * k,  b_out = b_in XOR (k odd),  x_out = x_in + 0.5
 * with the inputs as set before the step (and at initialization, k = 0).
 * Functions the master does not call answer Error. */
#include <stdbool.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int n_in, b_in, n_out, b_out, offset;
    double x_in, x_out;
    long steps;
} Counter;

static void update(Counter *c) {
    c->n_out = c->n_in + c->offset * (int)c->steps;
    c->b_out = (c->b_in != 0) != (c->steps % 2 == 1);
    c->x_out = c->x_in + 0.5;
}

static Counter *make(void) {
    Counter *c = calloc(1, sizeof(Counter));
    if (c) {
        c->offset = 1;
        update(c);
    }
    return c;
}

/* 0: ok; 1: unknown value reference or wrong type. */
static int get_int(Counter *c, unsigned vr, int *v) {
    switch (vr) {
    case 0: *v = c->n_in; return 0;
    case 3: *v = c->n_out; return 0;
    case 6: *v = c->offset; return 0;
    default: return 1;
    }
}
static int set_int(Counter *c, unsigned vr, int v) {
    switch (vr) {
    case 0: c->n_in = v; return 0;
    case 6: c->offset = v; return 0;
    default: return 1;
    }
}
static int get_bool(Counter *c, unsigned vr, int *v) {
    switch (vr) {
    case 1: *v = c->b_in; return 0;
    case 4: *v = c->b_out; return 0;
    default: return 1;
    }
}
static int set_bool(Counter *c, unsigned vr, int v) {
    if (vr != 1) return 1;
    c->b_in = v != 0;
    return 0;
}
static int get_real(Counter *c, unsigned vr, double *v) {
    switch (vr) {
    case 2: *v = c->x_in; return 0;
    case 5: *v = c->x_out; return 0;
    default: return 1;
    }
}
static int set_real(Counter *c, unsigned vr, double v) {
    if (vr != 2) return 1;
    c->x_in = v;
    return 0;
}

/* ---------------- FMI 2.0 ---------------- */
typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
enum { fmi2OK = 0, fmi2Error = 3 };

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
int fmi2SetDebugLogging(fmi2Component c, int on, size_t n, const char *const cat[]) { return fmi2OK; }
fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res,
                              const void *functions, int visible, int logging) {
    if (type != 1 /* fmi2CoSimulation */ || !guid || strcmp(guid, "{c0a1e7e2-counter-test}") != 0)
        return NULL;
    return make();
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
int fmi2SetupExperiment(fmi2Component c, int tol_def, double tol, double t0, int stop_def, double stop) { return fmi2OK; }
int fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
int fmi2ExitInitializationMode(fmi2Component c) { update(c); return fmi2OK; }
int fmi2Terminate(fmi2Component c) { return fmi2OK; }
int fmi2Reset(fmi2Component c) { return fmi2Error; }
int fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double v[]) {
    for (size_t i = 0; i < n; i++) if (get_real(c, vr[i], &v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) {
    for (size_t i = 0; i < n; i++) if (get_int(c, vr[i], &v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) {
    for (size_t i = 0; i < n; i++) if (get_bool(c, vr[i], &v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *v[]) { return fmi2Error; }
int fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double v[]) {
    for (size_t i = 0; i < n; i++) if (set_real(c, vr[i], v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) {
    for (size_t i = 0; i < n; i++) if (set_int(c, vr[i], v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) {
    for (size_t i = 0; i < n; i++) if (set_bool(c, vr[i], v[i])) return fmi2Error;
    return fmi2OK;
}
int fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *const v[]) { return fmi2Error; }
int fmi2DoStep(fmi2Component c, double t, double h, int no_set_prior) {
    Counter *k = c;
    k->steps++;
    update(k);
    return fmi2OK;
}
int fmi2GetFMUstate(void) { return fmi2Error; }
int fmi2SetFMUstate(void) { return fmi2Error; }
int fmi2FreeFMUstate(void) { return fmi2Error; }
int fmi2SerializedFMUstateSize(void) { return fmi2Error; }
int fmi2SerializeFMUstate(void) { return fmi2Error; }
int fmi2DeSerializeFMUstate(void) { return fmi2Error; }
int fmi2GetDirectionalDerivative(void) { return fmi2Error; }
int fmi2SetRealInputDerivatives(void) { return fmi2Error; }
int fmi2GetRealOutputDerivatives(void) { return fmi2Error; }
int fmi2CancelStep(void) { return fmi2Error; }
int fmi2GetStatus(void) { return fmi2Error; }
int fmi2GetRealStatus(void) { return fmi2Error; }
int fmi2GetIntegerStatus(void) { return fmi2Error; }
int fmi2GetBooleanStatus(void) { return fmi2Error; }
int fmi2GetStringStatus(void) { return fmi2Error; }

/* ---------------- FMI 3.0 (Co-Simulation) ---------------- */
typedef void *fmi3Instance;
typedef unsigned int fmi3ValueReference;
enum { fmi3OK = 0, fmi3Error = 3 };

const char *fmi3GetVersion(void) { return "3.0"; }
int fmi3SetDebugLogging(fmi3Instance c, bool on, size_t n, const char *const cat[]) { return fmi3OK; }
fmi3Instance fmi3InstantiateCoSimulation(const char *name, const char *token, const char *res,
                                         bool visible, bool logging, bool event_mode,
                                         bool early_return, const fmi3ValueReference req[],
                                         size_t n_req, void *env, void *log, void *intermediate) {
    if (!token || strcmp(token, "{c0a1e7e2-counter-test}") != 0 || event_mode) return NULL;
    return make();
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
int fmi3EnterInitializationMode(fmi3Instance c, bool tol_def, double tol, double t0, bool stop_def, double stop) { return fmi3OK; }
int fmi3ExitInitializationMode(fmi3Instance c) { update(c); return fmi3OK; }
int fmi3Terminate(fmi3Instance c) { return fmi3OK; }
int fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, double v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) if (get_real(c, vr[i], &v[i])) return fmi3Error;
    return fmi3OK;
}
int fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, int v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) if (get_int(c, vr[i], &v[i])) return fmi3Error;
    return fmi3OK;
}
int fmi3GetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t n, bool v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) {
        int b;
        if (get_bool(c, vr[i], &b)) return fmi3Error;
        v[i] = b != 0;
    }
    return fmi3OK;
}
int fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const double v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) if (set_real(c, vr[i], v[i])) return fmi3Error;
    return fmi3OK;
}
int fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const int v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) if (set_int(c, vr[i], v[i])) return fmi3Error;
    return fmi3OK;
}
int fmi3SetBoolean(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const bool v[], size_t nv) {
    if (n != nv) return fmi3Error;
    for (size_t i = 0; i < n; i++) if (set_bool(c, vr[i], v[i])) return fmi3Error;
    return fmi3OK;
}
int fmi3DoStep(fmi3Instance c, double t, double h, bool no_set_prior, bool *event, bool *terminate,
               bool *early, double *last) {
    Counter *k = c;
    k->steps++;
    update(k);
    *event = false;
    *terminate = false;
    *early = false;
    *last = t + h;
    return fmi3OK;
}
int fmi3EnterStepMode(fmi3Instance c) { return fmi3OK; }

#define UNSUPPORTED(f) int f(void) { return fmi3Error; }
UNSUPPORTED(fmi3EnterEventMode) UNSUPPORTED(fmi3Reset)
UNSUPPORTED(fmi3GetFloat32) UNSUPPORTED(fmi3GetInt8) UNSUPPORTED(fmi3GetUInt8)
UNSUPPORTED(fmi3GetInt16) UNSUPPORTED(fmi3GetUInt16) UNSUPPORTED(fmi3GetUInt32)
UNSUPPORTED(fmi3GetInt64) UNSUPPORTED(fmi3GetUInt64) UNSUPPORTED(fmi3GetString)
UNSUPPORTED(fmi3GetBinary) UNSUPPORTED(fmi3GetClock) UNSUPPORTED(fmi3SetFloat32)
UNSUPPORTED(fmi3SetInt8) UNSUPPORTED(fmi3SetUInt8) UNSUPPORTED(fmi3SetInt16)
UNSUPPORTED(fmi3SetUInt16) UNSUPPORTED(fmi3SetUInt32) UNSUPPORTED(fmi3SetInt64)
UNSUPPORTED(fmi3SetUInt64) UNSUPPORTED(fmi3SetString) UNSUPPORTED(fmi3SetBinary)
UNSUPPORTED(fmi3SetClock) UNSUPPORTED(fmi3GetNumberOfVariableDependencies)
UNSUPPORTED(fmi3GetVariableDependencies) UNSUPPORTED(fmi3GetFMUState)
UNSUPPORTED(fmi3SetFMUState) UNSUPPORTED(fmi3FreeFMUState)
UNSUPPORTED(fmi3SerializedFMUStateSize) UNSUPPORTED(fmi3SerializeFMUState)
UNSUPPORTED(fmi3DeserializeFMUState) UNSUPPORTED(fmi3GetDirectionalDerivative)
UNSUPPORTED(fmi3GetAdjointDerivative) UNSUPPORTED(fmi3EnterConfigurationMode)
UNSUPPORTED(fmi3ExitConfigurationMode) UNSUPPORTED(fmi3GetIntervalDecimal)
UNSUPPORTED(fmi3GetIntervalFraction) UNSUPPORTED(fmi3GetShiftDecimal)
UNSUPPORTED(fmi3GetShiftFraction) UNSUPPORTED(fmi3SetIntervalDecimal)
UNSUPPORTED(fmi3SetIntervalFraction) UNSUPPORTED(fmi3SetShiftDecimal)
UNSUPPORTED(fmi3SetShiftFraction) UNSUPPORTED(fmi3EvaluateDiscreteStates)
UNSUPPORTED(fmi3UpdateDiscreteStates) UNSUPPORTED(fmi3GetOutputDerivatives)
