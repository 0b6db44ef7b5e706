/* hal.h on the QEMU boards: SysTick on the board's core clock (MCU_CPU_HZ) paces the loop. */
#include "hal.h"

#include <stddef.h>

#include "cm4.h"

static const hal_world_t *s_world;
static hal_actuators_t s_held;          /* last voltages written [V] */
static float s_period_s;                /* control period [s] */
static volatile uint32_t s_ticks;       /* SysTick interrupts since hal_init */
static volatile uint32_t s_overruns;    /* periods that began while a step ran */
static volatile bool s_step_running;
static uint32_t s_last_tick;            /* tick the current/last step belongs to */
static bool s_world_started;            /* no world step before the first period */

void SysTick_Handler(void)
{
    s_ticks++;
    if (s_step_running) {
        s_overruns++;
    }
}

int hal_init(uint32_t rate_hz, const hal_world_t *world)
{
    if (rate_hz == 0u || MCU_CPU_HZ / rate_hz - 1u > SYST_MAX_RELOAD ||
        MCU_CPU_HZ % rate_hz != 0u) {
        return -1; /* a rounded period would silently change the sample time */
    }
    s_world = world;
    s_held = (hal_actuators_t){{0.0f, 0.0f}};
    s_period_s = 1.0f / (float)rate_hz;
    s_ticks = 0u;
    s_overruns = 0u;
    s_step_running = false;
    s_last_tick = 0u;
    s_world_started = false;

    SYST_CSR = 0u;
    SYST_RVR = MCU_CPU_HZ / rate_hz - 1u;
    SYST_CVR = 0u;
    SCB_SHPR3 = (SCB_SHPR3 & 0x00FFFFFFu); /* highest priority: the tick is the clock */
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
    return 0;
}

void hal_stop(void)
{
    SYST_CSR = 0u;
    s_step_running = false;
}

void hal_wait_tick(void)
{
    s_step_running = false;
    if (s_world_started && s_world != NULL && s_world->advance != NULL) {
        s_world->advance(s_world->ctx, &s_held, s_period_s);
    }
    s_world_started = true;
    /* Masked so the tick cannot land between the test and the WFI (which
     * would sleep through a whole period); WFI still wakes on it. */
    cm4_irq_disable();
    while (s_ticks == s_last_tick) {
        cm4_wfi();
        cm4_irq_enable();
        cm4_irq_disable();
    }
    const uint32_t now = s_ticks;
    if (now - s_last_tick > 1u) {
        s_overruns += now - s_last_tick - 1u; /* the world step itself was too slow */
    }
    s_last_tick = now;
    s_step_running = true;
    cm4_irq_enable();
}

void hal_read_sensors(hal_sensors_t *out)
{
    if (s_world != NULL && s_world->sense != NULL) {
        s_world->sense(s_world->ctx, out);
    } else {
        *out = (hal_sensors_t){{0.0f, 0.0f}, 0.0f, 0.0f, 0.0f};
    }
}

void hal_write_actuators(const hal_actuators_t *u) { s_held = *u; }

float hal_period_s(void) { return s_period_s; }

uint32_t hal_tick_count(void) { return s_ticks; }

bool hal_fault_overrun(void) { return s_overruns != 0u; }

uint32_t hal_overrun_count(void) { return s_overruns; }
