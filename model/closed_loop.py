"""The closed loop around the law, one control period at a time, and its metrics.

Every runner (the Python simulation, the C simulator in single and batch mode,
the campaign, the firmware's processor-in-the-loop) is a thin driver of these
Functions; none of them re-writes the loop, the metrics or V.

``wmr_<kind>_period(plant_state, controller_state, noise, reference_start,
reference_mid, reference_end, t, dt, steps, controller_parameters,
plant_parameters) -> (plant_state_next, controller_state_next, row, truth)``

* ``steps >= 1``, sampled mode (``sim.control_rate > 0``): the controller
  ``wmr_<kind>_step`` sees the plant state plus ``noise`` and the reference
  sample ``reference_start`` at t; its voltage is held (zero-order hold, as
  firmware does) over ``steps`` plant RK4 steps of ``dt`` from t + j dt,
  j = 0 .. steps - 1; the controller state advances by one sample.
* ``steps = 0``, continuous mode (``sim.control_rate = 0``): one RK4 step of
  the joint ODE of plant and continuous-time law over ``dt``, the reference
  sampled by the caller at t, t + dt/2, t + dt (``noise`` must be zero).

``row`` is the trace row of :data:`model.names.CSV_COLUMNS` at t (theta_r as
the reference gives it, in (-pi, pi]; the caller makes the column continuous);
``truth`` (:data:`model.names.TRUTH`) is what the campaign needs beyond it:
the true tracking error (5) of the plant, not of the noisy measurement, the
lumped uncertainty delta = v_dot_true - E_nominal tau of (25) (E_nominal from
the controller's own parameters), the integral of e_c and the saturation flag.
The reference is an input, so one generated Function serves every trajectory.

How the period is built.  CasADi Functions have no run-time loop count, and
the count must stay an input (one generated period serves every control
rate), so the period is sequenced from flat parts (:func:`period_parts`),
each one SX Function with its common subexpressions merged:
``wmr_<kind>_period_sample`` (the controller sample, the row, the truth and
the first held RK4 step, whose first stage is the truth's true plant rate),
``wmr_period_hold_step`` (held step j from t + j dt, j = 1 .. steps - 1, the
bits of a plain loop over ``wmr_plant_rk4``) and
``wmr_<kind>_period_continuous``.  Codegen writes ``wmr_<kind>_period`` as a
C loop over their generated C (codegen/period.py), passing pointers, never
copies.  :func:`period` is the same sequence for CasADi's own evaluator (the
interpreted simulation, the golden vectors): there the loop count is written
in binary, each bit a Switch over a block of 2^b held steps, a structure that
is never generated.

Metrics: ``wmr_metrics_start() -> accumulator``, ``wmr_metrics_update(
accumulator, row, truth, window_start, controller_parameters) ->
(accumulator_next, lyapunov_sample)`` once per row in order,
``wmr_<kind>_metrics_lyapunov(accumulator, lyapunov_sample,
controller_parameters)`` once per stored ``lyapunov_sample`` after the run, and
``wmr_metrics_final(accumulator) -> metrics`` (:data:`model.names.METRICS`).
The second pass exists for ``max_lyapunov`` alone: V2 needs Gamma*_i =
max_k |delta_i(t_k)|, the smallest bound for which the hypothesis of (40)
holds on the run, known only at its end; the runner stores the three numbers
of :data:`model.names.LYAPUNOV_SAMPLE` per row (V1 + s's/2 as the first pass
computed it, and Gamma_hat) and replays them.  The second pass is one
Function per kind: V carries the Gamma terms of (35) only for a kind that
adapts its gain (:attr:`model.kinds.Kind.adapts`).  Sums are plain running
sums in row order, so the C simulator and CasADi agree bit for bit (the
firmware runs the same sums in float).

``wmr_lyapunov(tracking_error, surface, gamma, gamma_star,
controller_parameters) -> (v1, v2, v)``: V1 (34), V2 (35) and
V = (V1 + s's/2) + Gamma terms of the adaptive law, for the stability checks;
a kind with a fixed gain has V = V1 + s's/2 (its metrics form it so).
"""

