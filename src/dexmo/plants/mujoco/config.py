"""The MuJoCo plant's settings: the shared controller numbers
(:class:`~dexmo.controllers.parameters.ControlParameters`) and what measured physics needs of
its own, each with the reason it has the value it has."""

from __future__ import annotations

from dataclasses import dataclass

from dexmo.controllers import DEFAULT_CONTROL, STABILIZERS

PLACE_FRAMES = ("base", "world")
"""The frames a place's target may be held in (:attr:`MuJoCoConfig.place_frame`)."""


@dataclass(frozen=True)
class MuJoCoConfig:
    """Named parameters of the Table I controllers on the simulated uBot-5 (and of the postural
    tour's stances, which run the same controllers)."""

    allowable_distance: float = DEFAULT_CONTROL.allowable_distance
    """Sec. IV-B: a motion converges when the COM strays this far from the stance's ZMP (3 cm)."""
    stance_noise_sigmas: float = 3.0
    """A stance's bit reads the estimated COM, and with a noisy estimate
    (:attr:`~dexmo.ubot.sensing.Sensors.com_sigma_m` > 0) it reads 0 only once the estimate is
    more than this many standard deviations past :attr:`allowable_distance`. A walk reads about
    17 stances near their allowance (after each raise); for the noise alone to fail fewer than
    5 % of walks a read may err 0.3 % of the time, one-sided 2.75 sigma. Without the band, 3 mm
    of COM noise drifting over the 0.6 s of a raise read a tripod whose COM lay 2.8 cm from its
    ZMP as lost (3.15 cm; issue 31, seed 5002); at 2 sigma, the first value tried, seed 7010 of
    the tuning set read 2.81 cm as 3.63. Exact estimates read the allowance as it is."""
    stance_tilt: float = DEFAULT_CONTROL.stance_tilt
    """Body tilt theta_1 of the quadruped and tripods (Sec. III-C)."""
    raised_height: float = DEFAULT_CONTROL.raised_height
    """How high (m) a raised endpoint's knuckle is lifted above its floor contact."""
    place_tolerance: float = DEFAULT_CONTROL.place_tolerance
    """A place has converged only if it left its knuckle within this (m) of its target."""
    stance_tilt_bound: float = 0.1
    """A stance holds only while its body tilt is within this (rad) of :attr:`stance_tilt`."""
    stabilizer_tolerance: float = 0.015
    """A stabilizer has converged when the measured |COM - ZMP| is below this (m). Contact
    forces and servo compliance keep the measured COM moving by about 5 mm (the quasi-static
    plant, on exact geometry, takes 1 mm)."""
    stabilizer_gain: float = 0.5
    """Descent gain of the stabilizers: half a Newton step per control period keeps the wheels
    and arms (which track the commanded base) in step (the quasi-static plant takes whole
    steps)."""
    minimum_margin: float = 0.025
    """A motion also stops before the COM comes this close (m) to the edge of the active stance's
    own support polygon, so that its free endpoint can still be lifted. A tripod whose COM a
    rotation had brought 1.2 cm from its edge tipped when its free knuckle was raised (the
    stance's margin fell to 0.3 cm and the COM left its allowance; seed 0, the quasi-static
    plant's rotate gait); from 2 cm it holds. 2.5 cm leaves room for the raise's few
    millimetres (the quasi-static plant: 1 cm)."""
    stance_room: float = 0.0
    """Off by default. If positive, after a knuckle-walking stabilizer converges its COM should
    lie at least this much (m) beyond :attr:`minimum_margin` inside the stance's polygon, or the
    stabilizer runs again at a third of its tolerance: with the ZMP :attr:`zmp_margin` (4 cm)
    inside and a 1.5 cm tolerance, a stabilizer that converges from the edge's side leaves the
    COM 2.5 cm from that edge, where a motion toward it stops at once (docs/plants.md). At 5 mm,
    the one value tried, the paper's Q-learning in physics, rotate: 7/10 -> 10/10 on seeds 0-9,
    8/10 -> 9/10 on 100-109, 8/10 either way on 200-209; forward 19/20 -> 20/20 on the first
    two sets; no greedy fall; falls while learning rise (rotate 33 -> 40, 25 -> 36, 19 -> 33).
    It stays off: random play falls in its second round, twice in 150 random actions on seed 1
    (a wheel lifts 3 cm in a tripod whose free knuckle is up, after a motion stopped at its
    2.5 cm allowance), where without it none falls."""
    zmp_margin: float = 0.04
    """A stance's registered ZMP is the point nearest the COM this far (m) inside its support
    polygon (the quasi-static plant's rule, deeper, for the compliance of a real body): with
    the ZMP 2 cm inside a tripod the stabilizer converges (within its 1.5 cm tolerance) with the
    COM only 1.4 cm inside, and raising the free knuckle from there tipped the robot (seed 0).
    4 cm was chosen from 2, 3 and 4 cm on seed 0's forward gait. (It was 8 cm, nearly the
    tripod's 9.6 cm incircle, before the trunk drive was stiffened and the arm IK stopped
    following the trunk's measured twist; the stabilizer then turned the base 0.3 rad, which
    stretched the stance arm to its singularity.)"""
    place_lateral: float = 0.08
    """Lateral distance (m) from the body mid-plane at which a place controller puts its
    knuckle (:func:`~dexmo.controllers.place_endpoint.place_target`). The quadruped's knuckles
    sit under the shoulders, 0.19 m out, outside the 0.15 m wheel contacts: a tripod over one of
    them holds the COM only 1.5-2 cm inside its support polygon, and raising the other knuckle
    from there tipped the robot. Placed 0.08 m out, inside the wheel track, the tripod a place
    forms holds the COM 6-7 cm inside (seed 0) and the learned forward gait walks in physics.
    Chosen from 0.08 and 0.10 on seed 0; the knuckles stay 0.16 m apart. The quasi-static plant
    keeps the shoulder line
    (:attr:`dexmo.plants.quasistatic.QuasiStaticConfig.place_lateral` says why)."""
    place_frame: str = "base"
    """Where a place's target is held while its predicate is read after later actions:
    ``base``, fixed in the base frame the place ended in (the target is the place where COM =
    ZMP for the body, so a base motion or turn that carries the body off the knuckle
    unconverges the place, issue 27), or ``world``, fixed on the floor (the earlier numbers).
    Traced on seed 1 (2, 6+9, 11, 8, 10, 6+9, ...: the stall of docs/plants.md): a clockwise
    turn of 0.19 rad in the left tripod swings its planted knuckle about 7 cm out in the body's
    frame, to a tripod whose COM lies at the motions' 2.5 cm edge margin and that no longer
    turns, yet with the target on the floor its place bit still read 1, so the same 11 bits
    led to 0.19 rad once and to 0.04, then -0.02, the next cycles."""
    place_reach: float = 0.95
    """A place target lies at most this fraction of the arm's length (l2 + l3) from its
    shoulder (:func:`~dexmo.plants.mujoco.endpoints.within_reach`): 0.95 keeps the elbow bent
    about 0.6 rad. On a 5 degree downhill ramp the moment-residual stabilizer's COM, read along
    gravity, sent a place 7.5 cm further ahead; the arm set the knuckle down straight (elbow
    -0.08 rad) and it carried 4 N, then none (seed 6000)."""
    support_load: float = 1.0
    """A contact supports the robot when it carries more than this normal force (N)."""
    settle_rest: tuple[float, float, float] | None = None
    """Off by default. If set (base m/s, base rad/s, joint rad/s; tried:
    :data:`~dexmo.plants.mujoco.stance.REST_SPEEDS`), a knuckle-walking stabilizer that has
    converged holds its stance only until the robot is at rest
    (:func:`~dexmo.plants.mujoco.stance.at_rest`, read once per control period), at most
    :data:`~dexmo.plants.mujoco.stance.SETTLE_S`; else it holds SETTLE_S. 3 in 4 of a learning
    run's stabilizations converge at once from a robot at rest (issue 29). Tried on
    2026-12-22, side by side with the fixed hold: the paper's Q-learning in physics gained
    (forward 10/10 and 9/10 on seeds 0-9 and 100-109, before 9/10 and 10/10; rotate 8/10 and
    9/10, before 7/10 and 8/10; simulated seconds per action -10 % forward, -14 % rotate), but
    CPU per action fell only 9 % forward and not at all rotate (a settle is bare physics
    steps), the full reproduce's structured learner fixed rotate gaits that stall at
    0.27-0.28 rad (physics rotate 2/10, before 9/10), and the randomized walks at level 1 fell
    (forward 35 %, rotate 75 %; before 45 %, 80 %): the fixed hold stays (docs/plants.md)."""
    control_period_steps: int = 10
    """Physics steps per control update (20 ms at the model's 2 ms timestep)."""
    max_base_speed: float = 0.05
    """Largest commanded base speed (m/s) of a stabilizer or motion."""
    max_turn_rate: float = 0.25
    """Largest commanded turning rate (rad/s) of a stabilizer or motion."""

    stabilizer: str = "auto"
    """Which stance stabilizer runs: ``zmp`` (Sec. III-B, the paper's, for coplanar contacts),
    ``moment_residual`` (:mod:`dexmo.controllers.moment_residual`: the balance point from the
    contacts' 3-D positions, normals and friction, the COM along gravity), or ``auto``: the
    ZMP stabilizer on the flat floor, the moment-residual one on any other terrain. On the flat
    floor the two agree to 1e-9 (tested), but not bit for bit, so ``auto`` keeps the paper's
    there."""

    def __post_init__(self) -> None:
        if self.stabilizer not in STABILIZERS:
            raise ValueError(
                f"MuJoCoConfig.stabilizer {self.stabilizer!r}: choose one of "
                f"{', '.join(STABILIZERS)}"
            )
        for name in (
            "allowable_distance",
            "stabilizer_tolerance",
            "stabilizer_gain",
            "raised_height",
            "place_tolerance",
            "max_base_speed",
            "max_turn_rate",
        ):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"MuJoCoConfig.{name} must be positive")
        if not self.stance_noise_sigmas >= 0.0:
            raise ValueError(
                f"MuJoCoConfig.stance_noise_sigmas must be >= 0, got {self.stance_noise_sigmas}"
            )
        if self.place_frame not in PLACE_FRAMES:
            raise ValueError(
                f"MuJoCoConfig.place_frame {self.place_frame!r}: choose one of "
                f"{', '.join(PLACE_FRAMES)}"
            )
        if self.control_period_steps < 1:
            raise ValueError("MuJoCoConfig.control_period_steps must be at least 1")
        if self.stabilizer_tolerance >= self.allowable_distance:
            raise ValueError(
                "MuJoCoConfig: stabilizer_tolerance must be below allowable_distance, or a "
                "converged stance would already count as moved"
            )


DEFAULT_MUJOCO = MuJoCoConfig()
