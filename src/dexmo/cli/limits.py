"""Bounds on the CLI's counts, checked before any work starts."""

MAX_RUNS = 10_000
"""Experiments one ``dexmo learn`` or ``dexmo sweep`` may ask for: about 15 minutes of
quasi-static learning on one core with the paper's learner, far beyond the paper's 10."""

MAX_STEPS = 1_000_000
"""Learning steps ``--steps`` may ask of one run: about three minutes of quasi-static Q-learning
on one core (the paper's runs fix their policy within 300 steps, dexmo's within 20,000,
:data:`dexmo.learn.experiment.MAX_STEPS`)."""

MAX_CYCLES = 100_000
"""Gait cycles ``dexmo torques`` may integrate the drives' windings over (about a week)."""


def check_reel(reel_kg: float, *, knuckle_walking: bool = True) -> None:
    """``--reel-kg`` must be at least 0 and below the robot's mass (a reel cannot carry more than
    all of it); a knuckle-walking command (``knuckle_walking``) also needs the robot to stand
    under it: at most ``UBotParameters.max_standing_reel`` (measured; the model README)."""
    from dexmo.cli.paths import fail
    from dexmo.ubot.params import DEFAULT_PARAMETERS

    total = DEFAULT_PARAMETERS.total_mass
    if not 0.0 <= reel_kg < total:
        raise fail(f"--reel-kg {reel_kg:g}: must be at least 0 and below the robot's {total:g} kg")
    if knuckle_walking:
        try:
            DEFAULT_PARAMETERS.check_standing_reel(reel_kg, name="--reel-kg")
        except ValueError as exc:
            raise fail(str(exc)) from None
