/* Phase-1 demo: a float PI speed loop per wheel on a first-order motor
 * model, paced by the HAL tick. Exercises the whole chain (FPU enable,
 * SysTick, world stepping, overrun flag, stack paint, exit status) before
 * the real controller exists.
 *
 * Arguments: "overrun" stalls one step past its period to show the fault. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "hal.h"
#include "print.h"
#ifdef MCU_TARGET
#include "cycles.h"
#endif

enum { EXIT_PASS = 0, EXIT_TRACKING = 1, EXIT_OVERRUN = 2 };

#define DEMO_TICKS 2000u /* 2 s at 1 kHz: > 10 time constants */

/* First-order wheel: T dw/dt = -w + K V, integrated exactly over a period. */
typedef struct {
    float gain_rad_s_per_v[HAL_WHEELS]; /* K [rad/s/V] */
    float tau_s[HAL_WHEELS];            /* T [s] */
    float speed_rad_s[HAL_WHEELS];      /* w [rad/s] */
} wheel_plant_t;

static void plant_sense(void *ctx, hal_sensors_t *out)
{
    const wheel_plant_t *p = ctx;
    *out = (hal_sensors_t){{p->speed_rad_s[0], p->speed_rad_s[1]}, 0.0f, 0.0f, 0.0f};
}

static void plant_advance(void *ctx, const hal_actuators_t *u, float dt_s)
{
    wheel_plant_t *p = ctx;
    for (int i = 0; i < HAL_WHEELS; ++i) {
        const float target = p->gain_rad_s_per_v[i] * u->voltage_v[i];
        p->speed_rad_s[i] += (target - p->speed_rad_s[i]) * (1.0f - expf(-dt_s / p->tau_s[i]));
    }
}

typedef struct {
    float kp_v_per_rad_s;          /* [V/(rad/s)] */
    float ki_v_per_rad;            /* [V/rad] */
    float v_max_v;                 /* driver limit [V] */
    float integral_rad[HAL_WHEELS]; /* integral of the speed error [rad] */
} pi_t;

/* Conditional integration: the integral only moves when the output is not
 * pushing further into the limit, so a long saturation cannot wind it up. */
static float pi_step(pi_t *c, int i, float error_rad_s, float dt_s)
{
    const float candidate = c->integral_rad[i] + error_rad_s * dt_s;
    float u = c->kp_v_per_rad_s * error_rad_s + c->ki_v_per_rad * candidate;
    if (u > c->v_max_v) {
        u = c->v_max_v;
    } else if (u < -c->v_max_v) {
        u = -c->v_max_v;
    } else {
        c->integral_rad[i] = candidate;
    }
    return u;
}

int app_main(int argc, char *argv[])
{
    const int force_overrun = argc > 1 && strcmp(argv[1], "overrun") == 0;
    static wheel_plant_t plant = {{2.0f, 2.0f}, {0.10f, 0.15f}, {0.0f, 0.0f}};
    static pi_t pi = {0.5f, 5.0f, 12.0f, {0.0f, 0.0f}};
    const float reference_rad_s[HAL_WHEELS] = {10.0f, 5.0f};
    const hal_world_t world = {&plant, plant_sense, plant_advance};
    uint32_t worst_step_counts = 0u;

    if (hal_init(HAL_DEFAULT_RATE_HZ, &world) != 0) {
        print_str("hal_init failed\n");
        return EXIT_TRACKING;
    }
    hal_sensors_t sensors = {{0.0f, 0.0f}, 0.0f, 0.0f, 0.0f};
    for (uint32_t k = 0; k < DEMO_TICKS; ++k) {
        hal_wait_tick();
        hal_read_sensors(&sensors);
        hal_actuators_t u;
        for (int i = 0; i < HAL_WHEELS; ++i) {
            u.voltage_v[i] = pi_step(&pi, i, reference_rad_s[i] - sensors.wheel_speed_rad_s[i],
                                     hal_period_s());
        }
        hal_write_actuators(&u);
        if (force_overrun && k == 100u) {
            /* ~1.2e6 instructions: longer than one 1 ms period (1e6 at shift 0). */
            for (volatile uint32_t spin = 0; spin < 300000u; ++spin) {
            }
        }
#ifdef MCU_TARGET
        const uint32_t counts = cycles_count_in_period();
        if (counts > worst_step_counts) {
            worst_step_counts = counts;
        }
#endif
        if (k % 500u == 0u || k == DEMO_TICKS - 1u) {
            print_str("tick=");
            print_u32(k);
            print_str(" w_r=");
            print_f32(sensors.wheel_speed_rad_s[0]);
            print_str(" w_l=");
            print_f32(sensors.wheel_speed_rad_s[1]);
            print_str(" v_r=");
            print_f32(u.voltage_v[0]);
            print_str(" v_l=");
            print_f32(u.voltage_v[1]);
            print_str("\n");
        }
    }
    hal_stop();

    float worst_error_rad_s = 0.0f;
    for (int i = 0; i < HAL_WHEELS; ++i) {
        const float e = fabsf(reference_rad_s[i] - sensors.wheel_speed_rad_s[i]);
        worst_error_rad_s = (e > worst_error_rad_s || e != e) ? e : worst_error_rad_s;
    }
    print_kv_u32("ticks", hal_tick_count());
    print_kv_u32("overruns", hal_overrun_count());
    print_kv_f32("final_error_rad_s", worst_error_rad_s);
#ifdef MCU_TARGET
    /* Includes sensing and printing on the ticks that print. */
    print_kv_u32("worst_step_insn_quantised", cycles_counts_to_insn(worst_step_counts));
#else
    (void)worst_step_counts;
#endif

    if (hal_fault_overrun()) {
        print_str("VERDICT FAIL overrun\n");
        return EXIT_OVERRUN;
    }
    if (!(worst_error_rad_s < 0.01f)) {
        print_str("VERDICT FAIL tracking\n");
        return EXIT_TRACKING;
    }
    print_str("VERDICT PASS\n");
    return EXIT_PASS;
}
