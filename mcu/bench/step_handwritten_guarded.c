/* The hand-written guarded step (handwritten/asmc_guarded.c), timed the way
 * step_typed_core times the typed API: the recorded state is forced into the
 * caller-owned state (4 stores), then one guarded call with the parameters
 * passed in, output into caller-owned static memory. */
#include "handwritten/asmc_guarded.h"
#include "step_under_test.h"

static float s_state[HW_STATE];
static hw_guarded_out_t s_out;
static int s_status;

void step_handwritten_guarded_core(void *arg)
{
    const step_call_t *c = arg;
    s_state[0] = c->input->state[0];
    s_state[1] = c->input->state[1];
    s_state[2] = c->input->state[2];
    s_state[3] = c->input->state[3];
    s_status = hw_asmc_guarded_step(s_state, c->input->pose, c->input->velocity,
                                    c->input->reference, c->parameters, &s_out);
}

/* The hand-written input test alone, beside step_guard_only. */
void step_handwritten_guard_only(void *arg)
{
    const step_call_t *c = arg;
    s_status = hw_inputs_valid(c->input->pose, c->input->velocity, c->input->reference,
                               c->input->state, c->parameters) ? HW_STATUS_OK : -1;
}

int step_handwritten_guarded_status(void)
{
    return s_status;
}

/* The guarded hand-written step with its outputs in the replay layout, for
 * pil_replay's "handwritten_guarded" mode (traced for its cost alone). */
void step_handwritten_guarded(void *arg)
{
    const step_call_t *c = arg;
    step_handwritten_guarded_core(arg);
    replay_output_t *out = c->output;
    out->status = s_status;
    for (int i = 0; i < WMR_NWHEELS; ++i) {
        out->torque[i] = s_out.torque_nm[i];
        out->voltage[i] = s_out.voltage_v[i];
        out->surface[i] = s_out.surface[i];
        out->velocity_error[i] = s_out.velocity_error[i];
    }
    for (int i = 0; i < WMR_NZ; ++i) {
        out->state_next[i] = s_state[i];
    }
    for (int i = 0; i < WMR_NQE; ++i) {
        out->tracking_error[i] = s_out.tracking_error[i];
    }
    out->saturated = (float)s_out.saturated;
}
