"""NNDelayedQ in the real env with the real hand-coded gait as teacher: imitation, phase 2, logs,
save/load, options and bad arguments. Budgets are CI-sized (a few thousand control steps)."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env.wrappers import SAGITTAL_LEG_JOINTS, ControllerCommandActions, ScaledControllerActions
from tree_agents.nn_delayed_q import NNDelayedQ, wrap_for_nn_delayed_q
from tree_agents.tuned import tuned_entry, tuned_setup


class CountSteps(BaseCallback):
    def __init__(self) -> None:
        super().__init__()
        self.calls = 0
        self.started = self.ended = False

    def _on_training_start(self) -> None:
        self.started = True

    def _on_step(self) -> bool:
        self.calls += 1
        return True

    def _on_training_end(self) -> None:
        self.ended = True


def wrapper_chain(env: gym.Env) -> list[gym.Env]:
    chain = [env]
    while isinstance(env, gym.Wrapper):
        env = env.env
        chain.append(env)
    return chain


def scalar_tags(log_dir: Path) -> set[str]:
    tags: set[str] = set()
    for event_file in log_dir.rglob("events.out.tfevents.*"):
        accumulator = EventAccumulator(str(event_file))
        accumulator.Reload()
        tags |= set(accumulator.Tags()["scalars"])
    return tags


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A model past both phases on the slippery ground, with its tensorboard run and step counter."""
    log_dir = tmp_path_factory.mktemp("tb")
    counter = CountSteps()
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        "HumanoidWalkSlippery-v0",
        seed=0,
        delay=5,
        imitation_chunk_size=500,
        tensorboard_log=str(log_dir),
    )
    model.learn(2000, callback=counter, imitation_fraction=0.5, log_interval=1, progress_bar=True)
    return model, log_dir, counter


def test_imitation_error_ends_well_below_predicting_the_mean():
    th.manual_seed(0)
    model = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalkSlippery-v0", seed=0, walking_metrics=False)
    model.learn(3000, imitation_fraction=1.0)
    first_steps, _, first = model.imitation_history[0]
    last_steps, last_mse, last = model.imitation_history[-1]
    assert first_steps == 500 and last_steps == 3000
    # Relative MSE 1.0 is the error of always predicting the mean step.
    assert np.all(first > 0.5), first
    assert np.all(last < 0.3), last
    assert np.all(last_mse < 1e-2)  # rad^2 per step: the steps are a few hundredths of a radian
    assert [t for t, _, _ in model.imitation_history] == list(range(500, 3001, 500))
    # The budget ran out before the (strict) default threshold was met: phase 1 is over all the same.
    assert model.imitation_done and not model.imitation_converged


def test_phase_two_runs_and_logs(trained):
    model, log_dir, counter = trained
    assert model.imitation_done
    assert counter.started and counter.ended and counter.calls == 2000 == model.num_timesteps
    # The Q-learner was updated, from its all-zero start.
    assert np.count_nonzero(model.q_table) > 0
    assert model.q_table.shape == (model.encoder.n_states, 6, 3)
    # Phase 2 drove the agent's own training env with the nets; the env it was given holds nothing of it.
    assert model._training_env is not None and model._training_env.nets_share == 1.0
    for layer in wrapper_chain(model.get_env().envs[0]):
        assert not isinstance(layer, (ScaledControllerActions, ControllerCommandActions))
    tags = scalar_tags(log_dir)
    for joint in SAGITTAL_LEG_JOINTS:
        assert f"imitation/{joint}_mse" in tags
    for key in ("rollout/ep_rew_mean", "rollout/ep_len_mean", "rollout/exploration_rate", "time/fps"):
        assert key in tags, sorted(tags)
    assert any(tag.startswith("walk/") for tag in tags), sorted(tags)


