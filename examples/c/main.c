/* A 1 kHz control loop with the typed ASMC API and the "realistic" preset.
 *
 * The controller is what a robot's firmware runs: init once, then one
 * wmr_asmc_controller_step per sample period, applying output.voltage.  Here
 * the robot is simulated by the generated plant model (wmr_plant_rk4: the
 * nominal robot, no disturbance), and the reference is the generated straight
 * line (wmr_reference_line); a real program reads pose and velocity from its
 * sensors and writes the voltages to its motor drivers instead.
 *
 * The same source builds against either precision: wmr_real is double in
 * generated/double/ and float in generated/float/.
 *
 *   cc -std=c99 -O2 -Igenerated/double examples/c/main.c \
 *      generated/double/wmr_controller.c generated/double/wmr_asmc_controller.c \
 *      generated/double/wmr_plant_rk4.c generated/double/wmr_reference_line.c \
 *      -lm -o example_c && ./example_c
 *
 * Prints the tracking error and the largest voltage; exits 1 if a step
 * faulted or the robot did not converge onto the line. */
#include <math.h>
#include <stdio.h>

#include "wmr_asmc_controller.h"
#include "wmr_plant_rk4.h"
#include "wmr_reference_line.h"

/* 20 s at the preset's sample period (1 ms), as the line scenario. */
#define SAMPLES 20000

/* The simulated robot: the controller's nominal robot and motors. */
static void nominal_plant(const wmr_real parameters[WMR_NP_CONTROLLER],
                          wmr_real plant[WMR_NP_PLANT])
{
    int index;
    for (index = 0; index < WMR_NP_PLANT; ++index) {
        plant[index] = 0; /* no disturbance, no payload step */
    }
    plant[WMR_PLANT_PARAMETER_MASS] = parameters[WMR_CONTROLLER_PARAMETER_MASS];
    plant[WMR_PLANT_PARAMETER_INERTIA] = parameters[WMR_CONTROLLER_PARAMETER_INERTIA];
    plant[WMR_PLANT_PARAMETER_WHEEL_SEPARATION] =
        parameters[WMR_CONTROLLER_PARAMETER_WHEEL_SEPARATION];
    plant[WMR_PLANT_PARAMETER_WHEEL_RADIUS] = parameters[WMR_CONTROLLER_PARAMETER_WHEEL_RADIUS];
    plant[WMR_PLANT_PARAMETER_ARMATURE_RESISTANCE] =
        parameters[WMR_CONTROLLER_PARAMETER_ARMATURE_RESISTANCE];
    plant[WMR_PLANT_PARAMETER_TORQUE_CONSTANT] =
        parameters[WMR_CONTROLLER_PARAMETER_TORQUE_CONSTANT];
    plant[WMR_PLANT_PARAMETER_BACK_EMF_CONSTANT] =
        parameters[WMR_CONTROLLER_PARAMETER_BACK_EMF_CONSTANT];
    plant[WMR_PLANT_PARAMETER_GEAR_RATIO] = parameters[WMR_CONTROLLER_PARAMETER_GEAR_RATIO];
}

/* The reference sample at time t [s] (raw CasADi call: every pointer valid). */
static void reference_at(wmr_real t, wmr_real reference[WMR_NREF])
{
    const wmr_real *arg[wmr_reference_line_SZ_ARG];
    wmr_real *res[wmr_reference_line_SZ_RES];
    int iw[wmr_reference_line_SZ_IW + 1];
    wmr_real w[wmr_reference_line_SZ_W + 1];
    arg[0] = &t;
    res[0] = reference;
    wmr_reference_line(arg, res, iw, w, 0);
}

/* The robot after one period dt [s] with the voltages held (zero-order hold). */
static void plant_step(wmr_real state[WMR_NX_PLANT], const wmr_real voltage[WMR_NWHEELS],
                       wmr_real t, wmr_real dt, const wmr_real plant[WMR_NP_PLANT])
{
    wmr_real next[WMR_NX_PLANT];
    const wmr_real *arg[wmr_plant_rk4_SZ_ARG];
    wmr_real *res[wmr_plant_rk4_SZ_RES];
    int iw[wmr_plant_rk4_SZ_IW + 1];
    wmr_real w[wmr_plant_rk4_SZ_W + 1];
    int index;
    arg[0] = state;
    arg[1] = voltage;
    arg[2] = &t;
    arg[3] = &dt;
    arg[4] = plant;
    res[0] = next;
    wmr_plant_rk4(arg, res, iw, w, 0);
    for (index = 0; index < WMR_NX_PLANT; ++index) {
        state[index] = next[index];
    }
}

int main(void)
{
    wmr_real parameters[WMR_NP_CONTROLLER], initial_gamma[2], plant[WMR_NP_PLANT];
    wmr_real robot[WMR_NX_PLANT] = {0}; /* x, y, theta, v, w: at rest at the origin */
    wmr_real reference[WMR_NREF];
    wmr_asmc_controller controller;
    wmr_controller_output output;
    wmr_real period, largest_voltage = 0, distance;
    int sample, wheel, faults = 0;

    wmr_parameters_realistic(parameters);
    wmr_initial_gamma_realistic(initial_gamma);
    period = parameters[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD];
    nominal_plant(parameters, plant);
    if (wmr_asmc_controller_init(&controller, parameters, initial_gamma) != WMR_STATUS_OK) {
        fprintf(stderr, "example: the preset was refused\n");
        return 1;
    }
    printf("wmr-asmc %s, model %.12s..., %s build, %g Hz\n", WMR_ASMC_VERSION,
           WMR_ASMC_MODEL_HASH, sizeof(wmr_real) == sizeof(double) ? "double" : "float",
           1.0 / (double)period);

    for (sample = 0; sample < SAMPLES; ++sample) {
        const wmr_real t = (wmr_real)sample * period;
        wmr_status status;
        reference_at(t, reference);
        /* pose = robot[0..2], velocity = robot[3..4]: the plant state order */
        status = wmr_asmc_controller_step(&controller, &robot[WMR_PLANT_STATE_X],
                                          &robot[WMR_PLANT_STATE_V], reference, &output);
        if (status != WMR_STATUS_OK) {
            ++faults; /* output is all zero: the motors stop */
        }
        for (wheel = 0; wheel < WMR_NWHEELS; ++wheel) {
            const wmr_real volts = output.voltage[wheel];
            const wmr_real magnitude = volts < 0 ? -volts : volts;
            largest_voltage = magnitude > largest_voltage ? magnitude : largest_voltage;
        }
        plant_step(robot, output.voltage, t, period, plant);
    }

    /* The report is the only double arithmetic; the loop above uses wmr_real only. */
    distance = (wmr_real)hypot((double)output.tracking_error[WMR_TRACKING_ERROR_X_E],
                               (double)output.tracking_error[WMR_TRACKING_ERROR_Y_E]);
    printf("after %d samples: position error %.3g m, heading error %.3g rad, "
           "Gamma_hat (%.3g, %.3g), largest |V| %.3g V, faults %d\n",
           SAMPLES, (double)distance, (double)output.tracking_error[WMR_TRACKING_ERROR_THETA_E],
           (double)controller.gamma_1, (double)controller.gamma_2, (double)largest_voltage,
           faults);
    return faults == 0 && distance < (wmr_real)0.02 ? 0 : 1;
}
