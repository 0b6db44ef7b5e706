#include "handwritten/asmc_step.h"
#include "step_under_test.h"

void step_handwritten(void *arg)
{
    const step_call_t *c = arg;
    hw_asmc_out_t o;
    hw_asmc_step(c->input->pose, c->input->velocity, c->input->reference, c->input->state,
                 c->parameters, &o);
    replay_output_t *out = c->output;
    out->status = 0;
    for (int i = 0; i < 2; ++i) {
        out->torque[i] = o.torque_nm[i];
        out->voltage[i] = o.voltage_v[i];
        out->surface[i] = o.surface[i];
        out->velocity_error[i] = o.velocity_error[i];
    }
    for (int i = 0; i < 4; ++i) {
        out->state_next[i] = o.state_next[i];
    }
    for (int i = 0; i < 3; ++i) {
        out->tracking_error[i] = o.tracking_error[i];
    }
    out->saturated = o.saturated;
}