def rollout(model: NNDelayedQ, env: gym.Env, seed: int, n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    obs, _ = env.reset(seed=seed)
    observations, actions = [], []
    state, start = None, True
    for _ in range(n_steps):
        action, state = model.predict(obs, state, np.array([start]), deterministic=True)
        observations.append(obs.copy())
        actions.append(np.asarray(action).copy())
        obs, _, terminated, truncated, _ = env.step(action)
        start = terminated or truncated
        if start:
            obs, _ = env.reset()
    return np.array(observations), np.array(actions)


def test_save_load_gives_identical_actions(trained, tmp_path):
    model, _, _ = trained
    path = tmp_path / "nn_delayed_q.zip"
    model.save(path)
    loaded = NNDelayedQ.load(path, env=gym.make("HumanoidWalkSlippery-v0"))
    np.testing.assert_array_equal(loaded.q_table, model.q_table)
    assert loaded.imitation_done and loaded.delay == 5
    assert loaded.policy.nets is not model.policy.nets
    np.testing.assert_array_equal(loaded.policy.nets.max_steps, model.policy.nets.max_steps)
    # Two fresh plain envs, one driven by the saved model, one by the loaded one: the same seed then gives
    # the same walk, joint action by joint action.
    obs_a, act_a = rollout(model, gym.make("HumanoidWalkSlippery-v0"), seed=3, n_steps=300)
    obs_b, act_b = rollout(loaded, gym.make("HumanoidWalkSlippery-v0"), seed=3, n_steps=300)
    np.testing.assert_array_equal(act_a, act_b)
    np.testing.assert_array_equal(obs_a, obs_b)
    assert act_a.shape == (300, 17)  # the env's own joint action
    features = loaded.reader.features(obs_a, np.zeros(len(obs_a)))
    np.testing.assert_array_equal(loaded.policy.nets.predict_steps(features), model.policy.nets.predict_steps(features))
    # Loaded without an env it has no teacher yet (the teacher reads the body): set_env brings it.
    bare = NNDelayedQ.load(path)
    with pytest.raises(ValueError, match="set_env"):
        bare.predict(obs_a[0], deterministic=True)
    bare.set_env(gym.make("HumanoidWalkSlippery-v0"))
    _, act_c = rollout(bare, gym.make("HumanoidWalkSlippery-v0"), seed=3, n_steps=50)
    np.testing.assert_array_equal(act_c, act_a[:50])


def test_zero_table_breaks_ties_at_random_when_exploring_and_to_scale_one_when_greedy():
    model = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", seed=0)
    view = model.actor.observation(model.get_env().reset(), model.actor.initial_state(1))
    greedy = np.array([model.policy.greedy_action(view) for _ in range(5)])
    assert np.all(greedy == model.unit_action)  # 1.0 is scales[1]
    explored = np.array([model._explore(view, 0.0) for _ in range(200)])
    assert set(np.unique(explored)) == {0, 1, 2}
    # predict holds the decision in its state: greedy, every joint at scale 1.0 (the nets unchanged).
    _, state = model.predict(model.get_env().reset(), deterministic=True)
    assert np.all(state[2] == model.unit_action)


def test_options_past_the_paper_run():
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        "HumanoidWalk-v0",
        seed=1,
        coordinated=True,
        phase_encoding="sincos",
        lean_thresholds=(-0.1, 0.1),
        imitation_chunk_size=300,
        walking_metrics=False,
    )
    assert model.decision_space == gym.spaces.Discrete(3**6)
    assert model.reader.n_inputs == 10
    model.learn(1200, imitation_fraction=0.5)
    assert model.imitation_done
    assert model.q_table.shape == (model.encoder.gait.n_states * 3, 1, 729)
    assert np.count_nonzero(model.q_table) > 0


def test_balance_inputs_and_a_richer_state_run_both_phases():
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        "HumanoidWalk-v0",
        seed=2,
        net_inputs="balance",
        state_bins="balance",
        net_output="target",
        phase_encoding="sincos",
        imitation_chunk_size=300,
        walking_metrics=False,
    )
    # sin/cos phase, 2 contacts, 8 balance entries (target nets leave the joint angles out)
    assert model.reader.n_inputs == 12
    assert model.encoder.n_states == model.encoder.gait.n_states * 3**4
    model.learn(1200, imitation_fraction=0.5)
    assert model.imitation_done
    assert np.count_nonzero(model.q_table) > 0
    # The paper's nets keep their 9 inputs beside the option.
    paper = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", net_inputs="paper", _init_setup_model=True)
    assert paper.reader.n_inputs == 9
    obs = model.actor.observation(model.get_env().reset(), model.actor.initial_state(1))
    states = model.encoder.encode(obs)
    assert np.all((0 <= states) & (states < model.encoder.n_states))


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"net_inputs": "vision"}, "net_inputs"),
        ({"state_bins": "everything"}, "state_bins"),
        ({"state_bins": {"torso_pitch": (0.2, 0.1)}}, "state_bins"),
        ({"state_bins": {"no_such_entry": (0.0,)}}, "state_bins"),
        ({"delay": 0}, "delay"),
        ({"delay": 2.5}, "delay"),
        ({"joints": ["right_hip_y", "no_such_joint"]}, "joints"),
        ({"scales": (0.0, 1.0, 1.2)}, "scales"),
        ({"scales": (-0.8, 1.0)}, "scales"),
        ({"scales": (0.8, 1.2)}, "scales"),
        ({"phase_encoding": "fourier"}, "phase_encoding"),
        ({"net_output": "torque"}, "net_output"),
        ({"imitation_fraction": 1.5}, "imitation_fraction"),
        ({"gamma": 2.0}, "gamma"),
        ({"lean_thresholds": (0.1, -0.1)}, "lean_thresholds"),
    ],
)
def test_bad_arguments_raise_value_errors_naming_them(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", **kwargs)


def test_a_wrapped_env_must_agree_with_the_arguments():
    env = wrap_for_nn_delayed_q("HumanoidWalk-v0")
    with pytest.raises(ValueError, match="coordinated"):
        NNDelayedQ("NNDelayedQPolicy", env, coordinated=True)
    with pytest.raises(ValueError, match="scales"):
        NNDelayedQ("NNDelayedQPolicy", env, scales=(0.5, 1.0, 1.5))


@pytest.mark.parametrize("env_id", ["HumanoidWalk-v0", "HumanoidWalkSlippery-v0"])
def test_hyperparameter_file_builds_the_model(env_id):
    entry = tuned_entry("nn-delayed-q", env_id)
    assert entry["n_timesteps"] >= 1000
    assert entry["env_wrapper"] == []  # the plain env: the agent builds its own training env
    model_kwargs, env = tuned_setup("nn-delayed-q", env_id, seed=0)  # the entry's env: aid on
    assert env.get_attr("balance_assist") == [True]
    model = NNDelayedQ(env=env, **model_kwargs)
    assert model.delay == entry["delay"] and model.phase_encoding == entry["phase_encoding"]
    env.close()


def test_target_nets_cannot_drift_over_a_cycle():
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        "HumanoidWalk-v0",
        seed=2,
        net_output="target",
        phase_encoding="sincos",
        imitation_chunk_size=400,
        walking_metrics=False,
    )
    # The phase alone: with the joint angles the nets would copy the measured pose.
    assert model.reader.n_inputs == 2
    model.learn(900, imitation_fraction=1.0)
    assert model.imitation_history[-1][2].max() < 1.0  # better than the mean target already
    # Each step is f(next phase) - f(phase): over a whole cycle they telescope to zero, so the
    # integrated targets return to where the cycle began, whatever the nets' error.
    controller = model.make_controller()
    obs = model.get_env().reset()[0]
    steps = np.array([controller.propose(obs, k / model.cycle_steps) for k in range(model.cycle_steps)])
    np.testing.assert_allclose(steps[:, model.joint_index].sum(axis=0), 0.0, atol=1e-9)
    assert np.abs(steps[:, model.joint_index]).max() > 1e-3  # and they do move the joints
    # The paper's step nets carry no such guarantee: their cycle sum is their accumulated error.
    offsets = model.policy.nets.offsets
    assert np.any(np.abs(offsets) > 0.05)  # targets are not centred on 0, steps are


