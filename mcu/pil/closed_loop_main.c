/* Closed-loop PIL: the control task on the HAL tick, the generated float
 * plant as the world, for a whole scenario. Logs every sample and computes
 * the spec's metrics (51) on target.
 *   pil_closed_loop CONFIG.bin LOG.bin */
#include <math.h>
#include <stdint.h>

#include "closed_loop_format.h"
#include "control_task.h"
#ifdef MCU_TARGET
#include "cycles.h"
#endif
#include "hal.h"
#include "hostio.h"
#include "plant_world.h"
#include "print.h"

#define LOG_CHUNK 32u

/* Kahan sums: 60 001 float additions would otherwise lose ~4 digits. */
typedef struct {
    float sum, carry;
} kahan_t;

static void kahan_add(kahan_t *k, float x)
{
    const float y = x - k->carry;
    const float t = k->sum + y;
    k->carry = (t - k->sum) - y;
    k->sum = t;
}

int app_main(int argc, char *argv[])
{
    static closed_loop_config_t cfg;
    static control_task_t task;
    static plant_world_t plant;
    static closed_loop_row_t rows[LOG_CHUNK];
    if (argc < 3) {
        print_str("usage: pil_closed_loop CONFIG.bin LOG.bin\n");
        return 64;
    }
    const int in = hostio_open_read(argv[1]);
    if (in < 0 || hostio_read(in, &cfg, sizeof cfg) != sizeof cfg ||
        cfg.magic != CLOSED_LOOP_MAGIC || cfg.version != CLOSED_LOOP_VERSION) {
        print_str("pil_closed_loop: bad config\n");
        return 65;
    }
    hostio_close(in);
    const int log = hostio_open_write(argv[2]);
    if (log < 0) {
        print_str("pil_closed_loop: cannot open log\n");
        return 65;
    }

    plant_world_init(&plant, cfg.q0, cfg.plant, cfg.dt_s, cfg.steps_per_sample);
    const hal_world_t world = plant_world_hal(&plant);
    if (control_task_init(&task, cfg.controller, cfg.initial_gamma,
                          (control_trajectory_t)cfg.trajectory) != WMR_STATUS_OK) {
        print_str("pil_closed_loop: controller init refused the parameters\n");
        return 66;
    }
    const float rate_hz = 1.0f / task.period_s;
    if (hal_init((uint32_t)(rate_hz + 0.5f), &world) != 0) {
        print_str("pil_closed_loop: rate not available\n");
        return 66;
    }

    kahan_t x_e = {0}, y_e = {0}, th_e = {0}, mse = {0}, chatter = {0};
    uint32_t pending = 0u, worst_counts = 0u;
    float final_error = 0.0f;
    for (uint32_t k = 0; k < cfg.samples; ++k) {
        hal_wait_tick();
        const float gamma[2] = {task.controller.gamma_1, task.controller.gamma_2};
        (void)control_task_step(&task);
#ifdef MCU_TARGET
        const uint32_t counts = cycles_count_in_period();
#else
        const uint32_t counts = 0u; /* no SysTick on the host */
#endif
        worst_counts = counts > worst_counts ? counts : worst_counts;

        const float *e = task.output.tracking_error;
        const float norm = sqrtf(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        kahan_add(&x_e, fabsf(e[0]));
        kahan_add(&y_e, fabsf(e[1]));
        kahan_add(&th_e, fabsf(e[2]));
        kahan_add(&mse, norm);
        kahan_add(&chatter, fabsf(task.reference[WMR_REFERENCE_V_R] - task.velocity[WMR_VELOCITY_V]));
        final_error = norm;

        closed_loop_row_t *row = &rows[pending];
        *row = (closed_loop_row_t){
            task.time_s,
            {plant.state[0], plant.state[1], plant.state[2]},
            {task.velocity[0], task.velocity[1]},
            {e[0], e[1], e[2]},
            {task.output.torque[0], task.output.torque[1]},
            {task.output.voltage[0], task.output.voltage[1]},
            {gamma[0], gamma[1]},
            (float)task.status,
        };
        if (++pending == LOG_CHUNK || k + 1u == cfg.samples) {
            (void)hostio_write(log, rows, pending * sizeof rows[0]);
            pending = 0u;
        }
    }
    hal_stop();
    hostio_close(log);

    const float n = (float)cfg.samples;
    print_kv_u32("samples", task.samples);
    print_kv_u32("faults", task.faults);
    print_kv_u32("overruns", hal_overrun_count());
    print_kv_f32("metric_x_e", x_e.sum / n);
    print_kv_f32("metric_y_e", y_e.sum / n);
    print_kv_f32("metric_theta_e", th_e.sum / n);
    print_kv_f32("metric_mse", mse.sum / n);
    print_kv_f32("metric_chatter", chatter.sum / n);
    print_kv_f32("metric_final_error", final_error);
    /* From the tick to the end of the step: wake-up, sensing, reference,
     * controller, actuation (the plant runs later, inside hal_wait_tick). */
#ifdef MCU_TARGET
    print_kv_u32("worst_sample_insn_quantised", cycles_counts_to_insn(worst_counts));
#endif
    return (task.faults == 0u && !hal_fault_overrun()) ? 0 : 1;
}
