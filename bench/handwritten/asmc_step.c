/* Hand-written ASMC step, the yardstick for the generated wmr_asmc_step.
 *
 * Same inputs, outputs and semantics as model.functions.controller_step("asmc")
 * (model/controller.py): kinematic controller (7), its exact time derivative,
 * PI surface (14), boundary-layer saturation (29), adaptive law (30)-(31),
 * closed-form E^-1 (11), motor inverse (48), voltage limit, anti-windup,
 * integral and Gamma_hat bounds, theta_e wrapped by atan2.  Written the way a
 * careful engineer would: every sine and cosine once, E^-1 in closed form.
 * Compile with -DWMR_REAL=double or float (float uses the f math functions). */
#include <math.h>

#include "asmc_step.h"

#if WMR_HANDWRITTEN_FLOAT
#define SIN sinf
#define COS cosf
#define ATAN2 atan2f
#define FABS fabsf
#else
#define SIN sin
#define COS cos
#define ATAN2 atan2
#define FABS fabs
#endif

static real clip(real value, real low, real high)
{
    return value < low ? low : value > high ? high : value;
}

int handwritten_asmc_step(const real pose[3], const real velocity[2], const real reference[7],
                          const real state[4], const real p[24], real torque[2],
                          real voltage[2], real state_next[4], real surface[2],
                          real velocity_error[2], real tracking_error[3], real *saturated)
{
    const real mass = p[0], inertia = p[1], half = p[2] / 2, radius = p[3];
    const real resistance = p[4], torque_constant = p[5], back_emf = p[6], gear = p[7];
    const real limit = p[8], k1 = p[9], k2 = p[10], k3 = p[11], beta = p[12], epsilon = p[13];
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
    /* E^-1 = [[m r/2, I r/(2R)], [m r/2, -I r/(2R)]]. */
    const real linear = mass * radius / 2 * a1, angular = inertia * radius / (2 * half) * a2;
    const real tau_r = linear + angular, tau_l = linear - angular;
    const real speed_r = (v + half * w) / radius, speed_l = (v - half * w) / radius;
    const real to_volt = resistance / (gear * torque_constant), emf = back_emf * gear;
    const real demand_r = to_volt * tau_r + emf * speed_r, demand_l = to_volt * tau_l + emf * speed_l;
    const int limited = limit > 0 && (FABS(demand_r) > limit || FABS(demand_l) > limit);
    const int frozen = p[22] > 0 && limited;
    real rate[4];
    int i;
    voltage[0] = limit > 0 ? clip(demand_r, -limit, limit) : demand_r;
    voltage[1] = limit > 0 ? clip(demand_l, -limit, limit) : demand_l;
    torque[0] = limited ? (voltage[0] - emf * speed_r) / to_volt : tau_r;
    torque[1] = limited ? (voltage[1] - emf * speed_l) / to_volt : tau_l;
    rate[0] = frozen ? 0 : e_v;
    rate[1] = frozen ? 0 : e_w;
    rate[2] = frozen ? 0 : p[16] * s1 * sat1;
    rate[3] = frozen ? 0 : p[17] * s2 * sat2;
    for (i = 0; i < 2; ++i) {
        const real bound = p[20 + i], value = state[i];
        real next;
        if (bound > 0 && ((value >= bound && rate[i] > 0) || (value <= -bound && rate[i] < 0)))
            rate[i] = 0;
        next = value + p[23] * rate[i];
        state_next[i] = bound > 0 ? clip(next, -bound, bound) : next;
    }
    for (i = 2; i < 4; ++i) {
        const real bound = p[18 + i - 2], value = state[i];
        real next;
        if (bound > 0 && value >= bound && rate[i] > 0)
            rate[i] = 0;
        next = value + p[23] * rate[i];
        state_next[i] = bound > 0 && next > bound ? bound : next;
    }
    surface[0] = s1;
    surface[1] = s2;
    velocity_error[0] = e_v;
    velocity_error[1] = e_w;
    tracking_error[0] = x_e;
    tracking_error[1] = y_e;
    tracking_error[2] = ATAN2(se, ce);
    *saturated = limited ? 1 : 0;
    return 0;
}
