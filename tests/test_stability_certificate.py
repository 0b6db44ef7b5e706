"""Interval arithmetic over the SX graph encloses every point value, and the
branch and bound proves a true claim and finds the counterexample of a false one."""

import math

import casadi as ca
import numpy as np
import pytest

from wmr_asmc.model import config as configuration
from wmr_asmc.stability import certificate, claims, interval
from wmr_asmc.stability.search import Box, evaluate


@pytest.fixture(scope="module")
def config():
    return configuration.from_mapping({})


@pytest.fixture(scope="module")
def checker(config):
    return claims._Checker(config, claims.Settings())


def test_interval_encloses_every_sample_of_elementary_operations():
    x = ca.SX.sym("x", 2)
    gamma = ca.SX.sym("gamma_star", 2)
    expression = (ca.sin(3 * x[0]) * ca.cos(x[1]) - x[0] ** 2 / (2 + x[1] ** 2)
                  + ca.fabs(x[0] - x[1]) + ca.fmin(ca.fmax(x[0] / 0.05, -1), 1) * x[1]
                  + ca.if_else(x[0] > 0.1, x[1], -x[1]) + ca.sqrt(1 + x[0] ** 2) * ca.exp(x[1]))
    function = ca.Function("f", [x, gamma], [expression])
    evaluator = interval.IntervalFunction(function)
    rng = np.random.default_rng(3)
    for _ in range(50):
        centre = rng.uniform(-4, 4, 2)
        radius = rng.uniform(0, 2, 2)
        lower, upper = (centre - radius)[:, None], (centre + radius)[:, None]
        low, high = evaluator.enclose(lower, upper, [0, 0])
        bound, _ = evaluator.upper_bound(lower, upper, [0, 0])
        points = lower + (upper - lower) * rng.random((2, 400))
        values = np.asarray(function.map(400)(points, ca.DM([0, 0]))).ravel()
        assert values.min() >= low[0] and values.max() <= high[0]
        assert values.max() <= bound[0]


def test_interval_sine_of_a_wide_interval_reaches_both_extremes():
    x = ca.SX.sym("x")
    evaluator = interval.IntervalFunction(ca.Function("f", [x, ca.SX.sym("g", 2)], [ca.sin(x)]))
    low, high = evaluator.enclose(np.array([[1.0]]), np.array([[2.0]]), [0, 0])
    # sin is 1 at pi/2 inside [1, 2] and sin(1) < sin(2) at the ends.
    assert high[0] == 1.0 and math.sin(1.0) - 1e-15 <= low[0] <= math.sin(1.0)


def test_certificate_proves_a_true_claim(checker, config):
    """V1' = -k1 x_e^2 - (k3/k2) v_r sin^2(theta_e) (36) is <= -k1/4 < 0 for x_e >= 1/2."""
    objective = claims._eq36_objectives(checker, (0, 1))[0]
    box = objective.box.with_ranges(x_e=(0.5, 1.0))
    outcome = certificate.prove(interval.IntervalFunction(objective.function), box,
                                objective.gamma_star, 1e-9, max_boxes=200_000)
    assert outcome.status == "proved"
    assert outcome.boxes >= 1 and outcome.open_boxes == 0
    record = outcome.certificate(box, 1e-9)
    assert set(record) >= {"method", "box", "tolerance", "boxes", "seconds"}


def test_certificate_finds_the_counterexample_of_a_slightly_false_claim(checker, config):
    """The same claim with v_r allowed down to -0.05 is false near x_e = 0,
    theta_e = +-pi/2, where V1' = (k3/k2)|v_r| - k1 x_e^2 > 0."""
    objective = claims._eq36_objectives(checker, (-0.05, 1))[0]
    box = objective.box.with_ranges(x_e=(-0.05, 0.05))
    outcome = certificate.prove(interval.IntervalFunction(objective.function), box,
                                objective.gamma_star, 1e-9, max_boxes=400_000)
    assert outcome.status == "counterexample"
    point = outcome.counterexample
    assert box.contains(point)
    low, high = outcome.enclosure
    assert low > 1e-9
    value = float(evaluate(objective.function, point.reshape(-1, 1), objective.gamma_star)[0])
    assert low <= value <= high
    k = config.kinematic
    variables = dict(zip(claims.lyapunov.VARIABLES, point))
    by_hand = (-k.k1 * variables["x_e"] ** 2
               - (k.k3 / k.k2) * variables["v_r"] * math.sin(variables["theta_e"]) ** 2)
    assert value == pytest.approx(by_hand, abs=1e-12)


def test_certificate_projection_claim_is_proved_and_fails_below_the_bound(config):
    """Gamma_hat_i' <= 0 at Gamma_hat_i >= projection_bound is proved; the same
    claim from 0.95 x the bound is false (growth is only slowed there)."""
    chosen = config.with_values(adaptive={"law": "projection"})
    result, = claims.check_claims(chosen, claims.Settings(samples=5000), ["adaptive_projection"])
    assert result["verdict"] == "PROVED"
    assert set(result["certificate"]) >= {"method", "box", "tolerance", "boxes", "seconds"}
    assert all(h["holds"] for h in result["hypotheses"])
    from wmr_asmc.stability import corrected
    checker = claims._Checker(chosen, claims.Settings())
    region = corrected.law_radius(chosen, "projection")
    objective = corrected._law_objectives(checker, "projection", region)[0]
    bound = chosen.adaptive.projection_bound
    lowered = objective.box.with_ranges(gamma1=(0.95 * bound, bound))
    outcome = certificate.prove(interval.IntervalFunction(objective.function), lowered,
                                objective.gamma_star, 1e-9, max_boxes=200_000)
    assert outcome.status == "counterexample"
    assert outcome.enclosure[0] > 1e-9


def test_certificate_box_of_a_union_is_split_into_sub_boxes():
    box = Box.of(s1=[(-0.5, -0.05), (0.05, 0.5)], x_e=(0, 1))
    assert len(box.sub_boxes()) == 2
