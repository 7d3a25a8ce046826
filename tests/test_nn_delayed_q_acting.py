"""NNDelayedQ acts on a plain env with the env's own joint action, its clock and held decision in predict's state:
nothing of the agent's goes into the env, the nets (not the teacher) act, and its actor steps exactly like the
wrappers it replaces. Real PyBullet, the shipped v1 walker."""

import pathlib

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env.wrappers import ControllerCommandActions, ScaledControllerActions
from tree_agents.nn_delayed_q import NNDelayedQ, wrap_for_nn_delayed_q
from tree_agents.nn_delayed_q.make_env import wrap_commands_for_nn_delayed_q

ROOT = pathlib.Path(__file__).resolve().parents[1]


def layers(env: gym.Env) -> list[gym.Env]:
    out = [env]
    while isinstance(env, gym.Wrapper):
        env = env.env
        out.append(env)
    return out


def test_the_shipped_walker_acts_with_its_nets_and_leaves_the_env_alone():
    from humanoid_walk_cli.envs import make_env
    from humanoid_walk_cli.ladder.command import agent_source

    # As enjoy, compare and robustness build it: the run's env, then the agent on it.
    source = agent_source("nn-delayed-q", "HumanoidWalk-v1", str(ROOT / "pretrained"), 1, {}, 0, None, None)
    env = source.play_env(make_env("HumanoidWalk-v1", source.env_kwargs, source.env_wrapper))
    before = [set(vars(layer)) for layer in layers(env)]
    agent = source.build(env)
    fresh = source.play_env(make_env("HumanoidWalk-v1", source.env_kwargs, source.env_wrapper))
    assert isinstance(agent, NNDelayedQ)
    obs, _ = fresh.reset(seed=7)
    state, start, differ = None, True, 0.0
    for _ in range(150):
        state_in = agent.actor.restart(state, 1, np.array([start]))
        action, state = agent.predict(obs, state, np.array([start]), deterministic=True)
        assert action.shape == fresh.action_space.shape  # the env's own joint action
        # The teacher alone, from the same state and under the same held command, on the same observation.
        teacher = agent.actor.step(obs[None], state_in, state[2], np.zeros(1, dtype=bool)).actions[0]
        others = np.setdiff1d(np.arange(len(action)), agent.joint_index)
        np.testing.assert_array_equal(action[others], teacher[others])
        differ = max(differ, float(np.abs(action[agent.joint_index] - teacher[agent.joint_index]).max()))
        obs, _, terminated, truncated, _ = fresh.step(action)
        start = terminated or truncated
        assert not terminated
    assert differ > 1e-3, "the nets' entries equal the teacher's: the teacher acted, not the nets"
    # A reference env stepped as often, with no agent: the attributes stepping itself gives a layer.
    reference = source.play_env(make_env("HumanoidWalk-v1", source.env_kwargs, source.env_wrapper))
    reference.reset(seed=7)
    for _ in range(150):
        _, _, terminated, truncated, _ = reference.step(np.zeros(reference.action_space.shape, dtype=np.float32))
        if terminated or truncated:
            reference.reset()
    stepped = [set(vars(layer)) for layer in layers(reference)]
    reference.close()
    # Nothing of the agent's is in either env: no action wrapper, no new attribute, no reference to its parts.
    agent_parts = {id(agent), id(agent.policy), id(agent.policy.nets), id(agent.actor), id(agent.teacher)}
    for e, names_of in ((env, before), (fresh, stepped)):
        for layer, names in zip(layers(e), names_of):
            assert not isinstance(layer, (ScaledControllerActions, ControllerCommandActions))
            assert set(vars(layer)) == names, type(layer).__name__
            assert not agent_parts & {id(v) for v in vars(layer).values()}, type(layer).__name__
    env.close()
    fresh.close()


def test_the_actor_steps_like_the_scaled_wrapper_it_replaces():
    model = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", seed=0, walking_metrics=False)
    wrapped, plain = wrap_for_nn_delayed_q(gym.make("HumanoidWalk-v0")), gym.make("HumanoidWalk-v0")
    obs_w, _ = wrapped.reset(seed=5)
    obs_p, _ = plain.reset(seed=5)
    state, rng = model.actor.initial_state(1), np.random.default_rng(0)
    for _ in range(80):
        np.testing.assert_allclose(model.actor.observation(obs_p[None], state)[0], obs_w, atol=1e-6)
        decision = rng.integers(0, 3, size=(1, 6))  # the teacher's steps, scaled at random
        step = model.actor.step(obs_p[None], state, decision, np.zeros(1, dtype=bool))
        state = step.state
        obs_w, _, done_w, _, _ = wrapped.step(decision[0])
        obs_p, _, done_p, _, _ = plain.step(step.actions[0])
        assert done_w == done_p
        if done_w:
            break


def test_the_actor_steps_like_the_command_wrapper_it_replaces():
    def v1() -> gym.Env:
        from baselines import BalancedGait

        return gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())

    wrapped = wrap_commands_for_nn_delayed_q(v1(), controller="balanced", decision_interval=10)
    plain = v1()
    model = NNDelayedQ(
        "NNDelayedQPolicy", plain, teacher="balanced", commands="sustainable", decision_interval=10,
        net_inputs="balance", walking_metrics=False,
    )  # fmt: skip
    assert model.commands == wrapped.commands
    obs_w, _ = wrapped.reset(seed=4)
    obs_p, _ = plain.reset(seed=4)
    state, rng = model.actor.initial_state(1), np.random.default_rng(1)
    for _ in range(15):
        np.testing.assert_allclose(model.actor.observation(obs_p[None], state)[0], obs_w, atol=1e-6)
        command = np.array([[rng.integers(0, len(model.commands))]])
        obs_w, _, done_w, _, _ = wrapped.step(int(command[0, 0]))
        for _ in range(10):
            step = model.actor.step(obs_p[None], state, command, np.zeros(1, dtype=bool))
            state = step.state
            obs_p, _, done_p, _, _ = plain.step(step.actions[0])
            if done_p:
                break
        assert done_w == done_p
        if done_w:
            break
    np.testing.assert_allclose(model.actor.observation(obs_p[None], state)[0], obs_w, atol=1e-6)
