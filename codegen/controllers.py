"""What differs between the SMC and the ASMC typed API, as data.

Both controllers share the state vector z = (integral_v, integral_w, gamma_1,
gamma_2) of :data:`model.names.CONTROLLER_STATE` and the step signature; they
differ in what gamma_1/2 mean and where their initial value comes from.  The
templates read one :class:`ControllerText` per kind of
:data:`model.controller.CONTROLLERS`; a kind without one stops the generation.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ControllerText", "CONTROLLER_TEXT", "PRESET_TEXT", "controller_text"]


@dataclass(frozen=True)
class ControllerText:
    """Comments and init behaviour of one controller's typed API."""

    #: model.controller kind, the ``<kind>`` of ``wmr_<kind>_step``.
    kind: str
    #: One line: what the controller is, with the paper's equations.
    title: str
    #: State field -> its meaning for this controller, with units.
    state: dict[str, str]
    #: True: init takes Gamma_hat(0) as an argument; False: gamma_1/2 start
    #: from the parameters named in :attr:`gamma_parameters`.
    takes_initial_gamma: bool
    #: Controller parameters gamma_1/2 start from when not an argument.
    gamma_parameters: tuple[str, ...]
    #: Comment of the struct's initial_gamma field, with units.
    initial_gamma: str
    #: What reset does to gamma_1/2.
    reset: str
    #: The state bounds the generated step enforces (besides the voltage limit).
    bounds: str


_INTEGRALS = {
    "integral_v": "integral of e_v, the velocity part of the PI surface (14) [m]",
    "integral_w": "integral of e_w, the angular part of the PI surface (14) [rad]",
}

CONTROLLER_TEXT = {
    "smc": ControllerText(
        kind="smc",
        title="PI sliding-mode controller (SMC) with a fixed switching gain K, (28)",
        state={**_INTEGRALS,
               "gamma_1": "copy of the switching gain K1 (parameter switching_gain_1); "
                          "the SMC law reads K from the parameters, the copy only fills "
                          "the gamma1 CSV column [m/s^2]",
               "gamma_2": "copy of the switching gain K2 (parameter switching_gain_2), "
                          "as gamma_1 [rad/s^2]"},
        takes_initial_gamma=False,
        gamma_parameters=("switching_gain_1", "switching_gain_2"),
        initial_gamma="K = (switching_gain_1, switching_gain_2) at init, restored by "
                      "reset [m/s^2, rad/s^2]",
        reset="gamma_1/2 to K (unused by the SMC law, kept for the CSV columns)",
        bounds="the integral bound"),
    "asmc": ControllerText(
        kind="asmc",
        title="adaptive PI sliding-mode controller (ASMC): switching gain Gamma_hat "
              "adapted by (30), control (31)",
        state={**_INTEGRALS,
               "gamma_1": "adaptive gain estimate Gamma_hat_1 of (30) [m/s^2]",
               "gamma_2": "adaptive gain estimate Gamma_hat_2 of (30) [rad/s^2]"},
        takes_initial_gamma=True,
        gamma_parameters=(),
        initial_gamma="Gamma_hat(0) given to init, restored by reset [m/s^2, rad/s^2]",
        reset="Gamma_hat to the Gamma_hat(0) given to init",
        bounds="the integral and Gamma_hat bounds"),
}

#: One line per preset of model.config.PRESETS, for the preset initializers.
PRESET_TEXT = {
    "paper": "the paper's robot and law: no voltage limit, Gamma_hat and integral unbounded, "
             "no anti-windup",
    "realistic": "a small gearmotor robot: |V| <= 12 V, Gamma_hat and integral bounded, "
                 "anti-windup on",
}


def controller_text(kind: str, state_names) -> ControllerText:
    """The description of ``kind``; ValueError if missing or not covering every state entry."""
    if kind not in CONTROLLER_TEXT:
        raise ValueError(f"controller {kind!r}: no entry in codegen/controllers.py "
                         "CONTROLLER_TEXT (comments of its typed API)")
    text = CONTROLLER_TEXT[kind]
    missing = [name for name in state_names if name not in text.state]
    if missing:
        raise ValueError(f"controller {kind!r}: no comment for state {', '.join(missing)} in "
                         "codegen/controllers.py")
    return text
