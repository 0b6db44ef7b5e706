/* One controller sample behind a common signature, so the bench and the
 * replay firmware can run the generated and the hand-written step alike. */
#ifndef MCU_STEP_UNDER_TEST_H
#define MCU_STEP_UNDER_TEST_H

#include "replay_format.h"

typedef struct {
    const replay_input_t *input;
    const float *parameters; /* REPLAY_PARAMETERS values */
    replay_output_t *output;
} step_call_t;

/* Signature of cycles_fn_t: arg is a step_call_t. */
void step_handwritten(void *call);
void step_generated(void *call);

#endif
