/* Thin C simulator: the rollout of sim/simulate.py on the generated C only.
 *
 *   wmr_sim INPUT [--csv PATH] [--binary PATH] [--final PATH] [--metrics-only] [--seed N]
 *
 * INPUT is written by sim/c_simulator.py (Python stays the one validator of
 * configurations); see read_input() for its lines.  Both modes follow
 * sim/simulate.py operation for operation, with t_k = k * (steps_per_sample * dt):
 *
 *   continuous: row from wmr_<kind>_law at t_k, then one
 *               wmr_<kind>_closed_loop_rk4 step with the reference at
 *               t_k, t_k + dt/2, t_k + dt;
 *   sampled:    wmr_<kind>_step at t_k (row and voltage), then steps_per_sample
 *               wmr_plant_rk4 steps from t_k + j*dt with the voltage held.
 *
 * Outputs: --csv the table (model.names.CSV_COLUMNS, %.17g); --binary the same
 * rows as raw native doubles; --final the plant and controller state at the
 * last row; --metrics-only (or no table output) prints the metrics of
 * sim/metrics.py as JSON on stdout.  Sensor noise (sampled mode only): the
 * controller sees pose and velocity plus N(0, sigma^2) from a seeded
 * splitmix64 generator; the plant and the table's x..w columns stay true. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sensor_noise.h"
#include "wmr_dimensions.h"
#include "wmr_asmc_closed_loop_rk4.h"
#include "wmr_asmc_law.h"
#include "wmr_asmc_step.h"
#include "wmr_plant_rk4.h"
#include "wmr_reference_eight.h"
#include "wmr_reference_line.h"
#include "wmr_smc_closed_loop_rk4.h"
#include "wmr_smc_law.h"
#include "wmr_smc_step.h"

/* iw and w below hold 8 entries; refuse to compile if a Function needs more. */
#define WORK_FITS(name) typedef char name##_work_fits[(name##_SZ_IW <= 8 && name##_SZ_W <= 8) ? 1 : -1];
WORK_FITS(wmr_asmc_closed_loop_rk4)
WORK_FITS(wmr_asmc_law)
WORK_FITS(wmr_asmc_step)
WORK_FITS(wmr_smc_closed_loop_rk4)
WORK_FITS(wmr_smc_law)
WORK_FITS(wmr_smc_step)
WORK_FITS(wmr_plant_rk4)
WORK_FITS(wmr_reference_eight)
WORK_FITS(wmr_reference_line)

typedef int (*casadi_entry)(const double **arg, double **res, int *iw, double *w, int mem);

typedef struct {
    char controller[16], trajectory[16], mode[16];
    double dt;
    long steps_per_sample, samples;
    double controller_parameters[WMR_NP_CONTROLLER];
    double plant_parameters[WMR_NP_PLANT];
    double initial_state[WMR_NX_PLANT + WMR_NZ];
    unsigned long long noise_seed;
    double noise_std[WMR_NX_PLANT];
} simulation_input;

/* Streaming form of sim/metrics.py tracking_metrics. */
typedef struct {
    double x_e, y_e, theta_e, norm, square, chatter, torque_variation, voltage_variation;
    double first_t, last_t, final_norm, previous[4];
    long rows;
} metrics;

static int fail(const char *message, const char *detail)
{
    fprintf(stderr, "wmr_sim: %s%s\n", message, detail ? detail : "");
    return 2;
}

static int read_key(FILE *file, const char *key)
{
    char word[64];
    if (fscanf(file, "%63s", word) != 1 || strcmp(word, key) != 0) {
        fprintf(stderr, "wmr_sim: input: expected key '%s'\n", key);
        return 0;
    }
    return 1;
}

static int read_doubles(FILE *file, const char *key, double *values, int count)
{
    int i;
    if (!read_key(file, key)) return 0;
    for (i = 0; i < count; ++i) {
        if (fscanf(file, "%lf", &values[i]) != 1) {
            fprintf(stderr, "wmr_sim: input: '%s' needs %d numbers\n", key, count);
            return 0;
        }
    }
    return 1;
}

/* Lines, in this order: controller, trajectory, mode, dt, steps_per_sample,
 * samples, controller_parameters (24), plant_parameters (12),
 * initial_state (9: plant then controller), noise_seed, noise_std (5). */
