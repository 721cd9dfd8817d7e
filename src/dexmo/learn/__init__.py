"""On-line learning over controller-convergence states (Sec. IV-A, IV-C): the paper's Q-learning
and model-based learners that need fewer steps (:mod:`dexmo.learn.model_based`)."""

from dexmo.learn.experiment import (
    EPISODE_LENGTH,
    ExperimentResult,
    PlantSession,
    Session,
    learn,
    learning_loop,
)
from dexmo.learn.learners import LEARNERS, make_learner
from dexmo.learn.model_based import (
    ModelBasedLearner,
    PrioritizedSweepingLearner,
    RMaxLearner,
)
from dexmo.learn.qlearning import ALPHA, EPSILON, GAMMA, QLearner, TabularLearner
from dexmo.learn.runner import PAPER_CONVERGENCE_STEPS, Summary, run_experiments
from dexmo.learn.success import succeeded
from dexmo.learn.sweep import SweepError, SweepInterrupted, sweep
from dexmo.learn.tasks import TASKS, Task, get_task

__all__ = [
    "ALPHA",
    "EPISODE_LENGTH",
    "EPSILON",
    "GAMMA",
    "LEARNERS",
    "PAPER_CONVERGENCE_STEPS",
    "TASKS",
    "ExperimentResult",
    "ModelBasedLearner",
    "PlantSession",
    "PrioritizedSweepingLearner",
    "QLearner",
    "RMaxLearner",
    "Session",
    "Summary",
    "SweepError",
    "SweepInterrupted",
    "TabularLearner",
    "Task",
    "get_task",
    "learn",
    "learning_loop",
    "make_learner",
    "run_experiments",
    "succeeded",
    "sweep",
]
