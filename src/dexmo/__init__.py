"""dexmo: dexterous mobility with the control basis (Kuindersma et al., ICAR 2009)."""

import os as _os

# Offscreen rendering without a display: MuJoCo reads MUJOCO_GL when it is first imported, so
# dexmo chooses EGL (GPU, or Mesa's llvmpipe on a CPU) unless the user already chose a backend.
_os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