static int read_input(const char *path, simulation_input *input)
{
    FILE *file = fopen(path, "r");
    int ok;
    if (!file) return 0;
    ok = read_key(file, "controller") && fscanf(file, "%15s", input->controller) == 1 &&
         read_key(file, "trajectory") && fscanf(file, "%15s", input->trajectory) == 1 &&
         read_key(file, "mode") && fscanf(file, "%15s", input->mode) == 1 &&
         read_doubles(file, "dt", &input->dt, 1) &&
         read_key(file, "steps_per_sample") && fscanf(file, "%ld", &input->steps_per_sample) == 1 &&
         read_key(file, "samples") && fscanf(file, "%ld", &input->samples) == 1 &&
         read_doubles(file, "controller_parameters", input->controller_parameters, WMR_NP_CONTROLLER) &&
         read_doubles(file, "plant_parameters", input->plant_parameters, WMR_NP_PLANT) &&
         read_doubles(file, "initial_state", input->initial_state, WMR_NX_PLANT + WMR_NZ) &&
         read_key(file, "noise_seed") && fscanf(file, "%llu", &input->noise_seed) == 1 &&
         read_doubles(file, "noise_std", input->noise_std, WMR_NX_PLANT);
    fclose(file);
    return ok;
}

/* numpy: mod(a + pi, 2 pi) - pi, with -pi mapped to pi (sim/metrics.py wrap_angle). */
static double wrap(double angle)
{
    const double pi = 3.141592653589793, two_pi = 6.283185307179586;
    double r = fmod(angle + pi, two_pi);
    if (r != 0 && r < 0) r += two_pi;
    r -= pi;
    return r == -pi ? pi : r;
}

static void add_row(metrics *m, const double *row)
{
    double x_e = row[WMR_CSV_X_E], y_e = row[WMR_CSV_Y_E], theta_e = wrap(row[WMR_CSV_THETA_E]);
    double norm = sqrt(x_e * x_e + y_e * y_e + theta_e * theta_e);
    if (m->rows == 0) {
        m->first_t = row[WMR_CSV_T];
    } else {
        m->torque_variation += fabs(row[WMR_CSV_TAU_R] - m->previous[0])
                             + fabs(row[WMR_CSV_TAU_L] - m->previous[1]);
        m->voltage_variation += fabs(row[WMR_CSV_VOLT_R] - m->previous[2])
                              + fabs(row[WMR_CSV_VOLT_L] - m->previous[3]);
    }
    m->previous[0] = row[WMR_CSV_TAU_R];
    m->previous[1] = row[WMR_CSV_TAU_L];
    m->previous[2] = row[WMR_CSV_VOLT_R];
    m->previous[3] = row[WMR_CSV_VOLT_L];
    m->x_e += fabs(x_e);
    m->y_e += fabs(y_e);
    m->theta_e += fabs(theta_e);
    m->norm += norm;
    m->square += norm * norm;
    m->chatter += fabs(row[WMR_CSV_V_R] - row[WMR_CSV_V]);
    m->last_t = row[WMR_CSV_T];
    m->final_norm = norm;
    m->rows += 1;
}

static void print_metrics(const metrics *m)
{
    double n = (double)m->rows;
    double duration = m->rows > 1 ? m->last_t - m->first_t : 1.0;
    printf("{\"x_e\": %.17g, \"y_e\": %.17g, \"theta_e\": %.17g, \"mse\": %.17g, "
           "\"chatter\": %.17g, \"torque_variation\": %.17g, \"voltage_variation\": %.17g, "
           "\"final_error\": %.17g, \"rms\": %.17g}\n",
           m->x_e / n, m->y_e / n, m->theta_e / n, m->norm / n, m->chatter / n,
           m->torque_variation / duration, m->voltage_variation / duration, m->final_norm,
           sqrt(m->square / n));
}

static void write_csv_row(FILE *file, const double *row)
{
    int i;
    for (i = 0; i < WMR_NCSV; ++i) {
        fprintf(file, i ? ",%.17g" : "%.17g", row[i]);
    }
    fputc('\n', file);
}

/* One CSV row (sim/simulate.py _row): t, plant, reference[0:5], q_e, e_c, s,
 * gamma, torque, voltage. */
