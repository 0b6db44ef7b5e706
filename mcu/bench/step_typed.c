/* The typed generated API, as firmware calls it. Replay forces the
 * recorded controller state into the caller-owned struct before each step
 * (its fields are public by design) so every sample is compared on exactly
 * the inputs the double model saw, without float drift accumulating. */
#include <string.h>

#include "step_under_test.h"
#include "wmr_asmc_controller.h"
#include "wmr_input_guard.h"

static wmr_asmc_controller s_controller;
static const float *s_parameters; /* what s_controller was initialised with */

static wmr_controller_output s_out;
static int s_status;

/* What the bench times: state forcing (4 stores) and the API call. */
void step_typed_core(void *arg)
{
    const step_call_t *c = arg;
    s_controller.integral_v = c->input->state[0];
    s_controller.integral_w = c->input->state[1];
    s_controller.gamma_1 = c->input->state[2];
    s_controller.gamma_2 = c->input->state[3];
    s_status = wmr_asmc_controller_step(&s_controller, c->input->pose, c->input->velocity,
                                        c->input->reference, &s_out);
}

/* The input guard alone (all 40 elements, parameters included, as the
 * typed step runs it every sample), to show where the typed step's time goes. */
void step_guard_only(void *arg)
{
    const step_call_t *c = arg;
    s_status = wmr_controller_check_inputs(c->input->pose, c->input->velocity,
                                           c->input->reference, c->input->state, c->parameters);
}

/* The per-sample fast test inlined in the typed step (a good sample pays
 * only this), the like-for-like partner of step_handwritten_guard_only. */
void step_typed_fast_guard_only(void *arg)
{
    const step_call_t *c = arg;
    s_status = wmr_inputs_plainly_valid(c->input->pose, c->input->velocity,
                                        c->input->reference, c->input->state, c->parameters)
                   ? WMR_STATUS_OK : -1;
}

int step_typed_status(void)
{
    return s_status;
}

void step_typed_prepare(const float *parameters, const float gamma0[2])
{
    if (s_parameters != parameters) {
        (void)wmr_asmc_controller_init(&s_controller, parameters, gamma0);
        s_parameters = parameters;
    }
}

void step_generated(void *arg)
{
    const step_call_t *c = arg;
    replay_output_t *o = c->output;
    step_typed_prepare(c->parameters, &c->input->state[2]);
    step_typed_core(arg);
    const wmr_controller_output out = s_out;
    o->status = s_status;
    memcpy(o->torque, out.torque, sizeof o->torque);
    memcpy(o->voltage, out.voltage, sizeof o->voltage);
    memcpy(o->surface, out.surface, sizeof o->surface);
    memcpy(o->velocity_error, out.velocity_error, sizeof o->velocity_error);
    memcpy(o->tracking_error, out.tracking_error, sizeof o->tracking_error);
    o->saturated = (float)out.saturated;
    o->state_next[0] = s_controller.integral_v;
    o->state_next[1] = s_controller.integral_w;
    o->state_next[2] = s_controller.gamma_1;
    o->state_next[3] = s_controller.gamma_2;
}