from __future__ import annotations

import casadi as ca

from . import functions, kinds, names, tracking
from .symbols import unpack, vector

__all__ = ["period", "period_parts", "period_sample", "period_hold_step",
           "period_continuous", "lyapunov", "metrics_start", "metrics_update", "metrics_lyapunov",
           "metrics_final", "build_all", "HOLD_BITS", "MAX_STEPS", "nominal_world"]

#: Bits of the plant step count per sample the hold decomposes.
HOLD_BITS = 20
#: Largest ``steps`` a period accepts (runners reject larger counts).
MAX_STEPS = 2**HOLD_BITS - 1

_PERIOD_INPUTS = ["plant_state", "controller_state", "noise", "reference_start",
                  "reference_mid", "reference_end", "t", "dt", "steps",
                  "controller_parameters", "plant_parameters"]
_PERIOD_OUTPUTS = ["plant_state_next", "controller_state_next", "row", "truth"]
#: Common subexpressions merged; it reorders no arithmetic, so values keep their bits.
_MERGED = {"cse": True}


def _period_symbols():
    return [vector("plant_state", names.PLANT_STATE),
            vector("controller_state", names.CONTROLLER_STATE),
            vector("noise", names.PLANT_STATE),
            *[vector(f"reference_{w}", names.REFERENCE) for w in ("start", "mid", "end")],
            ca.SX.sym("t"), ca.SX.sym("dt"), ca.SX.sym("steps"),
            vector("controller_parameters", names.CONTROLLER_PARAMETERS),
            vector("plant_parameters", names.PLANT_PARAMETERS)]


def _pose(state):
    return state[names.PLANT_STATE.group("pose")]


def _velocity(state):
    return state[names.PLANT_STATE.group("velocity")]


def _pose_and_velocity(accumulator):
    """The plant state at the front of the hold's accumulator."""
    return accumulator[0:_HOLD[0]]


def nominal_world(controller_parameters) -> ca.SX:
    """The world the controller believes in (plant parameters from its own nominal
    robot and motor; no disturbance, no payload)."""
    known = unpack(controller_parameters, names.CONTROLLER_PARAMETERS)
    return ca.vertcat(*[known[name] if name in known else 0 for name in names.PLANT_PARAMETERS])


def _row(t, plant_state, controller_state, reference_sample, law) -> ca.SX:
    """One trace row in the order of :data:`model.names.CSV_COLUMNS`."""
    gamma = [names.CONTROLLER_STATE.index(n) for n in ("gamma_1", "gamma_2")]
    parts = {"t": t, **dict(zip(names.PLANT_STATE, ca.vertsplit(plant_state))),
             **dict(zip(names.REFERENCE, ca.vertsplit(reference_sample))),
             **dict(zip(["x_e", "y_e", "theta_e"], ca.vertsplit(law["tracking_error"]))),
             **dict(zip(["e_v", "e_w"], ca.vertsplit(law["velocity_error"]))),
             **dict(zip(["s1", "s2"], ca.vertsplit(law["surface"]))),
             "gamma1": controller_state[gamma[0]], "gamma2": controller_state[gamma[1]],
             **dict(zip(["tau_r", "tau_l"], ca.vertsplit(law["torque"]))),
             **dict(zip(["volt_r", "volt_l"], ca.vertsplit(law["voltage"])))}
    return ca.vertcat(*[parts[name] for name in names.CSV_COLUMNS])


