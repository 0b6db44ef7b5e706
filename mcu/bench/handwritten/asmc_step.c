#include "asmc_step.h"

#include <math.h>

/* Parameter indices, model/names.py CONTROLLER_PARAMETERS. */
enum {
    P_MASS, P_INERTIA, P_SEPARATION, P_RADIUS, P_RA, P_KT, P_KB, P_GEAR, P_VMAX,
    P_K1, P_K2, P_K3, P_BETA, P_EPS, P_K_SW1, P_K_SW2, P_RHO1, P_RHO2,
    P_GMAX1, P_GMAX2, P_ILIM1, P_ILIM2, P_ANTIWINDUP, P_TS,
};

static float sat(float s, float eps)
{
    const float x = s / eps;
    return x > 1.0f ? 1.0f : (x < -1.0f ? -1.0f : x);
}

/* Inline comparisons, not newlib's fminf/fmaxf: on the M4 each of those is
 * a call that classifies both operands (__fpclassifyf), ~30 instructions,
 * which no embedded engineer pays for a clamp. NaN passes through (the
 * guard's output check then refuses it). */
static float clip(float value, float low, float high)
{
    return value < low ? low : (value > high ? high : value);
}

/* Rate that would push |value| past bound is zeroed (bound 0 = none). */
static float hold_inside(float rate, float value, float bound)
{
    const int outward = (value >= bound && rate > 0.0f) || (value <= -bound && rate < 0.0f);
    return (bound > 0.0f && outward) ? 0.0f : rate;
}

void hw_asmc_step(const float pose[HW_POSE], const float velocity[HW_VELOCITY],
                  const float reference[HW_REFERENCE], const float state[HW_STATE],
                  const float p[HW_PARAMETERS], hw_asmc_out_t *out)
{
    const float v = velocity[0], w = velocity[1];
    const float v_r = reference[3], w_r = reference[4];
    const float v_r_dot = reference[5], w_r_dot = reference[6];
    const float k1 = p[P_K1], k2 = p[P_K2], k3 = p[P_K3], beta = p[P_BETA];

    /* (5): error in the robot frame */
    const float c = cosf(pose[2]), s = sinf(pose[2]);
    const float dx = reference[0] - pose[0], dy = reference[1] - pose[1];
    const float x_e = c * dx + s * dy;
    const float y_e = -s * dx + c * dy;
    const float theta_e = reference[2] - pose[2];
    const float ce = cosf(theta_e), se = sinf(theta_e);

    /* (7) and its total derivative along (6) */
    const float v_c = v_r * ce + k1 * x_e;
    const float w_c = w_r + k2 * v_r * y_e + k3 * v_r * se;
    const float x_e_dot = w * y_e - v + v_r * ce;
    const float y_e_dot = -w * x_e + v_r * se;
    const float theta_e_dot = w_r - w;
    const float v_c_dot = v_r_dot * ce - v_r * se * theta_e_dot + k1 * x_e_dot;
    const float w_c_dot = w_r_dot + k2 * (v_r_dot * y_e + v_r * y_e_dot) +
                          k3 * (v_r_dot * se + v_r * ce * theta_e_dot);

    /* (12), (14), (29), (30) */
    const float e_v = v_c - v, e_w = w_c - w;
    const float s1 = e_v + beta * state[0], s2 = e_w + beta * state[1];
    const float sat1 = sat(s1, p[P_EPS]), sat2 = sat(s2, p[P_EPS]);
    const float gamma_rate1 = p[P_RHO1] * s1 * sat1, gamma_rate2 = p[P_RHO2] * s2 * sat2;

    /* (31) with E^-1 in closed form: E = [[L, L], [A, -A]], L = 1/(m r), A = R/(I r) */
    const float a1 = v_c_dot + beta * e_v + state[2] * sat1;
    const float a2 = w_c_dot + beta * e_w + state[3] * sat2;
    const float half_sep = 0.5f * p[P_SEPARATION], r = p[P_RADIUS];
    const float lin = 0.5f * r * p[P_MASS] * a1;
    const float ang = 0.5f * r * p[P_INERTIA] / half_sep * a2;
    const float tau[2] = {lin + ang, lin - ang};

    /* (49), (48), driver limit */
    const float wheel[2] = {(v + half_sep * w) / r, (v - half_sep * w) / r};
    const float to_volt = p[P_RA] / (p[P_GEAR] * p[P_KT]);
    const float emf = p[P_KB] * p[P_GEAR];
    const float vmax = p[P_VMAX];
    float demanded[2], volt[2];
    int saturated = 0;
    for (int i = 0; i < 2; ++i) {
        demanded[i] = to_volt * tau[i] + emf * wheel[i];
        volt[i] = demanded[i];
        if (vmax > 0.0f) {
            volt[i] = clip(demanded[i], -vmax, vmax);
            saturated |= fabsf(demanded[i]) > vmax;
        }
    }
    for (int i = 0; i < 2; ++i) {
        out->voltage_v[i] = volt[i];
        out->torque_nm[i] = saturated ? (p[P_GEAR] * p[P_KT] / p[P_RA]) * (volt[i] - emf * wheel[i])
                                      : tau[i];
    }

    /* Anti-windup, bounds, and the sampled update z + T_s dz/dt */
    const int frozen = p[P_ANTIWINDUP] > 0.0f && saturated;
    float rate[4] = {e_v, e_w, gamma_rate1, gamma_rate2};
    if (frozen) {
        rate[0] = rate[1] = rate[2] = rate[3] = 0.0f;
    }
    rate[0] = hold_inside(rate[0], state[0], p[P_ILIM1]);
    rate[1] = hold_inside(rate[1], state[1], p[P_ILIM2]);
    for (int i = 0; i < 2; ++i) {
        const float gmax = p[P_GMAX1 + i];
        if (gmax > 0.0f && state[2 + i] >= gmax && rate[2 + i] > 0.0f) {
            rate[2 + i] = 0.0f;
        }
    }
    for (int i = 0; i < 4; ++i) {
        out->state_next[i] = state[i] + p[P_TS] * rate[i];
    }
    for (int i = 0; i < 2; ++i) {
        const float ilim = p[P_ILIM1 + i], gmax = p[P_GMAX1 + i];
        if (ilim > 0.0f) {
            out->state_next[i] = clip(out->state_next[i], -ilim, ilim);
        }
        if (gmax > 0.0f) {
            out->state_next[2 + i] = out->state_next[2 + i] > gmax ? gmax : out->state_next[2 + i];
        }
    }

    out->surface[0] = s1;
    out->surface[1] = s2;
    out->velocity_error[0] = e_v;
    out->velocity_error[1] = e_w;
    out->tracking_error[0] = x_e;
    out->tracking_error[1] = y_e;
    out->tracking_error[2] = atan2f(se, ce);
    out->saturated = saturated ? 1.0f : 0.0f;
}
