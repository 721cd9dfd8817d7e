"""dexmo: dexterous mobility with the control basis (Kuindersma et al., ICAR 2009)."""

import os as _os
import sys as _sys

# Offscreen rendering without a display: MuJoCo reads MUJOCO_GL when it is first imported, so
# dexmo chooses EGL (GPU, or Mesa's llvmpipe on a CPU) unless the user already chose a backend.
_os.environ.setdefault("MUJOCO_GL", "egl")

_PLATFORM_GL = {"linux": ("egl", "osmesa", "glx"), "win32": ("wgl",), "darwin": ("cgl",)}
MUJOCO_GL_BACKENDS = (*_PLATFORM_GL.get(_sys.platform, ()), "glfw")
"""The OpenGL backends ``MUJOCO_GL`` may name on this platform (``disable`` turns OpenGL off)."""

_MUJOCO_GL_ACCEPTED = (*MUJOCO_GL_BACKENDS, "", "enable", "enabled", "on", "true", "1")
_MUJOCO_GL_ACCEPTED += ("disable", "disabled", "off", "false", "0")

# MuJoCo raises at `import mujoco` on a MUJOCO_GL it does not know, which would break every
# command, simulation included. A value it would refuse is kept aside in DEXMO_INVALID_MUJOCO_GL
# (child processes inherit it) and MuJoCo imported without OpenGL: simulations run, and
# dexmo.ubot.render refuses to render, naming the valid values.
if _os.environ["MUJOCO_GL"].lower().strip() not in _MUJOCO_GL_ACCEPTED:
    _os.environ["DEXMO_INVALID_MUJOCO_GL"] = _os.environ["MUJOCO_GL"]
    _os.environ["MUJOCO_GL"] = "disable"

__version__ = "0.1.0"