static void make_row(double *row, double t, const double *plant, const double *reference,
                     const double *state, const double *tracking_error,
                     const double *velocity_error, const double *surface,
                     const double *torque, const double *voltage)
{
    int i;
    row[WMR_CSV_T] = t;
    for (i = 0; i < WMR_NX_PLANT; ++i) row[WMR_CSV_X + i] = plant[i];
    for (i = 0; i < 5; ++i) row[WMR_CSV_X_R + i] = reference[i];
    for (i = 0; i < WMR_NQE; ++i) row[WMR_CSV_X_E + i] = tracking_error[i];
    row[WMR_CSV_E_V] = velocity_error[0];
    row[WMR_CSV_E_W] = velocity_error[1];
    row[WMR_CSV_S1] = surface[0];
    row[WMR_CSV_S2] = surface[1];
    row[WMR_CSV_GAMMA1] = state[WMR_CONTROLLER_STATE_GAMMA_1];
    row[WMR_CSV_GAMMA2] = state[WMR_CONTROLLER_STATE_GAMMA_2];
    row[WMR_CSV_TAU_R] = torque[0];
    row[WMR_CSV_TAU_L] = torque[1];
    row[WMR_CSV_VOLT_R] = voltage[0];
    row[WMR_CSV_VOLT_L] = voltage[1];
}

/* theta_r as the spec's CSV wants it, continuous: the reference gives
 * atan2(y_r', x_r') in (-pi, pi]; a jump of more than pi between samples is
 * a branch change, undone by a whole turn (sim/simulate.py continuous_heading). */
typedef struct { double previous, offset; } heading_track;
#define HEADING_PI 3.141592653589793 /* the double nearest pi, as numpy's np.pi */

static double continue_heading(heading_track *track, double raw, int first)
{
    if (!first) {
        double step = raw - track->previous;
        if (step > HEADING_PI) track->offset += -2.0 * HEADING_PI;
        else if (step < -HEADING_PI) track->offset += 2.0 * HEADING_PI;
    }
    track->previous = raw;
    return raw + track->offset;
}

static void reference_at(casadi_entry reference, double t, double *sample)
{
    const double *arg[1];
    double *res[1];
    int iw[8];
    double w[8];
    arg[0] = &t;
    res[0] = sample;
    reference(arg, res, iw, w, 0);
}

