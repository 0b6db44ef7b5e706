/* The CasADi entry point wmr_asmc_step called directly (no typed wrapper,
 * no input guard): the raw cost of the generated arithmetic. */
#include "step_under_test.h"
#include "wmr_asmc_step.h"

void step_raw(void *arg)
{
    const step_call_t *c = arg;
    replay_output_t *o = c->output;
    const casadi_real *in[5] = {c->input->pose, c->input->velocity, c->input->reference,
                                c->input->state, c->parameters};
    casadi_real *res[7] = {o->torque, o->voltage, o->state_next, o->surface,
                           o->velocity_error, o->tracking_error, &o->saturated};
    o->status = wmr_asmc_step(in, res, 0, 0, 0);
}