def _truth(t, plant_state, controller_state, reference_sample, law, gains, world) -> ca.SX:
    """The :data:`model.names.TRUTH` entries of one sample."""
    error = functions.tracking_error()(_pose(plant_state), reference_sample[names.REFERENCE.group("pose")])
    true_rate = functions.plant_ode()(plant_state, law["voltage"], t, world)[0]
    believed_rate = functions.plant_ode()(plant_state, law["voltage"], t, nominal_world(gains))[0]
    delta = _velocity(true_rate) - _velocity(believed_rate)
    integral = [names.CONTROLLER_STATE.index(n) for n in ("integral_v", "integral_w")]
    parts = {**dict(zip(["x_e", "y_e", "theta_e"], ca.vertsplit(error))),
             "delta_1": delta[0], "delta_2": delta[1],
             "integral_v": controller_state[integral[0]],
             "integral_w": controller_state[integral[1]], "saturated": law["saturated"]}
    return ca.vertcat(*[parts[name] for name in names.TRUTH])


def period_continuous(kind: str) -> ca.Function:
    """``wmr_<kind>_period_continuous``: the period in continuous mode, one flat Function.

    One RK4 step of the joint ODE of plant and continuous law, the row and the
    truth at t; the row's law evaluation is the step's first stage again and
    is merged with it (cse).
    """
    plant_state = vector("plant_state", names.PLANT_STATE)
    state = vector("controller_state", names.CONTROLLER_STATE)
    start, mid, end = (vector(f"reference_{w}", names.REFERENCE) for w in ("start", "mid", "end"))
    t, dt = ca.SX.sym("t"), ca.SX.sym("dt")
    gains = vector("controller_parameters", names.CONTROLLER_PARAMETERS)
    world = vector("plant_parameters", names.PLANT_PARAMETERS)
    law = dict(zip(functions.LAW_OUTPUTS, functions.control_law_function(kind)(
        _pose(plant_state), _velocity(plant_state), start, state, gains)))
    plant_next, state_next = functions.closed_loop_rk4(kind)(
        plant_state, state, start, mid, end, t, dt, gains, world)
    return ca.Function(f"wmr_{kind}_period_continuous",
                       [plant_state, state, start, mid, end, t, dt, gains, world],
                       [plant_next, state_next, _row(t, plant_state, state, start, law),
                        _truth(t, plant_state, state, start, law, gains, world)],
                       ["plant_state", "controller_state", "reference_start", "reference_mid",
                        "reference_end", "t", "dt", "controller_parameters",
                        "plant_parameters"], _PERIOD_OUTPUTS, _MERGED)


def _held_step(plant_state, voltage, t, step, dt, world):
    """RK4 step ``step`` of the hold: from t + step dt, the voltage held."""
    return functions.plant_rk4()(plant_state, voltage, t + step * dt, dt, world)


def period_hold_step() -> ca.Function:
    """``wmr_period_hold_step(plant_state, voltage, t, step, dt, plant_parameters)
    -> plant_state_next``: plant RK4 step ``step`` = 1 .. steps - 1 of the hold.

    It starts at t + step dt, formed here as a plain loop forms it, so the
    sequence of held steps has the bits of a loop over ``wmr_plant_rk4``.
    """
    plant_state, voltage = vector("plant_state", names.PLANT_STATE), vector("voltage", names.WHEELS)
    t, step, dt = ca.SX.sym("t"), ca.SX.sym("step"), ca.SX.sym("dt")
    world = vector("plant_parameters", names.PLANT_PARAMETERS)
    return ca.Function("wmr_period_hold_step", [plant_state, voltage, t, step, dt, world],
                       [_held_step(plant_state, voltage, t, step, dt, world)],
                       ["plant_state", "voltage", "t", "step", "dt", "plant_parameters"],
                       ["plant_state_next"], _MERGED)


