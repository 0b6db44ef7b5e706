"""The shipped controller against a physical robot: MuJoCo rigid bodies with
contacts, friction and slip (``wmr-asmc simulate --plant mujoco``).

Modules: :mod:`.robot` writes the MJCF from a config, :mod:`.controller`
builds and loads the generated C controller, :mod:`.simulate` runs the
closed loop, :mod:`.figures` and :mod:`.render` draw a run.
"""

import os

# MuJoCo picks its OpenGL backend when first imported; without a display the
# default (GLFW) cannot render, EGL renders offscreen (physics/render.py).
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

__all__: list[str] = []
