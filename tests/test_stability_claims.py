"""The Lyapunov claims: a true one passes, false ones fail with counterexamples
that an independent evaluation of the model confirms."""

import math

import casadi as ca
import numpy as np
import pytest

from wmr_asmc.model import config as configuration
from wmr_asmc.model import functions
from wmr_asmc.stability import claims

FAST = claims.Settings(samples=20_000, bisection_samples=5_000, bisection_steps=12)


@pytest.fixture(scope="module")
def config():
    return configuration.from_mapping({})


def v1_rate_by_time_difference(config, point, step=1e-5):
    """dV1/dt by moving robot and reference for +-step along their own
    kinematics (2), (4) with v = v_c, w = w_c held: no symbolic derivative."""
    k = config.kinematic
    kinematics, tracking_error = functions.kinematics(), functions.tracking_error()
    pose = np.zeros(3)
    target = np.array([point["x_e"], point["y_e"], point["theta_e"]])
    v_r, w_r = point["v_r"], point["w_r"]
    # (7), written out here on purpose: an independent path to the controller.
    commanded = np.array([v_r * math.cos(target[2]) + k.k1 * target[0],
                          w_r + k.k2 * v_r * target[1] + k.k3 * v_r * math.sin(target[2])])

    def v1_after(h):
        def advance(q, p):
            rk = [np.asarray(kinematics(q, p)).ravel()]
            rk.append(np.asarray(kinematics(q + h / 2 * rk[0], p)).ravel())
            rk.append(np.asarray(kinematics(q + h / 2 * rk[1], p)).ravel())
            rk.append(np.asarray(kinematics(q + h * rk[2], p)).ravel())
            return q + h / 6 * (rk[0] + 2 * rk[1] + 2 * rk[2] + rk[3])
        error = np.asarray(tracking_error(advance(pose, commanded),
                                          advance(target, np.array([v_r, w_r])))).ravel()
        return 0.5 * (error[0]**2 + error[1]**2) + (1 - math.cos(error[2])) / k.k2

    return (v1_after(step) - v1_after(-step)) / (2 * step)


def test_stability_claims_eq36_true_condition_passes(config):
    result, = claims.check_claims(config, FAST, ["eq36"])
    assert result["verdict"] == "PASS"
    assert result["worst_value"] <= result["tolerance"]
    assert result["identity_residual"] < 1e-12
    assert result["n_samples"] >= 3 * FAST.samples
    assert 0.0 <= result["worst_point"]["v_r"] <= 1.0


def test_stability_claims_eq36_negative_velocity_fails_with_counterexample(config):
    result, = claims.check_claims(config, FAST, ["eq36_vr_negative"])
    assert result["verdict"] == "FAIL"
    point = result["worst_point"]
    assert point["v_r"] < 0
    independent = v1_rate_by_time_difference(config, point)
    assert independent > result["tolerance"]
    assert independent == pytest.approx(result["worst_value"], rel=1e-6)
    # The largest V1' over v_r in [-1, 0] is (k3/k2)|v_r|, at x_e = 0, theta_e = +-pi/2.
    k = config.kinematic
    assert result["worst_value"] == pytest.approx(k.k3 / k.k2, rel=1e-6)
    held = result["holds_under"]
    assert held["verdict"] == "PASS"
    assert -1e-6 < held["v_r_min"] <= 0.0


def test_stability_claims_eq40_fails_inside_the_boundary_layer_only(config):
    result, = claims.check_claims(config, FAST, ["eq40"])
    assert result["verdict"] == "FAIL"
    # Inside the layer, -Gamma* s^2/eps + Gamma* |s| peaks at |s| = eps/2 in each channel.
    bound = config.scenario.disturbance_amplitude
    epsilon = config.sliding.epsilon
    assert result["worst_value"] == pytest.approx(2 * bound * epsilon / 4, rel=1e-4)
    assert result["reevaluated_value"] == pytest.approx(result["worst_value"], rel=1e-5)
    assert abs(result["worst_point"]["s1"]) < epsilon
    held = result["holds_under"]
    assert held["verdict"] == "PASS"
    assert held["layer_width"] == pytest.approx(1.0, abs=1e-2)


def test_stability_claims_reaching_fails_when_disturbance_exceeds_switching_gain():
    weak = configuration.from_mapping({"sliding": {"switching_gain": [0.3, 0.3]}})
    result, = claims.check_claims(weak, FAST, ["reaching_smc"])
    assert result["verdict"] == "FAIL"
    assert result["reevaluated_value"] > result["tolerance"]
    # With delta_i against s_i: s_i s_i' = (|delta_i| - K_i)|s_i|, largest at the
    # box's edge |s_i| = 10 eps.
    epsilon = weak.sliding.epsilon
    assert result["worst_value"] == pytest.approx((0.5 - 0.3) * 10 * epsilon, rel=1e-6)
    assert result["holds_under"]["delta_bound"] == pytest.approx(0.3, rel=1e-2)