def period_sample(kind: str) -> ca.Function:
    """``wmr_<kind>_period_sample``: the controller sample and the first held plant step.

    The controller ``wmr_<kind>_step`` sees the plant state plus ``noise``;
    its voltage drives the plant's first RK4 step from t (step 0 of the hold).
    The truth's true plant rate at t is that step's first stage, so the two
    are one evaluation in the flat Function (cse).
    """
    plant_state = vector("plant_state", names.PLANT_STATE)
    state = vector("controller_state", names.CONTROLLER_STATE)
    noise = vector("noise", names.PLANT_STATE)
    start = vector("reference_start", names.REFERENCE)
    t, dt = ca.SX.sym("t"), ca.SX.sym("dt")
    gains = vector("controller_parameters", names.CONTROLLER_PARAMETERS)
    world = vector("plant_parameters", names.PLANT_PARAMETERS)
    measured = plant_state + noise
    step = dict(zip(functions.STEP_OUTPUTS, functions.controller_step(kind)(
        _pose(measured), _velocity(measured), start, state, gains)))
    return ca.Function(f"wmr_{kind}_period_sample",
                       [plant_state, state, noise, start, t, dt, gains, world],
                       [_held_step(plant_state, step["voltage"], t, 0, dt, world),
                        step["state_next"], step["voltage"],
                        _row(t, plant_state, state, start, step),
                        _truth(t, plant_state, state, start, step, gains, world)],
                       ["plant_state", "controller_state", "noise", "reference_start", "t",
                        "dt", "controller_parameters", "plant_parameters"],
                       ["plant_state_next", "controller_state_next", "voltage", "row",
                        "truth"], _MERGED)


def period_parts(kind: str) -> dict[str, ca.Function]:
    """The flat Functions one period sequences: ``continuous`` (steps = 0), or
    ``sample`` then ``hold_step`` for step = 1 .. steps - 1."""
    return {"continuous": period_continuous(kind), "sample": period_sample(kind),
            "hold_step": period_hold_step()}


#: Sizes in the hold's accumulator: plant state, step counter j, then what every
#: step reads (voltage, t, dt, plant parameters).
_HOLD = (len(names.PLANT_STATE), 1, len(names.WHEELS), 1, 1, len(names.PLANT_PARAMETERS))


def _hold() -> ca.Function:
    """``hold(remaining, accumulator) -> accumulator``: ``remaining`` held steps, in order.

    CasADi's own evaluation of the loop over :func:`period_hold_step` (the
    interpreted simulation and the golden vectors): level b takes the lowest
    bit of ``remaining`` (2^b steps when set, by the block of 2^(b-1) steps
    called twice) and hands the rest, halved, to level b + 1; a level with
    nothing left ends the chain (a Switch).  Generated C never contains it:
    codegen renders ``wmr_<kind>_period`` as a plain loop over the same step.
    """
    accumulator = ca.MX.sym("hold", sum(_HOLD))
    plant_state, counter, voltage, t, dt, world = ca.vertsplit(
        accumulator, [0, *[sum(_HOLD[:i + 1]) for i in range(len(_HOLD))]])
    following = period_hold_step()(plant_state, voltage, t, counter, dt, world)
    body = ca.Function("wmr_hold_step", [accumulator],
                       [ca.vertcat(following, counter + 1, voltage, t, dt, world)])
    blocks = [body]
    for b in range(1, HOLD_BITS):
        half = ca.MX.sym("hold", sum(_HOLD))
        blocks.append(ca.Function(f"wmr_hold_steps_{2**b}", [half],
                                  [blocks[-1](blocks[-1](half))]))
    remaining, state = ca.MX.sym("remaining"), ca.MX.sym("hold", sum(_HOLD))
    done = ca.Function("wmr_hold_done", [remaining, state], [state])
    chain = done
    for b in reversed(range(HOLD_BITS)):
        rest = ca.floor(remaining / 2)
        taken = ca.Function.conditional(f"wmr_hold_bit_{b}", [ca.Function(
            f"wmr_hold_skip_{b}", [state], [state])], blocks[b])(remaining - 2 * rest, state)
        level = ca.Function(f"wmr_hold_level_{b}", [remaining, state], [chain(rest, taken)])
        chain = ca.Function.conditional(f"wmr_hold_from_{b}", [done], level)
        chain = ca.Function(f"wmr_hold_{b}", [remaining, state], [chain(remaining > 0,
                                                                        remaining, state)])
    return chain


