"""``dexmo walk``: a greedy knuckle-walking gait run in physics, action by action (Sec. IV)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import typer

from dexmo.atomic import WriteError
from dexmo.cli.choices import TASKS
from dexmo.cli.paths import check_output_file, fail
from dexmo.cli.plant_choice import RANDOMIZE_HELP, STABILIZER_HELP, TERRAIN_HELP, checked_plant

MAX_ACTIONS = 10_000
"""Actions one walk may ask for (about two hours of simulated walking)."""

DEFAULT_LEARNER = "structured"
"""The learner of the policy a walk learns when given none: the best one
(:mod:`dexmo.learn.structured`), whose quasi-static gaits walk 0.56-0.57 m forward turning at
most 0.02 rad (seeds 0-9, 100-109 and 200-209), and turn 2.23-2.25 rad within 0.02 m of the
start (seeds 0-9 and 100-109), in physics without a fall.
The paper's Q-learning (``--learner q``) fixes a gait that turns more than 0.3 rad going
forward on some seeds (seed 6: 0.81 rad in physics)."""


def _policy(path: Path | None, task: str | None, seed: int, terrain: Any, learner: str) -> Any:
    """The policy file at ``path``, or the greedy policy ``learner`` learns now on the
    quasi-static plant, on ``terrain`` where that plant models it (every terrain but the
    wall)."""
    from dexmo.learn.policy_file import PolicyFile, PolicyFileError

    if path is not None:
        try:
            policy = PolicyFile.read(path)
        except PolicyFileError as exc:
            raise fail(str(exc)) from None
        if task is not None and task != policy.task:
            raise fail(f"--task {task}: the policy in {path} was learned for {policy.task}")
        return policy
    from dexmo.knuckle.reachability import KnuckleMDP
    from dexmo.learn.experiment import learn
    from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
    from dexmo.ubot.terrain import FLAT

    config = QuasiStaticConfig(terrain=terrain if terrain.kind != "wall" else FLAT)
    mdp = KnuckleMDP()
    plant = QuasiStaticPlant(config=config)
    result = learn(plant, task or "forward", seed=seed, learner=learner)
    return PolicyFile.from_result(result, mdp)


def walk_cmd(
    task: str | None = typer.Option(
        None, help=f"One of: {', '.join(TASKS)} (default: the policy file's, else forward)."
    ),
    plant: str = typer.Option("mujoco", help="mujoco (physics) or quasistatic."),
    policy: Path | None = typer.Option(
        None,
        "--policy",
        help="Policy JSON (dexmo learn --save-policy); default: learn one now "
        "on the quasi-static plant with --seed and --learner, on --terrain (the flat floor "
        "for a wall).",
    ),
    learner: str | None = typer.Option(
        None,
        "--learner",
        help=f"Learner of the policy learned when --policy is not given: q (the paper's "
        f"Q-learning), dyna, prioritized, rmax or structured (default: {DEFAULT_LEARNER}, the "
        "best).",
    ),
    actions: int = typer.Option(50, min=1, max=MAX_ACTIONS, help="Actions to run."),
    seed: int = typer.Option(0, min=0, help="Seed of the randomized initial quadruped."),
    reel_kg: float = typer.Option(
        0.0, "--reel-kg", min=0.0, help="Weight (kg) the inertial reel of Fig. 9 carries."
    ),
    randomize: float = typer.Option(0.0, "--randomize", help=RANDOMIZE_HELP),
    terrain: str = typer.Option("flat", "--terrain", help=TERRAIN_HELP),
    stabilizer: str = typer.Option("auto", "--stabilizer", help=STABILIZER_HELP),
    video: Path | None = typer.Option(None, "--video", help="Also record an MP4 here."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON."),
) -> None:
    """Run a greedy gait from the stable quadruped and report every action; exit 1 if it fell."""
    if task is not None and task not in TASKS:
        raise fail(f"--task {task!r}: choose one of {', '.join(TASKS)}")
    if learner is not None and policy is not None:
        raise fail("--learner: the policy comes from --policy; give one or the other")
    from dexmo.learn.learners import LEARNERS

    chosen_learner = learner or DEFAULT_LEARNER
    if chosen_learner not in LEARNERS:
        raise fail(f"--learner {chosen_learner!r}: choose one of {', '.join(LEARNERS)}")
    choice = checked_plant(plant, reel_kg, randomize, terrain, stabilizer)
    if video is not None:
        if plant != "mujoco":
            raise fail("--video needs --plant mujoco")
        check_output_file(video, "--video", (".mp4",))
    chosen = _policy(policy, task, seed, choice.terrain, chosen_learner)
    from dexmo.knuckle.transitions import get_rules
    from dexmo.learn.walk import walk

    mdp = chosen.mdp()
    robot = choice.factory(get_rules(chosen.rules))(seed)

    def run() -> Any:
        return walk(robot, mdp, chosen.chooser(mdp), actions, task=chosen.task, seed=seed)

    video_error: WriteError | None = None
    result: Any = None
    if video is not None:
        from dexmo.report.walk_video import recording
        from dexmo.ubot.render import RenderingUnavailable

        try:
            with recording(robot.physics, video):  # type: ignore[attr-defined]
                result = run()
        except RenderingUnavailable as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(3) from exc
        except WriteError as exc:
            if result is None:  # the video could not start: nothing ran
                raise
            video_error = exc  # the walk ran: report it, then the video that failed
    else:
        result = run()
    data = result.to_dict()
    data["policy"] = {
        "file": str(policy) if policy else None,
        "learned_on": chosen.plant,
        "learner": None if policy else chosen_learner,  # a file does not say its learner
        "seed": chosen.seed,
        "states_not_in_policy": chosen.unseen,
    }
    variation = getattr(getattr(robot, "physics", None), "variation", None)
    data["randomized"] = None if variation is None else variation.to_dict()
    data["terrain"] = choice.terrain.spec
    data["stabilizer"] = choice.stabilizer
    if as_json:
        typer.echo(json.dumps(data))
    else:
        _print(data)
    if video_error is not None:
        raise fail(str(video_error), code=1)
    if data["falls"]:
        raise typer.Exit(1)


def _print(data: dict[str, Any]) -> None:
    for k, step in enumerate(data["actions"], 1):
        what = f"FELL: {step['fault']}" if step["fell"] else step["state"]
        typer.echo(
            f"{k:4d}  {step['action']:<10} {step['duration_s']:5.2f} s  "
            f"{step['forward_m'] * 100:+6.1f} cm  {step['rotation_rad']:+6.3f} rad  {what}"
        )
    typer.echo(
        f"{data['task']} on the {data['plant']} plant, seed {data['seed']}: "
        f"{data['translation_m']:+.3f} m, {data['rotation_rad']:+.3f} rad clockwise, axle "
        f"{data['axle_displacement_m']:.3f} m from its start, {data['falls']} falls, "
        f"{data['simulated_s']:.0f} s simulated"
    )
    unseen = data["policy"]["states_not_in_policy"]
    if unseen:
        typer.echo(
            f"policy: {unseen} of the {len(data['actions'])} actions were taken in states the "
            "policy does not name (each took the state's first valid action)"
        )
    else:
        typer.echo("policy: every state met is named in the policy")


def register(app: typer.Typer) -> None:
    app.command("walk")(walk_cmd)
