"""Bounds on the CLI's counts, checked before any work starts."""

MAX_RUNS = 10_000
"""Experiments one ``dexmo learn`` or ``dexmo sweep`` may ask for: about 15 minutes of
quasi-static learning on one core with the paper's learner, far beyond the paper's 10."""