def period(kind: str) -> ca.Function:
    """``wmr_<kind>_period``: one control period of the closed loop (module docstring).

    This is CasADi's evaluation of the period (the interpreted simulation,
    the golden vectors, the tests); codegen writes its C as a loop over
    :func:`period_parts`, which computes the same bits.
    """
    inputs = [ca.MX.sym(name, symbol.sparsity())
              for name, symbol in zip(_PERIOD_INPUTS, _period_symbols())]
    plant_state, state, noise, start, mid, end, t, dt, steps, gains, world = inputs
    parts = period_parts(kind)
    first, state_next, voltage, row, truth = parts["sample"](
        plant_state, state, noise, start, t, dt, gains, world)
    accumulator = _hold()(steps - 1, ca.vertcat(first, 1, voltage, t, dt, world))
    sampled = ca.Function(f"wmr_{kind}_period_sampled", inputs,
                          [_pose_and_velocity(accumulator), state_next, row, truth],
                          _PERIOD_INPUTS, _PERIOD_OUTPUTS)
    continuous = ca.Function(f"wmr_{kind}_period_continuous_mode", inputs, parts["continuous"](
        plant_state, state, start, mid, end, t, dt, gains, world), _PERIOD_INPUTS,
        _PERIOD_OUTPUTS)
    mode = ca.Function.conditional(f"wmr_{kind}_period_mode", [continuous], sampled)
    outputs = mode(steps > 0, *inputs)
    return ca.Function(f"wmr_{kind}_period", inputs, outputs, _PERIOD_INPUTS, _PERIOD_OUTPUTS)


def _lyapunov_terms(error, surface, gamma, gamma_star, gains):
    """V1 (34), s's/2 and the Gamma terms of V2 (35) of one point."""
    known = unpack(gains, names.CONTROLLER_PARAMETERS)
    # Squares, halvings and 1/rho as the paper writes (34)-(35); halving is exact,
    # so these are also the bits of 0.5 (x_e x_e + y_e y_e) and g^2 / (2 rho).
    v1 = (error[0]**2 + error[1]**2) / 2 + (1 - ca.cos(error[2])) / known["k2"]
    reaching = ca.dot(surface, surface) / 2
    rho = ca.vertcat(known["rho_1"], known["rho_2"])
    estimate = ca.sum1((gamma - gamma_star)**2 / rho) / 2
    return v1, reaching, estimate


def lyapunov() -> ca.Function:
    """``wmr_lyapunov``: V1 (34), V2 (35) and V of one point (module docstring)."""
    error = vector("tracking_error", names.TRACKING_ERROR)
    surface, gamma = vector("surface", names.WHEELS), vector("gamma", names.WHEELS)
    gamma_star = vector("gamma_star", names.WHEELS)
    gains = vector("controller_parameters", names.CONTROLLER_PARAMETERS)
    v1, reaching, estimate = _lyapunov_terms(error, surface, gamma, gamma_star, gains)
    return ca.Function("wmr_lyapunov", [error, surface, gamma, gamma_star, gains],
                       [v1, reaching + estimate, (v1 + reaching) + estimate],
                       ["tracking_error", "surface", "gamma", "gamma_star",
                        "controller_parameters"], ["v1", "v2", "v"])


def _accumulator_start() -> dict[str, float]:
    start = {name: 0.0 for name in names.METRICS_ACCUMULATOR}
    start.update(max_gamma=-ca.inf, max_lyapunov=-ca.inf, finite=1.0)
    return start


def metrics_start() -> ca.Function:
    """``wmr_metrics_start() -> accumulator``: the accumulator before the first row."""
    start = _accumulator_start()
    return ca.Function("wmr_metrics_start", [],
                       [ca.vertcat(*[start[n] for n in names.METRICS_ACCUMULATOR])],
                       [], ["accumulator"])


def _finite(value):
    return ca.fabs(value) < ca.inf


def _wrapped_error(truth):
    """True x_e, y_e and theta_e wrapped to (-pi, pi] (as the law's output)."""
    entry = unpack(truth, names.TRUTH)
    return ca.vertcat(entry["x_e"], entry["y_e"], tracking.wrap_angle(entry["theta_e"]))


