/* Adapter between the MuJoCo loop (wmr_asmc.physics, via ctypes) and the
 * generated typed controller API of one kind, selected at compile time with
 * -DWMR_KIND_SMC or -DWMR_KIND_ASMC.  It only moves numbers: the controller
 * is the generated wmr_<kind>_controller_init/step, called as firmware
 * calls it, with a caller-owned struct whose size this file reports.
 */
#include <stddef.h>

#if defined(WMR_KIND_SMC)
#include "wmr_smc_controller.h"
typedef wmr_smc_controller wmr_physics_controller;
#define WMR_PHYSICS_INIT wmr_smc_controller_init
#define WMR_PHYSICS_STEP wmr_smc_controller_step
#elif defined(WMR_KIND_ASMC)
#include "wmr_asmc_controller.h"
typedef wmr_asmc_controller wmr_physics_controller;
#define WMR_PHYSICS_INIT wmr_asmc_controller_init
#define WMR_PHYSICS_STEP wmr_asmc_controller_step
#else
#error "define WMR_KIND_SMC or WMR_KIND_ASMC"
#endif

/* Number of doubles wmr_physics_step writes to its output row. */
#define WMR_PHYSICS_OUTPUTS 14

size_t wmr_physics_controller_size(void)
{
    return sizeof(wmr_physics_controller);
}

/* initial_gamma: Gamma_hat(0) of the ASMC; the SMC's gain K is a parameter. */
int wmr_physics_init(void *controller, const double *parameters, const double *initial_gamma)
{
#if defined(WMR_KIND_SMC)
    (void)initial_gamma;
    return WMR_PHYSICS_INIT((wmr_physics_controller *)controller, parameters);
#else
    return WMR_PHYSICS_INIT((wmr_physics_controller *)controller, parameters, initial_gamma);
#endif
}

/* One controller sample.  row: torque[2], voltage[2], surface[2],
 * velocity_error[2], tracking_error[3], saturated, then Gamma_hat (or K)
 * before the step [2]. */
int wmr_physics_step(void *controller, const double *pose, const double *velocity,
                     const double *reference, double *row)
{
    wmr_physics_controller *self = (wmr_physics_controller *)controller;
    wmr_controller_output output;
    int status, i;
    row[12] = self->gamma_1;
    row[13] = self->gamma_2;
    status = WMR_PHYSICS_STEP(self, pose, velocity, reference, &output);
    for (i = 0; i < 2; ++i) {
        row[i] = output.torque[i];
        row[2 + i] = output.voltage[i];
        row[4 + i] = output.surface[i];
        row[6 + i] = output.velocity_error[i];
    }
    for (i = 0; i < 3; ++i) row[8 + i] = output.tracking_error[i];
    row[11] = (double)output.saturated;
    return status;
}
