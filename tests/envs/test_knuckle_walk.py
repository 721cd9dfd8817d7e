import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import dexmo.envs  # noqa: F401  (registers the environment)
from dexmo.envs.knuckle_walk import GymSession, KnuckleWalkEnv
from dexmo.knuckle.exceptions import InvalidActionError
from dexmo.learn.experiment import EPISODE_LENGTH, learn, learning_loop
from dexmo.learn.qlearning import QLearner
from dexmo.plants.quasistatic import QuasiStaticPlant


def test_registered_and_passes_the_env_checker():
    env = gym.make("dexmo/KnuckleWalk-v1")
    assert env.spec is not None and env.spec.max_episode_steps == EPISODE_LENGTH == 25
    assert env.action_space == gym.spaces.Discrete(25)
    assert env.observation_space == gym.spaces.MultiBinary(11)
    check_env(env.unwrapped, skip_render_check=True)


def test_mask_and_invalid_action_error():
    env = KnuckleWalkEnv()
    obs, info = env.reset(seed=0)
    assert obs.tolist() == [1] + [0] * 10
    mask = info["action_mask"]
    assert mask.sum() == 5  # actions 1-5 from the stable quadruped (Table III row 1)
    invalid = int(np.flatnonzero(mask == 0)[0])
    with pytest.raises(InvalidActionError, match=r"C\(1, "):
        env.step(invalid)


def test_task_option_and_bad_input():
    env = KnuckleWalkEnv()
    env.reset(options={"task": "ccw"})
    assert env.task.name == "ccw"
    with pytest.raises(ValueError, match="unknown task"):
        env.reset(options={"task": "fly"})
    with pytest.raises(ValueError, match="unknown plant"):
        KnuckleWalkEnv(plant="hydraulic")


def test_learning_through_the_env_equals_learning_directly():
    direct = learn(QuasiStaticPlant(), "forward", seed=4)
    env = KnuckleWalkEnv("forward", plant=QuasiStaticPlant)
    learner = QLearner(env.action_space.n, seed=4)
    converged, steps = learning_loop(GymSession(env, seed=4), learner)
    assert (converged, steps) == (direct.converged, direct.convergence_steps)
    assert learner.q.keys() == direct.q.keys()
    for s in direct.q:
        np.testing.assert_array_equal(learner.q[s], direct.q[s])


def test_made_environment_truncates_after_an_episode():
    env = gym.make("dexmo/KnuckleWalk-v1")
    _, info = env.reset(seed=1)
    rng = np.random.default_rng(1)
    for step in range(1, EPISODE_LENGTH + 1):
        action = int(rng.choice(np.flatnonzero(info["action_mask"])))
        _, _, terminated, truncated, info = env.step(action)
        assert not terminated
        assert truncated == (step == EPISODE_LENGTH)


def test_minus_one_gives_one_continuing_episode():
    env = gym.make("dexmo/KnuckleWalk-v1", max_episode_steps=-1)
    _, info = env.reset(seed=2)
    rng = np.random.default_rng(2)
    for _ in range(3 * EPISODE_LENGTH):
        action = int(rng.choice(np.flatnonzero(info["action_mask"])))
        _, _, terminated, truncated, info = env.step(action)
        assert not terminated and not truncated


def test_action_masks_follow_the_maskable_ppo_convention():
    env = gym.make("dexmo/KnuckleWalk-v1")
    _, info = env.reset(seed=3)
    rng = np.random.default_rng(3)
    for _ in range(30):
        masks = env.get_wrapper_attr("action_masks")()
        assert masks.dtype == bool and masks.shape == (env.action_space.n,)
        np.testing.assert_array_equal(masks, info["action_mask"].astype(bool))
        _, _, _, truncated, info = env.step(int(rng.choice(np.flatnonzero(masks))))
        if truncated:
            _, info = env.reset()


def test_rgb_array_frames_show_the_configuration():
    env = gym.make("dexmo/KnuckleWalk-v1", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (400, 400, 3) and first.dtype == np.uint8
    assert first.std() > 5  # not a blank frame
    labels = env.unwrapped.action_labels
    env.step(labels.index("3"))
    env.step(labels.index("4+8"))  # the left endpoint is raised: the picture changes
    assert np.abs(env.render().astype(int) - first).sum() > 0
    plain = gym.make("dexmo/KnuckleWalk-v1")
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ValueError, match="unknown render_mode 'human'"):
        KnuckleWalkEnv(render_mode="human")


def test_one_element_arrays_are_actions_and_other_shapes_are_named():
    env = KnuckleWalkEnv()
    env.reset(seed=0)
    k = env.action_labels.index("3")
    obs, *_ = env.step(np.array([k]))
    assert obs[2] == 1
    for bad in (np.array([1, 2]), 2.5, 25, -1, "3"):
        with pytest.raises(ValueError, match="is not an index into the 25 allowable actions"):
            env.step(bad)


def test_vector_env_samples_valid_actions_with_the_mask():
    envs = gym.make_vec("dexmo/KnuckleWalk-v1", num_envs=2, vectorization_mode="sync")
    _, info = envs.reset(seed=0)
    for _ in range(10):
        mask = tuple(m.astype(np.int8) for m in info["action_mask"])
        actions = envs.action_space.sample(mask=mask)
        _, _, _, _, info = envs.step(actions)  # never an invalid action
    envs.close()


def test_the_mujoco_plant_is_seeded_by_reset_and_walks():
    env = gym.make("dexmo/KnuckleWalk-v1", plant="mujoco").unwrapped
    obs, info = env.reset(seed=3)
    assert obs.tolist() == [1] + [0] * 10
    forward = env.action_labels.index("4")
    _, reward, terminated, _, step_info = env.step(forward)
    assert not terminated and step_info["forward"] > 0.015 and reward > 0.0
    first = env.plant.physics.data.qpos.copy()
    env.reset(seed=3)
    env.step(forward)
    assert np.array_equal(env.plant.physics.data.qpos, first)  # same seed, same episode
    env.reset(seed=4)
    env.step(forward)
    assert not np.array_equal(env.plant.physics.data.qpos, first)
    frame = env.render() if env.render_mode else None
    assert frame is None
    env.close()


@pytest.mark.parametrize("lost", [False, True])
def test_a_fall_terminates_the_episode_with_the_fall_reward(lost):
    from dexmo.knuckle.exceptions import PlantFault, StanceLost
    from dexmo.knuckle.plant import FALLEN
    from dexmo.learn.experiment import FALL_REWARD

    fault = StanceLost if lost else PlantFault

    class Falls(QuasiStaticPlant):
        def execute(self, action):
            if 2 in action.controllers:
                raise fault("stabilize_left_tripod: the robot fell (test)")
            return super().execute(action)

    env = KnuckleWalkEnv(plant=Falls)
    env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_labels.index("2"))
    assert terminated and not truncated and reward == FALL_REWARD
    assert tuple(obs) == FALLEN and info["action_mask"].sum() == 0
    assert "fell (test)" in info["fault"]
    assert info["stance_lost"] is lost  # a stance loss ends the episode too, and says so


def test_reel_needs_the_mujoco_plant():
    with pytest.raises(ValueError, match="reel"):
        KnuckleWalkEnv(reel_kg=5.0)