def metrics_update() -> ca.Function:
    """``wmr_metrics_update``: one row into the accumulator (module docstring).

    The tracking metrics of eq. (51) use the true error (for a run without
    noise, the row's own), theta_e wrapped to (-pi, pi]; ``window_start`` [s]
    opens the final window of the convergence test (``final_position_error``,
    ``final_heading_error``: maxima over rows with t >= window_start).
    """
    accumulator = vector("accumulator", names.METRICS_ACCUMULATOR)
    row, truth = vector("row", names.CSV_COLUMNS), vector("truth", names.TRUTH)
    window_start = ca.SX.sym("window_start")
    gains = vector("controller_parameters", names.CONTROLLER_PARAMETERS)
    a, r, true = (unpack(accumulator, names.METRICS_ACCUMULATOR),
                  unpack(row, names.CSV_COLUMNS), unpack(truth, names.TRUTH))
    error = _wrapped_error(truth)
    x_e, y_e, theta_e = ca.vertsplit(error)
    norm = ca.sqrt(x_e * x_e + y_e * y_e + theta_e * theta_e)
    position = ca.sqrt(x_e * x_e + y_e * y_e)
    surface, gamma = ca.vertcat(r["s1"], r["s2"]), ca.vertcat(r["gamma1"], r["gamma2"])
    v1, reaching, _ = _lyapunov_terms(error, surface, gamma, ca.DM.zeros(2), gains)
    base = v1 + reaching
    later = a["samples"] > 0
    wheels = [("torque_variation", "tau_r", "tau_l"), ("voltage_variation", "volt_r", "volt_l")]
    new = dict(a)
    for total, right, left in wheels:
        change = (ca.fabs(r[right] - a[f"previous_{right}"])
                  + ca.fabs(r[left] - a[f"previous_{left}"]))
        new[total] = ca.if_else(later, a[total] + change, a[total])
        new[f"previous_{right}"], new[f"previous_{left}"] = r[right], r[left]
    inside = r["t"] >= window_start
    new.update(
        samples=a["samples"] + 1, first_t=ca.if_else(later, a["first_t"], r["t"]), last_t=r["t"],
        sum_abs_x_e=a["sum_abs_x_e"] + ca.fabs(x_e), sum_abs_y_e=a["sum_abs_y_e"] + ca.fabs(y_e),
        sum_abs_theta_e=a["sum_abs_theta_e"] + ca.fabs(theta_e),
        sum_error_norm=a["sum_error_norm"] + norm,
        sum_error_square=a["sum_error_square"] + norm * norm,
        sum_speed_error=a["sum_speed_error"] + ca.fabs(r["v_r"] - r["v"]),
        final_error=norm,
        final_position_error=ca.if_else(inside, ca.fmax(a["final_position_error"], position),
                                        a["final_position_error"]),
        final_heading_error=ca.if_else(inside, ca.fmax(a["final_heading_error"],
                                                       ca.fabs(theta_e)),
                                       a["final_heading_error"]),
        gamma_star_1=ca.fmax(a["gamma_star_1"], ca.fabs(true["delta_1"])),
        gamma_star_2=ca.fmax(a["gamma_star_2"], ca.fabs(true["delta_2"])),
        max_gamma=ca.fmax(a["max_gamma"], ca.fmax(r["gamma1"], r["gamma2"])),
        max_integral=ca.fmax(a["max_integral"], ca.fmax(ca.fabs(true["integral_v"]),
                                                        ca.fabs(true["integral_w"]))),
        saturated_samples=a["saturated_samples"] + ca.if_else(true["saturated"] > 0, 1, 0))
    checked = [norm, base, r["volt_r"], r["volt_l"], new["gamma_star_1"], new["gamma_star_2"],
               true["integral_v"], true["integral_w"], r["gamma1"], r["gamma2"]]
    finite = a["finite"]
    for value in checked:
        finite = ca.if_else(_finite(value), finite, 0)
    new["finite"] = finite
    sample = {"v_error": base, "gamma1": r["gamma1"], "gamma2": r["gamma2"]}
    return ca.Function("wmr_metrics_update",
                       [accumulator, row, truth, window_start, gains],
                       [ca.vertcat(*[new[n] for n in names.METRICS_ACCUMULATOR]),
                        ca.vertcat(*[sample[n] for n in names.LYAPUNOV_SAMPLE])],
                       ["accumulator", "row", "truth", "window_start", "controller_parameters"],
                       ["accumulator_next", "lyapunov_sample"], _MERGED)


