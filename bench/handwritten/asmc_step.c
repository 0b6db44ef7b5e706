/* Hand-written ASMC step, the yardstick for the generated wmr_asmc_step.
 *
 * Same inputs, outputs and semantics as model.functions.controller_step("asmc")
 * (model/controller.py): kinematic controller (7), its exact time derivative,
 * PI surface (14), boundary-layer saturation (29), adaptive law (30)-(31) with
 * its robust modifications (sigma, e-modification, dead zone, projection:
 * each off at 0, all off = (30)), closed-form E^-1 (11), motor inverse (48),
 * voltage limit, anti-windup, integral and Gamma_hat bounds, theta_e wrapped
 * to (-pi, pi] by a floor (model/tracking.py's formula).  Written the way a
 * careful engineer would: every sine and cosine once, E^-1 in closed form,
 * the modifications as one branch-free formula (the generated step, too,
 * pays for all of them every call).
 * Compile with -DWMR_REAL=double or float (float uses the f math functions). */
#include <math.h>

#include "asmc_step.h"

#if WMR_HANDWRITTEN_FLOAT
#define SIN sinf
#define COS cosf
#define FLOOR floorf
#define FABS fabsf
#define PI 3.14159265358979323846f
#else
#define SIN sin
#define COS cos
#define FLOOR floor
#define FABS fabs
#define PI 3.14159265358979323846
#endif

/* angle + 2 pi floor((pi - angle) / (2 pi)), a turn back where rounding left it
 * outside (-pi, pi]. */
static real wrap(real angle)
{
    real turned = angle + 2 * PI * FLOOR((PI - angle) * (1 / (2 * PI)));
    if (turned > PI) {
        turned -= 2 * PI;
    } else if (turned <= -PI) {
        turned += 2 * PI;
    }
    return turned;
}

static real clip(real value, real low, real high)
{
    return value < low ? low : value > high ? high : value;
}

/* The tighter of two bounds where 0 means none. */
static real tighter(real bound, real other)
{
    return other > 0 && (bound <= 0 || other < bound) ? other : bound;
}