def test_a_budget_below_one_chunk_still_trains_and_scales_the_nets():
    model = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", seed=0, walking_metrics=False)
    model.learn(400, imitation_fraction=0.5)  # 200 examples, chunks of 500
    assert [t for t, _, _ in model.imitation_history] == [200]
    assert np.all(model.policy.nets.max_steps < 0.5)  # set from the gait's steps, not left at 1 rad
    assert model.num_timesteps == 400


def test_a_feedback_teacher_behind_commands_runs_both_phases_and_saves(tmp_path):
    """NNDelayedQ over ControllerCommandActions: the nets imitate the teacher's actions, phase 2 picks
    its command. The teacher here is the commanded hand-coded gait (v0, with the aid); BalancedGait on
    v1 takes the same path (``wrap_commands_for_nn_delayed_q(controller="balanced")``)."""
    from tree_agents.nn_delayed_q.make_env import wrap_commands_for_nn_delayed_q

    env = wrap_commands_for_nn_delayed_q("HumanoidWalk-v0", controller="hand-coded", balance_assist=True)
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        env,
        seed=0,
        net_inputs="balance",
        imitation_chunk_size=1000,
        imitation_gradient_steps=300,
        delay=2,
        walking_metrics=False,
    )
    n_commands = len(model.commands)
    assert model.decision_space == gym.spaces.Discrete(n_commands)
    assert model.q_table.shape == (model.encoder.n_states, 1, n_commands)
    # sin/cos? no: linear phase (1) + contacts (2) + 6 joint angles + 8 balance entries + 2 command values
    assert model.reader.n_inputs == 1 + 2 + 6 + 8 + 2
    model.learn(400, imitation_fraction=0.5)
    assert model.imitation_done and len(model.imitation_history) >= 2
    # Trained on the first chunk, the nets score the second far better than before training.
    first, last = model.imitation_history[0][2], model.imitation_history[-1][2]
    assert np.all(last < 0.5 * first)
    assert np.count_nonzero(model.q_table) > 0
    # The nets drive the walk on a plain env (its own joint action, the clock in predict's state): with the aid
    # they walk on.
    venv = model.get_env()
    obs, state, starts = venv.reset(), None, np.array([True])
    for _ in range(600):  # 60 decisions of 10 control steps
        action, state = model.predict(obs, state, starts, deterministic=True)
        obs, _, starts, infos = venv.step(action)
        assert not starts[0]
    assert infos[0]["x_position"] > 5.0
    model.save(tmp_path / "cmd.zip")
    loaded = NNDelayedQ.load(tmp_path / "cmd.zip", env=venv)
    np.testing.assert_array_equal(
        loaded.predict(obs, state, deterministic=True)[0], model.predict(obs, state, deterministic=True)[0]
    )
    with pytest.raises(ValueError, match="scales"):
        NNDelayedQ("NNDelayedQPolicy", wrap_commands_for_nn_delayed_q("HumanoidWalk-v0", "hand-coded"), scales=(1.0,))
