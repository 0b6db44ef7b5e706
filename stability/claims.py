"""The paper's stability claims (spec section 5), each checked over a stated box.

Every claim is "a derivative is <= 0 (or < 0) everywhere in a region".  It is
checked by :func:`stability.search.maximise` of that derivative, taken by
:mod:`stability.lyapunov` from the model.  Verdict: FAIL when the worst value
exceeds the tolerance (the worst point is the counterexample, re-evaluated by
:mod:`stability.reevaluate` along a second path), PASS otherwise.  For a
failing claim, ``holds_under`` reports the largest region or the added
condition under which the property does hold, found by bisection with the
same search, and verified at full sampling density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from wmr_asmc.model.parameters import Config
from wmr_asmc.sim.metrics import wrap_angle
from wmr_asmc.sim.simulate import simulate

from . import lyapunov, reevaluate
from .search import Box, Worst, maximise

__all__ = ["Settings", "Objective", "base_box", "disturbance_bound", "true_scale",
           "check_claims", "CLAIMS"]

CLAIMS = ["eq36", "eq36_vr_negative", "eq40", "theorem1", "reaching_smc"]


@dataclass(frozen=True)
class Settings:
    """How hard to look."""

    samples: int = 100_000     #: seeded points per objective
    seed: int = 0
    starts: int = 4            #: IPOPT starts per sub-box (best samples + centre)
    tolerance: float = 1e-9    #: a FAIL needs a value above this
    bisection_samples: int = 20_000
    bisection_steps: int = 16


@dataclass
class Objective:
    """One scalar to maximise over one box: value <= tolerance is the claim."""

    label: str
    function: ca.Function
    box: Box
    gamma_star: tuple
    claim: str           #: which re-evaluation applies (see reevaluate.value)
    primary: bool = True  #: reported as the claim's worst value when all pass


def disturbance_bound(config: Config) -> tuple[float, float]:
    """Gamma*_i = bound on |delta_i| [m/s^2, rad/s^2]: the configured disturbance
    amplitude (spec 6), whether or not the scenario turns the disturbance on."""
    amplitude = config.scenario.disturbance_amplitude
    return (amplitude, amplitude)


def true_scale(config: Config) -> tuple[float, float]:
    """True/nominal m and I for Theorem 1: the configured plant scales, or the
    payload step (1 + payload_factor) when the plant is nominal."""
    mass, inertia = config.plant.mass_scale, config.plant.inertia_scale
    if mass == 1.0 and inertia == 1.0:
        factor = 1.0 + config.scenario.payload_factor
        return (factor, factor)
    return (mass, inertia)


def gamma_top(config: Config) -> tuple[float, float]:
    """Upper end of the Gamma_hat box: gamma_max when bounded, else 50 (Gamma_hat
    of the paper's runs settles near 200 but ours near 4..40)."""
    return tuple(config.adaptive.gamma_max[i] if config.adaptive.gamma_max[i] > 0
                 else max(50.0, config.adaptive.gamma0[i]) for i in range(2))


def base_box(config: Config) -> Box:
    """The full region: tracking errors, velocity errors, s, Gamma_hat,
    reference velocities and accelerations, |delta_i| <= Gamma*_i."""
    epsilon = config.sliding.epsilon
    bound = disturbance_bound(config)
    top = gamma_top(config)
    return Box.of(x_e=(-1, 1), y_e=(-1, 1), theta_e=(-math.pi, math.pi),
                  e_v=(-0.5, 0.5), e_w=(-0.5, 0.5),
                  s1=(-10 * epsilon, 10 * epsilon), s2=(-10 * epsilon, 10 * epsilon),
                  gamma1=(0, top[0]), gamma2=(0, top[1]),
                  v_r=(0, 1), w_r=(-1, 1), v_r_dot=(-0.5, 0.5), w_r_dot=(-0.5, 0.5),
                  delta1=(-bound[0], bound[0]), delta2=(-bound[1], bound[1]))


def outside_layer(limit: float, width: float) -> list:
    """|s| in [width, limit]: two intervals."""
    return [(-limit, -width), (width, limit)]


class _Checker:
    """Runs objectives with one seeded generator and caches the built models."""

    def __init__(self, config: Config, settings: Settings):
        self.config, self.settings = config, settings
        self.rng = np.random.default_rng(settings.seed)
        self.models: dict = {}

    def model(self, kind, scale=(1.0, 1.0), integral_free=True) -> lyapunov.Model:
        key = (kind, scale, integral_free)
        if key not in self.models:
            self.models[key] = lyapunov.build(self.config, kind, *scale,
                                              integral_free=integral_free)
        return self.models[key]

    def worst(self, objective: Objective, samples=None, starts=None) -> Worst:
        s = self.settings
        return maximise(objective.function, objective.box, objective.gamma_star,
                        samples or s.samples, self.rng,
                        s.starts if starts is None else starts)

    def simulation(self, trajectory: str, payload: bool):
        """Continuous-time ASMC run of the configured gains on a spec trajectory
        (its default start and duration), disturbance on."""
        key = ("run", trajectory, payload)
        if key not in self.models:
            defaults = {"line": (20.0, (0.0, 0.0, 0.0)), "eight": (60.0, (-5.0, -1.0, 0.0))}
            duration, start = defaults.get(trajectory, (self.config.scenario.duration,
                                                        self.config.scenario.q0))
            scenario = self.config.with_values(
                scenario={"trajectory": trajectory, "payload": payload, "disturbance": True,
                          "duration": duration, "q0": start, "controller": "asmc"},
                sim={"control_rate": 0.0})
            self.models[key] = simulate(scenario)
        return self.models[key]

    def passes(self, objectives) -> bool:
        """Quick test for bisection: fewer samples, two IPOPT starts."""
        s = self.settings
        return all(self.worst(o, s.bisection_samples, 2).value <= s.tolerance
                   for o in objectives)

    def result(self, name: str, statement: str, objectives: list[Objective],
               region_notes: dict) -> dict:
        """Check every objective; the worst one decides and is reported."""
        found = [(objective, self.worst(objective)) for objective in objectives]
        tolerance = self.settings.tolerance
        failing = [(o, w) for o, w in found if w.value > tolerance]
        objective, worst = max(failing or [(o, w) for o, w in found if o.primary],
                               key=lambda item: item[1].value)
        verdict = "FAIL" if failing else "PASS"
        point = worst.named_point()
        again = reevaluate.value(self.config, objective.claim, point, objective.gamma_star)
        region = {"box": objectives[0].box.describe(),
                  "gains": "configured (model.config); voltage_limit = 0: the paper's claims "
                           "assume an unsaturated actuator", **region_notes}
        if len(objectives) > 1:
            region["objectives"] = {o.label: o.box.describe() for o in objectives
                                    if o.box != objectives[0].box}
        samples = sum(w.n_samples for _, w in found)
        evidence = (f"{samples} seeded samples and {sum(w.n_starts for _, w in found)} IPOPT "
                    f"starts; largest {objective.label} = {worst.value:.6g} "
                    f"({'optimiser' if worst.from_optimiser else 'sampling'}); "
                    f"re-evaluated by finite differences along the model's vector field: "
                    f"{again:.6g}")
        return {"claim": name, "statement": statement, "verdict": verdict,
                "worst_value": worst.value, "worst_point": point,
                "worst_objective": objective.label, "reevaluated_value": again,
                "region": region, "n_samples": samples, "n_starts": sum(w.n_starts for _, w in found),
                "tolerance": tolerance, "evidence": evidence,
                "objectives": {o.label: w.value for o, w in found}}

    def bisect(self, build, passing, failing, geometric=False) -> tuple[float, dict]:
        """Boundary between a passing and a failing value of a region parameter.

        ``build(value) -> objectives``.  ``geometric`` bisects the magnitude on a
        log scale (both ends of one sign).  The quick bisection uses fewer
        samples, so its last passing value is then confirmed at full density,
        stepping back towards the passing end until that holds too.
        Returns the value and its confirmation.
        """
        start = passing
        for _ in range(self.settings.bisection_steps):
            if geometric:
                middle = math.copysign(math.sqrt(abs(passing * failing)), passing)
            else:
                middle = (passing + failing) / 2
            if self.passes(build(middle)):
                passing = middle
            else:
                failing = middle
        confirmed = self.confirm(build(passing))
        for _ in range(10):
            if confirmed["verdict"] == "PASS":
                break
            passing = (passing * abs(start / passing) ** 0.02 if geometric
                       else passing + 0.02 * (start - passing))
            confirmed = self.confirm(build(passing))
        return passing, confirmed

    def confirm(self, objectives) -> dict:
        """Full-density check of a holds_under region."""
        worst = [self.worst(o) for o in objectives]
        top = max(worst, key=lambda w: w.value)
        return {"verdict": "PASS" if top.value <= self.settings.tolerance else "FAIL",
                "worst_value": top.value, "worst_point": top.named_point(),
                "n_samples": sum(w.n_samples for w in worst)}


# -- the claims ---------------------------------------------------------------

def _eq36_objectives(checker: _Checker, v_r_range) -> list[Objective]:
    """V1' (34) with v = v_c, w = w_c (e_c = 0, s = 0), and the identity (36)."""
    config = checker.config
    model = checker.model("asmc")
    k1, k2, k3 = config.kinematic.k1, config.kinematic.k2, config.kinematic.k3
    rate = model.rate(model.v1)
    x_e, theta_e, v_r = model.xi[0], model.xi[2], model.xi[9]
    claimed = -k1 * x_e**2 - (k3 / k2) * v_r * ca.sin(theta_e)**2          # (36)
    box = base_box(config).with_ranges(e_v=(0, 0), e_w=(0, 0), s1=(0, 0), s2=(0, 0),
                                       gamma1=(0, 0), gamma2=(0, 0), v_r_dot=(0, 0),
                                       w_r_dot=(0, 0), delta1=(0, 0), delta2=(0, 0),
                                       v_r=v_r_range)
    zero = (0.0, 0.0)
    return [Objective("V1_rate", model.function("v1_rate", rate), box, zero, "eq36"),
            Objective("identity_residual", model.function("residual", rate - claimed),
                      box, zero, "eq36_residual", primary=False),
            Objective("-identity_residual", model.function("residual_neg", claimed - rate),
                      box, zero, "eq36_residual_neg", primary=False)]


def check_eq36(checker: _Checker) -> dict:
    result = checker.result(
        "eq36", "V1' = -k1 x_e^2 - (k3/k2) v_r sin^2(theta_e) <= 0 with v = v_c, w = w_c, v_r >= 0",
        _eq36_objectives(checker, (0, 1)),
        {"velocity": "v = v_c, w = w_c (eq. 7)"})
    result["identity_residual"] = max(abs(result["objectives"]["identity_residual"]),
                                      abs(result["objectives"]["-identity_residual"]))
    return result


def check_eq36_negative(checker: _Checker) -> dict:
    objectives = _eq36_objectives(checker, (-1, 0))
    result = checker.result(
        "eq36_vr_negative", "(36) V1' <= 0 over a region with v_r < 0", objectives[:1],
        {"velocity": "v = v_c, w = w_c (eq. 7)"})
    if result["verdict"] == "FAIL":
        lowest, confirmed = checker.bisect(lambda low: _eq36_objectives(checker, (low, 1))[:1],
                                           passing=-1e-12, failing=-1.0, geometric=True)
        held = _eq36_objectives(checker, (lowest, 1))[:1]
        result["holds_under"] = {
            "condition": f"v_r >= {lowest:.3g} (bisection on the lower end of v_r; "
                         f"the tolerance allows |v_r| up to tol k2/k3 = "
                         f"{checker.settings.tolerance * checker.config.kinematic.k2 / checker.config.kinematic.k3:.3g}):"
                         " V1' <= 0 needs v_r >= 0, as the paper says",
            "v_r_min": lowest, "region": held[0].box.describe(), **confirmed}
    return result


def _eq40_objectives(checker: _Checker, layer_width: float) -> list[Objective]:
    """V2' (35) along the ASMC loop with the adaptive law (30), nominal plant,
    free |delta_i| <= Gamma*_i; |s_i| >= layer_width * eps when width > 0."""
    config = checker.config
    model = checker.model("asmc")
    box = base_box(config)
    if layer_width > 0:
        epsilon = config.sliding.epsilon
        limit = 10 * epsilon
        box = box.with_ranges(s1=outside_layer(limit, layer_width * epsilon),
                              s2=outside_layer(limit, layer_width * epsilon))
    return [Objective("V2_rate", model.function("v2_rate", model.rate(model.v2)), box,
                      disturbance_bound(config), "eq40")]


def check_eq40(checker: _Checker) -> dict:
    result = checker.result(
        "eq40", "V2' <= 0 along the ASMC closed loop with the adaptive law (30), |delta_i| <= Gamma*_i",
        _eq40_objectives(checker, 0.0),
        {"gamma_star": list(disturbance_bound(checker.config)),
         "plant": "nominal m, I; delta free in the box (lumped uncertainty (25))"})
    if result["verdict"] == "FAIL":
        width, confirmed = checker.bisect(lambda w: _eq40_objectives(checker, w),
                                          passing=2.0, failing=0.0)
        held = _eq40_objectives(checker, width)
        run = _tail(checker.simulation(checker.config.scenario.trajectory, payload=False))
        result["holds_under"] = {
            "condition": f"|s_i| >= {width:.4g} eps for both channels, i.e. outside the "
                         "boundary layer: inside it sat(s, eps) = s/eps and "
                         "-Gamma* s^2/eps cannot dominate |s delta|, so s is only "
                         "ultimately bounded (to the layer), and Gamma_hat' = rho s^2/eps > 0 "
                         "there keeps growing: V2 is not bounded",
            "layer_width": width,
            "largest_inside_layer": result["worst_value"],
            "region": held[0].box.describe(), **confirmed,
            "simulation": {checker.config.scenario.trajectory: run}}
    return result


def _theorem_objectives(checker: _Checker, gamma_star, restricted: bool) -> list[Objective]:
    """V' = V1' + V2' along the complete loop: true m, I, velocity errors, delta."""
    config = checker.config
    model = checker.model("asmc", true_scale(config), integral_free=not restricted)
    box = base_box(config)
    if restricted:
        epsilon = config.sliding.epsilon
        box = box.with_ranges(e_v=(0, 0), e_w=(0, 0),
                              s1=outside_layer(10 * epsilon, epsilon),
                              s2=outside_layer(10 * epsilon, epsilon))
    function = model.function("v_rate", model.rate(model.v1 + model.v2))
    return [Objective("V_rate", function, box, tuple(gamma_star),
                      "theorem1_restricted" if restricted else "theorem1")]


def _tail(run) -> dict:
    """Largest |q_e| and |s| over the last quarter of a run, and Gamma_hat growth."""
    table = run.table
    count = len(table["t"])
    tail = slice(3 * count // 4, None)
    half = count // 2
    error = np.sqrt(table["x_e"]**2 + table["y_e"]**2
                    + wrap_angle(table["theta_e"])**2)
    return {"tail_max_tracking_error": float(np.max(error[tail])),
            "tail_max_abs_s": float(max(np.max(np.abs(table["s1"][tail])),
                                        np.max(np.abs(table["s2"][tail])))),
            "gamma_at_half": [float(table["gamma1"][half]), float(table["gamma2"][half])],
            "gamma_at_end": [float(table["gamma1"][-1]), float(table["gamma2"][-1])]}


def check_theorem1(checker: _Checker) -> dict:
    config = checker.config
    bound = disturbance_bound(config)
    scale = true_scale(config)
    result = checker.result(
        "theorem1", "V = V1 + V2: V' <= 0 along the complete closed loop (ASMC, true m, I "
        "differ from nominal, velocity errors, disturbance |tau_d,i| <= Gamma*_i)",
        _theorem_objectives(checker, bound, restricted=False),
        {"gamma_star": list(bound), "true_over_nominal": {"mass": scale[0], "inertia": scale[1]},
         "plant": "delta = Delta_E tau from the true m, I (model) + free tau_d in the box"})
    if result["verdict"] == "FAIL":
        top = 1e4
        restricted_at_top = _theorem_objectives(checker, (top, top), True)
        if checker.passes(restricted_at_top):
            needed, confirmed = checker.bisect(
                lambda g: _theorem_objectives(checker, (g, g), True),
                passing=top, failing=max(bound[0], 1e-3), geometric=True)
            held = _theorem_objectives(checker, (needed, needed), True)
            condition = (f"only on the slice where the integral of e_c is 0 (e_c = s), "
                         f"outside the boundary layer (|s_i| >= eps), and with Gamma*_i >= "
                         f"{needed:.4g} (the uncertainty Delta_E tau grows with Gamma_hat "
                         f"and the cross terms x_e e_v, sin(theta_e) e_w/k2 of V1' must be "
                         f"dominated). V omits the integral state, so V' > 0 wherever "
                         f"s = 0 and the integral is not: V is not a Lyapunov function of "
                         f"the complete loop")
            held_region = {"gamma_star_min": needed, "region": held[0].box.describe(),
                           **confirmed}
        else:
            condition = "no Gamma* up to 1e4 makes V' <= 0 even on the restricted slice"
            held_region = {}
        # The integral state is not in V: on the slice s = 0 no Gamma* helps.
        on_surface = _theorem_objectives(checker, (top, top), False)[0]
        on_surface.box = on_surface.box.with_ranges(s1=(0, 0), s2=(0, 0))
        slice_worst = checker.worst(on_surface)
        held_region["on_surface_s_zero"] = {
            "gamma_star": [top, top], "worst_value": slice_worst.value,
            "worst_point": slice_worst.named_point(),
            "reevaluated_value": reevaluate.value(config, "theorem1", slice_worst.named_point(),
                                                  (top, top))}
        runs = {trajectory: _tail(checker.simulation(trajectory, payload=True))
                for trajectory in ("line", "eight")}
        result["holds_under"] = {
            "condition": condition + "; simulated, the loop is ultimately bounded "
                         "(payload +{:.0%} m, I from t = {:g} s, disturbance on)".format(
                             config.scenario.payload_factor, config.scenario.payload_time),
            **held_region, "simulation": runs}
    return result


def _reaching_objectives(checker: _Checker, bound) -> list[Objective]:
    """s_i s_i' of the SMC (28), |s_i| >= eps, nominal plant, |delta_i| <= bound_i."""
    config = checker.config
    model = checker.model("smc")
    epsilon = config.sliding.epsilon
    base = base_box(config).with_ranges(gamma1=(0, 0), gamma2=(0, 0),
                                        delta1=(-bound[0], bound[0]),
                                        delta2=(-bound[1], bound[1]))
    objectives = []
    for i in range(2):
        box = base.with_ranges(**{f"s{i + 1}": outside_layer(10 * epsilon, epsilon)})
        value = model.xi[5 + i] * model.rate(model.surface[i])
        objectives.append(Objective(f"s{i + 1}*s{i + 1}_rate",
                                    model.function(f"reaching_{i + 1}", value), box,
                                    (0.0, 0.0), f"reaching_{i + 1}"))
    return objectives


def check_reaching(checker: _Checker) -> dict:
    config = checker.config
    bound = disturbance_bound(config)
    result = checker.result(
        "reaching_smc", "s_i s_i' < 0 for the SMC (28) outside the boundary layer (|s_i| >= eps), "
        "|delta_i| <= Gamma*_i",
        _reaching_objectives(checker, bound),
        {"switching_gain": list(config.sliding.switching_gain), "delta_bound": list(bound),
         "plant": "nominal m, I; delta free in the box"})
    gains = config.sliding.switching_gain
    result["margin"] = ("worst s_i s_i' = {:.4g} at |s_i| = eps: the SMC reaches the layer "
                        "while K_i > |delta_i| (K = {}, Gamma* = {})").format(
                            result["worst_value"], list(gains), list(bound))
    if result["verdict"] == "FAIL":
        largest, confirmed = checker.bisect(lambda b: _reaching_objectives(checker, (b, b)),
                                            passing=0.0, failing=max(bound))
        held = _reaching_objectives(checker, (largest, largest))
        result["holds_under"] = {
            "condition": f"|delta_i| <= {largest:.4g} (the switching gain must exceed the "
                         f"uncertainty: K = {list(gains)})",
            "delta_bound": largest, "region": held[0].box.describe(), **confirmed}
    return result


def check_claims(config: Config, settings: Settings | None = None,
                 only: list[str] | None = None,
                 on_claim: Callable[[str], None] | None = None) -> list[dict]:
    """Results of the Lyapunov claims, in the order of :data:`CLAIMS`.

    ``on_claim(name)``, when given, is called as each claim's check starts
    (progress).
    """
    checker = _Checker(config, settings or Settings())
    checks = {"eq36": check_eq36, "eq36_vr_negative": check_eq36_negative,
              "eq40": check_eq40, "theorem1": check_theorem1, "reaching_smc": check_reaching}
    results = []
    for name in CLAIMS:
        if only is None or name in only:
            if on_claim is not None:
                on_claim(name)
            results.append(checks[name](checker))
    return results
