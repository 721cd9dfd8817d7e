"""The names the command line offers, written out so that building it imports no NumPy,
networkx or MuJoCo (``dexmo --version`` stays fast). A test checks each against the registry
it mirrors."""

TASKS = ("forward", "reverse", "rotate", "ccw")
"""Mirrors :data:`dexmo.learn.tasks.TASKS`."""

LEARNERS = ("q", "dyna", "prioritized", "rmax", "structured")
"""Mirrors :data:`dexmo.learn.learners.LEARNERS`."""

RULES = ("stepping", "base-relative", "paper-count")
"""Mirrors :data:`dexmo.knuckle.transitions.RULE_SETS`."""

EPISODE_LENGTH = 25
"""Mirrors :data:`dexmo.learn.experiment.EPISODE_LENGTH`."""

PLANTS = ("quasistatic", "mujoco")
"""The plants ``--plant`` names: :mod:`dexmo.plants.quasistatic` and :mod:`dexmo.plants.mujoco`."""
