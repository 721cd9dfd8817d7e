"""On-line Q-learning over controller-convergence states (Sec. IV-A, IV-C)."""

from dexmo.learn.experiment import (
    EPISODE_LENGTH,
    ExperimentResult,
    PlantSession,
    Session,
    learn,
    learning_loop,
)
from dexmo.learn.qlearning import ALPHA, EPSILON, GAMMA, QLearner
from dexmo.learn.runner import PAPER_CONVERGENCE_STEPS, Summary, run_experiments
from dexmo.learn.success import succeeded
from dexmo.learn.sweep import SweepError, SweepInterrupted, sweep
from dexmo.learn.tasks import TASKS, Task, get_task

__all__ = [
    "ALPHA",
    "EPISODE_LENGTH",
    "EPSILON",
    "GAMMA",
    "PAPER_CONVERGENCE_STEPS",
    "TASKS",
    "ExperimentResult",
    "PlantSession",
    "QLearner",
    "Session",
    "Summary",
    "SweepError",
    "SweepInterrupted",
    "Task",
    "get_task",
    "learn",
    "learning_loop",
    "run_experiments",
    "succeeded",
    "sweep",
]
