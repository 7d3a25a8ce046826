"""One call gives a learner's tuned model arguments and the env its entry describes (tuned_setup):
``tree_q_hyperparams(env_id)`` alone strips env_kwargs and env_wrapper, and applied to
``gym.make(env_id)`` (whose default is balance_assist=False) trains unaided with other actions."""

import gymnasium as gym
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from tree_agents.tuned import ALGO_CLASSES, algo_class, n_timesteps, tuned_entry, tuned_setup

# NNDelayedQ acts on the plain env (its joint action); its scale decisions are its own (``decision_space``).
DISCRETE = {"tree-q": gym.spaces.Discrete, "dqn": gym.spaces.Discrete, "nn-delayed-q": gym.spaces.Box,
            "ppo": gym.spaces.Box}  # fmt: skip


@pytest.mark.parametrize("env_id", ["HumanoidWalk-v0", "HumanoidWalkSlippery-v0"])
@pytest.mark.parametrize("algo", sorted(ALGO_CLASSES))
def test_the_call_builds_the_entrys_env_and_a_model_that_learns(algo, env_id):
    model_kwargs, env = tuned_setup(algo, env_id, seed=0)
    entry = tuned_entry(algo, env_id)
    assert env.get_attr("balance_assist") == [entry["env_kwargs"]["balance_assist"]] == [True]
    assert isinstance(env.action_space, DISCRETE[algo])
    assert model_kwargs["policy"] == entry["policy"]
    assert not {"env_kwargs", "env_wrapper", "n_timesteps", "n_envs"} & set(model_kwargs)
    model = algo_class(algo)(env=env, seed=0, device="cpu", **model_kwargs)
    for key in ("gamma", "learning_rate"):
        if key in entry:
            assert getattr(model, key) == entry[key]
    if algo != "ppo":  # PPO's first rollout alone is its n_steps; building it is the check here
        model.learn(30)
        assert model.num_timesteps >= 30
    assert n_timesteps(algo, env_id) == int(entry["n_timesteps"])
    env.close()


def test_env_kwargs_win_over_the_entry():
    _, env = tuned_setup("tree-q", "HumanoidWalk-v0", env_kwargs={"assist_kp": 750.0, "ground_friction": 0.5})
    base = env.envs[0].unwrapped
    assert base.balance_assist and base.ground_friction == 0.5
    env.close()


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="algo must be one of"):
        tuned_setup("a2c", "HumanoidWalk-v0")
    with pytest.raises(ValueError, match="NoSuchEnv-v0"):
        tuned_setup("tree-q", "NoSuchEnv-v0")
