#include "asmc_step.h"

#include <math.h>

/* theta_e wrapped to (-pi, pi] as model/tracking.py does: a floor, then a
 * turn back where rounding left it outside. */
static float wrap(float angle)
{
    const float pi = 3.14159265358979323846f;
    float turned = angle + 2.0f * pi * floorf((pi - angle) * (1.0f / (2.0f * pi)));
    if (turned > pi) {
        turned -= 2.0f * pi;
    } else if (turned <= -pi) {
        turned += 2.0f * pi;
    }
    return turned;
}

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

/* The tighter of two bounds where 0 means none. */
static float tighter(float bound, float other)
{
    return (other > 0.0f && (bound <= 0.0f || other < bound)) ? other : bound;
}

void hw_asmc_step(const float pose[HW_POSE], const float velocity[HW_VELOCITY],
                  const float reference[HW_REFERENCE], const float state[HW_STATE],
                  const float p[HW_PARAMETERS], hw_asmc_out_t *out)
{
    const float v = velocity[0], w = velocity[1];
    const float v_r = reference[3], w_r = reference[4];
    const float v_r_dot = reference[5], w_r_dot = reference[6];
    const float k1 = p[WMR_CONTROLLER_PARAMETER_K1], k2 = p[WMR_CONTROLLER_PARAMETER_K2];
    const float k3 = p[WMR_CONTROLLER_PARAMETER_K3], beta = p[WMR_CONTROLLER_PARAMETER_BETA];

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
    const float sat1 = sat(s1, p[WMR_CONTROLLER_PARAMETER_EPSILON]);
    const float sat2 = sat(s2, p[WMR_CONTROLLER_PARAMETER_EPSILON]);
    /* (30): growth outside the dead zone, minus the sigma- and e-modification
     * leak; one branch-free formula for every law (its parameters are 0
     * unless selected, all 0 = (30)), as the generated step computes it. */
    const float rho1 = p[WMR_CONTROLLER_PARAMETER_RHO_1], rho2 = p[WMR_CONTROLLER_PARAMETER_RHO_2];
    const float sigma = p[WMR_CONTROLLER_PARAMETER_SIGMA];
    const float e_modification = p[WMR_CONTROLLER_PARAMETER_E_MODIFICATION];
    const float dead_zone = p[WMR_CONTROLLER_PARAMETER_DEAD_ZONE];
    const float m1 = fabsf(s1), m2 = fabsf(s2);
    const float gamma_rate1 = (m1 > dead_zone ? rho1 * s1 * sat1 : 0.0f)
                            - rho1 * (sigma + e_modification * m1) * state[2];
    const float gamma_rate2 = (m2 > dead_zone ? rho2 * s2 * sat2 : 0.0f)
                            - rho2 * (sigma + e_modification * m2) * state[3];

    /* (31) with E^-1 in closed form: E = [[L, L], [A, -A]], L = 1/(m r), A = R/(I r) */
    const float a1 = v_c_dot + beta * e_v + state[2] * sat1;
    const float a2 = w_c_dot + beta * e_w + state[3] * sat2;
    const float half_sep = 0.5f * p[WMR_CONTROLLER_PARAMETER_WHEEL_SEPARATION];
    const float r = p[WMR_CONTROLLER_PARAMETER_WHEEL_RADIUS];
    const float lin = 0.5f * r * p[WMR_CONTROLLER_PARAMETER_MASS] * a1;
    const float ang = 0.5f * r * p[WMR_CONTROLLER_PARAMETER_INERTIA] / half_sep * a2;
    const float tau[2] = {lin + ang, lin - ang};

    /* (49), (48), driver limit */
    const float wheel[2] = {(v + half_sep * w) / r, (v - half_sep * w) / r};
    const float gear = p[WMR_CONTROLLER_PARAMETER_GEAR_RATIO];
    const float kt = p[WMR_CONTROLLER_PARAMETER_TORQUE_CONSTANT];
    const float ra = p[WMR_CONTROLLER_PARAMETER_ARMATURE_RESISTANCE];
    const float to_volt = ra / (gear * kt);
    const float emf = p[WMR_CONTROLLER_PARAMETER_BACK_EMF_CONSTANT] * gear;
    const float vmax = p[WMR_CONTROLLER_PARAMETER_VOLTAGE_LIMIT];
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
        out->torque_nm[i] = saturated ? (gear * kt / ra) * (volt[i] - emf * wheel[i]) : tau[i];
    }

    /* Anti-windup, then z + T_s dz/dt and the bounds: clamping the advanced
     * state is exact (a state at or past a bound and pushed outward ends on it
     * either way), so no rate needs zeroing first. */
    const int frozen = p[WMR_CONTROLLER_PARAMETER_ANTI_WINDUP] > 0.0f && saturated;
    const float rate[4] = {frozen ? 0.0f : e_v, frozen ? 0.0f : e_w,
                           frozen ? 0.0f : gamma_rate1, frozen ? 0.0f : gamma_rate2};
    const float period = p[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD];
    const float projection = p[WMR_CONTROLLER_PARAMETER_PROJECTION_BOUND];
    const float integral_limit[2] = {p[WMR_CONTROLLER_PARAMETER_INTEGRAL_LIMIT_1],
                                     p[WMR_CONTROLLER_PARAMETER_INTEGRAL_LIMIT_2]};
    const float gamma_bound[2] = {tighter(p[WMR_CONTROLLER_PARAMETER_GAMMA_MAX_1], projection),
                                  tighter(p[WMR_CONTROLLER_PARAMETER_GAMMA_MAX_2], projection)};
    for (int i = 0; i < 2; ++i) {
        const float integral = state[i] + period * rate[i];
        const float gamma = state[2 + i] + period * rate[2 + i];
        const float ilim = integral_limit[i], gmax = gamma_bound[i];
        out->state_next[i] = ilim > 0.0f ? clip(integral, -ilim, ilim) : integral;
        out->state_next[2 + i] = (gmax > 0.0f && gamma > gmax) ? gmax : gamma;
    }

    out->surface[0] = s1;
    out->surface[1] = s2;
    out->velocity_error[0] = e_v;
    out->velocity_error[1] = e_w;
    out->tracking_error[0] = x_e;
    out->tracking_error[1] = y_e;
    out->tracking_error[2] = wrap(theta_e);
    out->saturated = saturated ? 1.0f : 0.0f;
}