int main(int argc, char **argv)
{
    static simulation_input input;
    const char *csv_path = NULL, *binary_path = NULL, *final_path = NULL;
    int metrics_only = 0, i, sampled, noisy = 0;
    casadi_entry law, step, closed_loop, reference;
    FILE *csv = NULL, *binary = NULL;
    double plant[WMR_NX_PLANT], state[WMR_NZ], row[WMR_NCSV];
    uint64_t random_state;
    metrics totals;
    long k, j;
    int iw[8];
    double w[8];

    if (argc < 2) {
        return fail("usage: wmr_sim INPUT [--csv PATH] [--binary PATH] [--final PATH] "
                    "[--metrics-only] [--seed N]", NULL);
    }
    if (!read_input(argv[1], &input)) return fail("cannot read input ", argv[1]);
    for (i = 2; i < argc; ++i) {
        if (strcmp(argv[i], "--metrics-only") == 0) {
            metrics_only = 1;
        } else if (i + 1 < argc && strcmp(argv[i], "--csv") == 0) {
            csv_path = argv[++i];
        } else if (i + 1 < argc && strcmp(argv[i], "--binary") == 0) {
            binary_path = argv[++i];
        } else if (i + 1 < argc && strcmp(argv[i], "--final") == 0) {
            final_path = argv[++i];
        } else if (i + 1 < argc && strcmp(argv[i], "--seed") == 0) {
            input.noise_seed = strtoull(argv[++i], NULL, 10);
        } else {
            return fail("unknown argument ", argv[i]);
        }
    }
    if (strcmp(input.controller, "asmc") == 0) {
        law = wmr_asmc_law; step = wmr_asmc_step; closed_loop = wmr_asmc_closed_loop_rk4;
    } else if (strcmp(input.controller, "smc") == 0) {
        law = wmr_smc_law; step = wmr_smc_step; closed_loop = wmr_smc_closed_loop_rk4;
    } else {
        return fail("controller must be smc or asmc, not ", input.controller);
    }
    if (strcmp(input.trajectory, "line") == 0) {
        reference = wmr_reference_line;
    } else if (strcmp(input.trajectory, "eight") == 0) {
        reference = wmr_reference_eight;
    } else {
        return fail("trajectory must be line or eight, not ", input.trajectory);
    }
    sampled = strcmp(input.mode, "sampled") == 0;
    if (!sampled && strcmp(input.mode, "continuous") != 0) {
        return fail("mode must be continuous or sampled, not ", input.mode);
    }
    for (i = 0; i < WMR_NX_PLANT; ++i) noisy |= input.noise_std[i] != 0;
    if (noisy && !sampled) return fail("sensor noise needs the sampled mode", NULL);
    if (input.samples < 1 || input.steps_per_sample < 1 || !(input.dt > 0)) {
        return fail("samples, steps_per_sample and dt must be positive", NULL);
    }
    if (csv_path && !metrics_only) {
        csv = fopen(csv_path, "w");
        if (!csv) return fail("cannot write ", csv_path);
        setvbuf(csv, NULL, _IOFBF, 1 << 20);
        fprintf(csv, "%s\n", WMR_CSV_HEADER);
    }
    if (binary_path && !metrics_only) {
        binary = fopen(binary_path, "wb");
        if (!binary) return fail("cannot write ", binary_path);
    }
    random_state = (uint64_t)input.noise_seed;
    memset(&totals, 0, sizeof totals);
    memcpy(plant, input.initial_state, sizeof plant);
    memcpy(state, input.initial_state + WMR_NX_PLANT, sizeof state);

    heading_track heading = {0.0, 0.0};
    for (k = 0; k < input.samples; ++k) {
        /* Same product as Python: k * (steps_per_sample * dt). */
        double t = (double)k * ((double)input.steps_per_sample * input.dt);
        double sample[WMR_NREF], torque[2], voltage[2], rate_or_next[WMR_NZ], surface[2];
        double velocity_error[2], tracking_error[3], saturated;
        const double *arg[16];
        double *res[16];
        double measured[WMR_NX_PLANT];
        reference_at(reference, t, sample);
        memcpy(measured, plant, sizeof measured);
        if (noisy) {
            for (i = 0; i < WMR_NX_PLANT; ++i) {
                if (input.noise_std[i] != 0) measured[i] += input.noise_std[i] * standard_normal(&random_state);
            }
        }
        arg[0] = measured; arg[1] = measured + WMR_NPOSE; arg[2] = sample; arg[3] = state;
        arg[4] = input.controller_parameters;
        res[0] = torque; res[1] = voltage; res[2] = rate_or_next; res[3] = surface;
        res[4] = velocity_error; res[5] = tracking_error; res[6] = &saturated;
        (sampled ? step : law)(arg, res, iw, w, 0);
        make_row(row, t, plant, sample, state, tracking_error, velocity_error, surface, torque,
                 voltage);
        row[WMR_CSV_THETA_R] = continue_heading(&heading, row[WMR_CSV_THETA_R], k == 0);
        add_row(&totals, row);
        if (csv) write_csv_row(csv, row);
        if (binary && fwrite(row, sizeof row[0], WMR_NCSV, binary) != WMR_NCSV)
            return fail("error writing ", binary_path);
        if (k == input.samples - 1) break;  /* the state after the last row is not reported */
        if (sampled) {
            for (j = 0; j < input.steps_per_sample; ++j) {
                double time = t + (double)j * input.dt, next[WMR_NX_PLANT];
                arg[0] = plant; arg[1] = voltage; arg[2] = &time; arg[3] = &input.dt;
                arg[4] = input.plant_parameters;
                res[0] = next;
                wmr_plant_rk4(arg, res, iw, w, 0);
                memcpy(plant, next, sizeof plant);
            }
            memcpy(state, rate_or_next, sizeof state);
        } else {
            double middle[WMR_NREF], end[WMR_NREF], plant_next[WMR_NX_PLANT], state_next[WMR_NZ];
            reference_at(reference, t + input.dt / 2, middle);
            reference_at(reference, t + input.dt, end);
            arg[0] = plant; arg[1] = state; arg[2] = sample; arg[3] = middle; arg[4] = end;
            arg[5] = &t; arg[6] = &input.dt; arg[7] = input.controller_parameters;
            arg[8] = input.plant_parameters;
            res[0] = plant_next; res[1] = state_next;
            closed_loop(arg, res, iw, w, 0);
            memcpy(plant, plant_next, sizeof plant);
            memcpy(state, state_next, sizeof state);
        }
    }
    if (csv && fclose(csv) != 0) return fail("error writing ", csv_path);
    if (binary && fclose(binary) != 0) return fail("error writing ", binary_path);
    if (final_path) {
        FILE *final = fopen(final_path, "w");
        if (!final) return fail("cannot write ", final_path);
        for (i = 0; i < WMR_NX_PLANT; ++i) fprintf(final, "%.17g\n", plant[i]);
        for (i = 0; i < WMR_NZ; ++i) fprintf(final, "%.17g\n", state[i]);
        if (fclose(final) != 0) return fail("error writing ", final_path);
    }
    if (metrics_only || (!csv_path && !binary_path)) print_metrics(&totals);
    return 0;
}