int handwritten_asmc_step(const real pose[3], const real velocity[2], const real reference[7],
                          const real state[4], const real p[WMR_NP_CONTROLLER], real torque[2],
                          real voltage[2], real state_next[4], real surface[2],
                          real velocity_error[2], real tracking_error[3], real *saturated)
{
    const real mass = p[WMR_CONTROLLER_PARAMETER_MASS];
    const real inertia = p[WMR_CONTROLLER_PARAMETER_INERTIA];
    const real half = p[WMR_CONTROLLER_PARAMETER_WHEEL_SEPARATION] / 2;
    const real radius = p[WMR_CONTROLLER_PARAMETER_WHEEL_RADIUS];
    const real resistance = p[WMR_CONTROLLER_PARAMETER_ARMATURE_RESISTANCE];
    const real torque_constant = p[WMR_CONTROLLER_PARAMETER_TORQUE_CONSTANT];
    const real back_emf = p[WMR_CONTROLLER_PARAMETER_BACK_EMF_CONSTANT];
    const real gear = p[WMR_CONTROLLER_PARAMETER_GEAR_RATIO];
    const real limit = p[WMR_CONTROLLER_PARAMETER_VOLTAGE_LIMIT];
    const real k1 = p[WMR_CONTROLLER_PARAMETER_K1], k2 = p[WMR_CONTROLLER_PARAMETER_K2];
    const real k3 = p[WMR_CONTROLLER_PARAMETER_K3], beta = p[WMR_CONTROLLER_PARAMETER_BETA];
    const real epsilon = p[WMR_CONTROLLER_PARAMETER_EPSILON];
    const real rho1 = p[WMR_CONTROLLER_PARAMETER_RHO_1], rho2 = p[WMR_CONTROLLER_PARAMETER_RHO_2];
    const real sigma = p[WMR_CONTROLLER_PARAMETER_SIGMA];
    const real e_modification = p[WMR_CONTROLLER_PARAMETER_E_MODIFICATION];
    const real dead_zone = p[WMR_CONTROLLER_PARAMETER_DEAD_ZONE];
    const real projection = p[WMR_CONTROLLER_PARAMETER_PROJECTION_BOUND];
    const real period = p[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD];
    const real integral_limit[2] = {p[WMR_CONTROLLER_PARAMETER_INTEGRAL_LIMIT_1],
                                    p[WMR_CONTROLLER_PARAMETER_INTEGRAL_LIMIT_2]};
    const real gamma_bound[2] = {tighter(p[WMR_CONTROLLER_PARAMETER_GAMMA_MAX_1], projection),
                                 tighter(p[WMR_CONTROLLER_PARAMETER_GAMMA_MAX_2], projection)};
    const real v = velocity[0], w = velocity[1];
    const real v_r = reference[3], w_r = reference[4];
    const real v_r_dot = reference[5], w_r_dot = reference[6];
    const real c = COS(pose[2]), s = SIN(pose[2]);
    const real dx = reference[0] - pose[0], dy = reference[1] - pose[1];
    const real x_e = c * dx + s * dy, y_e = -s * dx + c * dy, theta_e = reference[2] - pose[2];
    const real ce = COS(theta_e), se = SIN(theta_e);
    /* (7) and its derivative along (6). */
    const real v_c = v_r * ce + k1 * x_e;
    const real w_c = w_r + k2 * v_r * y_e + k3 * v_r * se;
    const real x_e_dot = w * y_e - v + v_r * ce, y_e_dot = -w * x_e + v_r * se;
    const real theta_e_dot = w_r - w;
    const real v_c_dot = v_r_dot * ce - v_r * se * theta_e_dot + k1 * x_e_dot;
    const real w_c_dot = w_r_dot + k2 * (v_r_dot * y_e + v_r * y_e_dot)
                       + k3 * (v_r_dot * se + v_r * ce * theta_e_dot);
    const real e_v = v_c - v, e_w = w_c - w;
    const real s1 = e_v + beta * state[0], s2 = e_w + beta * state[1];
    const real sat1 = clip(s1 / epsilon, -1, 1), sat2 = clip(s2 / epsilon, -1, 1);
    const real a1 = v_c_dot + beta * e_v + state[2] * sat1;
    const real a2 = w_c_dot + beta * e_w + state[3] * sat2;
    /* (30): growth outside the dead zone, minus the sigma- and e-modification leak. */
    const real m1 = FABS(s1), m2 = FABS(s2);
    const real adapt1 = (m1 > dead_zone ? rho1 * s1 * sat1 : 0)
                      - rho1 * (sigma + e_modification * m1) * state[2];
    const real adapt2 = (m2 > dead_zone ? rho2 * s2 * sat2 : 0)
                      - rho2 * (sigma + e_modification * m2) * state[3];
    /* E^-1 = [[m r/2, I r/(2R)], [m r/2, -I r/(2R)]]. */
    const real linear = mass * radius / 2 * a1, angular = inertia * radius / (2 * half) * a2;
    const real tau_r = linear + angular, tau_l = linear - angular;
    const real speed_r = (v + half * w) / radius, speed_l = (v - half * w) / radius;
    const real to_volt = resistance / (gear * torque_constant), emf = back_emf * gear;
    const real demand_r = to_volt * tau_r + emf * speed_r, demand_l = to_volt * tau_l + emf * speed_l;
    const int limited = limit > 0 && (FABS(demand_r) > limit || FABS(demand_l) > limit);
    const int frozen = p[WMR_CONTROLLER_PARAMETER_ANTI_WINDUP] > 0 && limited;
    real rate[4];
    int i;
    voltage[0] = limit > 0 ? clip(demand_r, -limit, limit) : demand_r;
    voltage[1] = limit > 0 ? clip(demand_l, -limit, limit) : demand_l;
    torque[0] = limited ? (voltage[0] - emf * speed_r) / to_volt : tau_r;
    torque[1] = limited ? (voltage[1] - emf * speed_l) / to_volt : tau_l;
    rate[0] = frozen ? 0 : e_v;
    rate[1] = frozen ? 0 : e_w;
    rate[2] = frozen ? 0 : adapt1;
    rate[3] = frozen ? 0 : adapt2;
    /* z + T_s dz/dt, then the bounds: clamping the advanced state is exact
     * (a state at or past a bound and pushed outward ends on it either way),
     * so no rate needs zeroing first. */
    for (i = 0; i < 2; ++i) {
        const real bound = integral_limit[i], next = state[i] + period * rate[i];
        state_next[i] = bound > 0 ? clip(next, -bound, bound) : next;
    }
    for (i = 2; i < 4; ++i) {
        const real bound = gamma_bound[i - 2], next = state[i] + period * rate[i];
        state_next[i] = bound > 0 && next > bound ? bound : next;
    }
    surface[0] = s1;
    surface[1] = s2;
    velocity_error[0] = e_v;
    velocity_error[1] = e_w;
    tracking_error[0] = x_e;
    tracking_error[1] = y_e;
    tracking_error[2] = wrap(theta_e);
    *saturated = limited ? 1 : 0;
    return 0;
}