def metrics_lyapunov(kind: str) -> ca.Function:
    """``wmr_<kind>_metrics_lyapunov``: the second pass, max V of ``kind`` with the run's Gamma*.

    The row's V1 + s's/2 is stored by the first pass (``v_error``), so only
    the Gamma terms of an adapting kind are formed here: the bits of
    :func:`lyapunov`'s V; a kind with a fixed gain takes ``v_error`` as V.
    """
    accumulator = vector("accumulator", names.METRICS_ACCUMULATOR)
    sample = vector("lyapunov_sample", names.LYAPUNOV_SAMPLE)
    gains = vector("controller_parameters", names.CONTROLLER_PARAMETERS)
    a, s = unpack(accumulator, names.METRICS_ACCUMULATOR), unpack(sample, names.LYAPUNOV_SAMPLE)
    value = s["v_error"]
    if kinds.kind(kind).adapts:
        _, _, estimate = _lyapunov_terms(ca.DM.zeros(3), ca.DM.zeros(2),
                                         ca.vertcat(s["gamma1"], s["gamma2"]),
                                         ca.vertcat(a["gamma_star_1"], a["gamma_star_2"]), gains)
        value = value + estimate
    new = dict(a, max_lyapunov=ca.fmax(a["max_lyapunov"], value))
    return ca.Function(f"wmr_{kind}_metrics_lyapunov", [accumulator, sample, gains],
                       [ca.vertcat(*[new[n] for n in names.METRICS_ACCUMULATOR])],
                       ["accumulator", "lyapunov_sample", "controller_parameters"],
                       ["accumulator_next"])


def metrics_final() -> ca.Function:
    """``wmr_metrics_final(accumulator) -> metrics``, :data:`model.names.METRICS`.

    Means over the N rows; torque and voltage total variation per second of
    run [N m/s, V/s] (the run's duration, or 1 s for a single row); the
    paper's "chatter" is mean |v_r - v| [m/s].
    """
    accumulator = vector("accumulator", names.METRICS_ACCUMULATOR)
    a = unpack(accumulator, names.METRICS_ACCUMULATOR)
    count = a["samples"]
    duration = ca.if_else(count > 1, a["last_t"] - a["first_t"], 1)
    values = {"x_e": a["sum_abs_x_e"] / count, "y_e": a["sum_abs_y_e"] / count,
              "theta_e": a["sum_abs_theta_e"] / count, "mse": a["sum_error_norm"] / count,
              "chatter": a["sum_speed_error"] / count,
              "torque_variation": a["torque_variation"] / duration,
              "voltage_variation": a["voltage_variation"] / duration,
              "saturated_fraction": a["saturated_samples"] / count,
              "rms": ca.sqrt(a["sum_error_square"] / count)}
    for name in names.METRICS:
        if name not in values:
            values[name] = a[name]
    return ca.Function("wmr_metrics_final", [accumulator],
                       [ca.vertcat(*[values[n] for n in names.METRICS])],
                       ["accumulator"], ["metrics"])


def build_all() -> list[ca.Function]:
    """Every Function of the closed loop (exported by :func:`model.catalog.build_all`):
    each kind's period and its parts (the hold step once), then V and the metrics."""
    parts = {}
    for kind in kinds.NAMES:
        parts.update({part.name(): part for part in period_parts(kind).values()})
    return [*[period(kind) for kind in kinds.NAMES], *parts.values(), lyapunov(),
            metrics_start(), metrics_update(), *[metrics_lyapunov(kind) for kind in kinds.NAMES],
            metrics_final()]
