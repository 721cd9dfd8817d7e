"""Every dexmo learner by name, and how to make one: the paper's Q-learning
(:mod:`dexmo.learn.qlearning`), the model-based learners (:mod:`dexmo.learn.model_based`) and
the learner that knows the MDP's structure (:mod:`dexmo.learn.structured`)."""

from __future__ import annotations

from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.model_based import ModelBasedLearner, PrioritizedSweepingLearner, RMaxLearner
from dexmo.learn.qlearning import QLearner, TabularLearner
from dexmo.learn.structured import StructuredLearner

LEARNERS: dict[str, type[TabularLearner]] = {
    "q": QLearner,
    "dyna": ModelBasedLearner,
    "prioritized": PrioritizedSweepingLearner,
    "rmax": RMaxLearner,
    "structured": StructuredLearner,
}
"""Every learner by the name ``dexmo learn --learner`` takes; ``q`` is the paper's."""


def make_learner(
    name: str,
    n_actions: int,
    seed: int = 0,
    *,
    mdp: KnuckleMDP | None = None,
    **options: float,
) -> TabularLearner:
    """A fresh learner called ``name`` (:data:`LEARNERS`), with a clear error otherwise; ``mdp``
    goes to the learners that plan on its structure (``structured``)."""
    try:
        cls = LEARNERS[name]
    except KeyError:
        raise ValueError(f"unknown learner {name!r}; choose one of {', '.join(LEARNERS)}") from None
    if cls is StructuredLearner:
        return StructuredLearner(n_actions, seed=seed, mdp=mdp, **options)  # type: ignore[arg-type]
    return cls(n_actions, seed=seed, **options)  # type: ignore[arg-type]
