"""VecNormalize in the CLI as rl-zoo3 applies it: ``normalize:`` wraps the training envs, the statistics are saved
as ``<run>/<env>/vecnormalize.pkl`` and ``enjoy``, ``compare`` (its evaluation of a trained run and its plays of
shipped walkers) and ``ladder`` load them frozen. Real training (a tiny budget), real PyBullet."""

from __future__ import annotations

import pathlib
import pickle
import shutil

import numpy as np
import pytest
import yaml
from stable_baselines3.common.vec_env import VecEnvWrapper, VecNormalize

from humanoid_walk_cli.algos import get_algo
from humanoid_walk_cli.compare.shipped import ShippedPlay, play_shipped
from humanoid_walk_cli.enjoy import find_run, load_agent, normalized, read_config, watch
from humanoid_walk_cli.envs import make_env, make_vec_env
from humanoid_walk_cli.ladder.command import agent_and_env
from humanoid_walk_cli.normalize import normalize_kwargs, stats_path
from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.train import TrainConfig, execute, played_venv, prepare

ENV_ID = "HumanoidWalk-v1"
ENTRY = "HumanoidWalk-v1-residual"
#: Small rollouts: a tiny budget still runs PPO's update (and the statistics see every step).
TINY = {"n_steps": 64, "batch_size": 64, "n_epochs": 1}


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    """A residual PPO trained for 256 agent steps on 2 envs, with a short evaluation (compare's path)."""
    folder = tmp_path_factory.mktemp("logs")
    run = prepare(
        TrainConfig(
            "ppo", ENV_ID, n_timesteps=256, seed=3, log_folder=str(folder), yaml_entry=ENTRY, hyperparams=TINY,
            eval_steps=60,
        )
    )  # fmt: skip
    summary = execute(run)
    assert summary.evaluation is not None and not summary.interrupted
    return folder


def _played_by_hand(folder: pathlib.Path, algo: str, seed: int, stats: str | None, best: bool = False):
    """One greedy episode of the run, played here: through ``stats`` (a file in the run folder, frozen) or, with
    None, on the raw observations."""
    from humanoid_walk_cli.enjoy import _episode
    from humanoid_walk_cli.normalize import NormalizedObservations

    run_dir = find_run(str(folder), algo, ENV_ID)
    config = read_config(run_dir, ENV_ID)
    env = make_env(ENV_ID, config["env_kwargs"], config["env_wrapper"])
    if stats is not None:
        env = NormalizedObservations(env, run_dir / stats)
    try:
        agent = load_agent(get_algo(algo), run_dir, ENV_ID, config, env, best)
        result = _episode(agent, env, True, seed)
    finally:
        env.close()
    return result.distance, result.length, result.fell


def _saved(folder: pathlib.Path) -> VecNormalize:
    """The statistics as saved (unpickled, no env attached)."""
    with stats_path(find_run(str(folder), "ppo", ENV_ID), ENV_ID).open("rb") as stream:
        return pickle.load(stream)


def test_train_saves_the_statistics_it_trained_with(trained: pathlib.Path) -> None:
    run_dir = find_run(str(trained), "ppo", ENV_ID)
    config = read_config(run_dir, ENV_ID)
    assert config["normalize"] == {"norm_obs": True, "norm_reward": False}  # rl-zoo3's key, as the YAML wrote it
    saved = _saved(trained)
    assert saved.norm_obs and not saved.norm_reward
    # Every training step updated them (2 envs x 256 steps, and the resets), and they are not the defaults.
    assert saved.obs_rms.count > 256
    assert np.any(saved.obs_rms.mean != 0) and np.any(saved.obs_rms.var != 1)


def test_enjoy_plays_with_the_saved_statistics_frozen(trained: pathlib.Path) -> None:
    run_dir = find_run(str(trained), "ppo", ENV_ID)
    config = read_config(run_dir, ENV_ID)
    saved = _saved(trained)
    env = normalized(make_env(ENV_ID, config["env_kwargs"], config["env_wrapper"]), run_dir, ENV_ID, config)
    try:
        normalizer = env.normalizer
        assert not normalizer.training and not normalizer.norm_reward
        np.testing.assert_array_equal(normalizer.obs_rms.mean, saved.obs_rms.mean)
        np.testing.assert_array_equal(normalizer.obs_rms.var, saved.obs_rms.var)
        agent = load_agent(get_algo("ppo"), run_dir, ENV_ID, config, env)
        raw, _ = env.env.reset(seed=5)
        seen = normalizer.normalize_obs(raw)
        obs, _ = env.reset(seed=5)
        np.testing.assert_array_equal(obs, seen)  # the wrapper hands the policy the normalised observation
        for _ in range(30):
            obs, *_ = env.step(agent.predict(obs, deterministic=True)[0])
        # Frozen: playing does not move them.
        np.testing.assert_array_equal(normalizer.obs_rms.mean, saved.obs_rms.mean)
        # The policy acts on the normalised observation: played on the raw one it does something else.
        with_stats, _ = agent.predict(seen, deterministic=True)
        without, _ = agent.predict(raw, deterministic=True)
        assert not np.allclose(with_stats, without)
    finally:
        env.close()
    (result,) = watch(str(trained), "ppo", ENV_ID, seed=5)
    # enjoy's episode is the one played with the saved statistics, and not the one on raw observations.
    played = (result.distance, result.length, result.fell)
    assert played == _played_by_hand(trained, "ppo", 5, f"{ENV_ID}/vecnormalize.pkl")
    assert played != _played_by_hand(trained, "ppo", 5, None)


def test_enjoy_refuses_a_normalised_run_without_its_statistics(trained: pathlib.Path, tmp_path: pathlib.Path) -> None:
    copy = tmp_path / "ppo" / f"{ENV_ID}_1"
    shutil.copytree(find_run(str(trained), "ppo", ENV_ID), copy)
    stats_path(copy, ENV_ID).unlink()
    with pytest.raises(UsageError, match=r"vecnormalize\.pkl"):
        watch(str(tmp_path), "ppo", ENV_ID)


def test_compare_and_ladder_load_the_saved_statistics(trained: pathlib.Path) -> None:
    saved = _saved(trained)
    run_dir = find_run(str(trained), "ppo", ENV_ID)
    config = read_config(run_dir, ENV_ID)
    # compare's evaluation of a trained run (train.evaluate) plays through played_venv ...
    run = prepare(
        TrainConfig("ppo", ENV_ID, seed=3, log_folder=str(trained), yaml_entry=ENTRY, hyperparams=TINY, run_id=1)
    )
    venv = played_venv(run, make_vec_env(ENV_ID, run.env_kwargs, run.settings.env_wrapper, n_envs=2))
    try:
        assert isinstance(venv, VecNormalize) and not venv.training and not venv.norm_reward
        np.testing.assert_array_equal(venv.obs_rms.mean, saved.obs_rms.mean)
    finally:
        venv.close()
    # ... the ladder through agent_and_env ...
    _, ladder_venv, _ = agent_and_env("ppo", ENV_ID, str(trained), 0, {})
    try:
        assert isinstance(ladder_venv, VecNormalize) and not ladder_venv.training
        np.testing.assert_array_equal(ladder_venv.obs_rms.var, saved.obs_rms.var)
    finally:
        ladder_venv.close()
    # ... and a shipped walker (the same layout) through play_shipped, whose evaluation it reports.
    summary = play_shipped(ShippedPlay("ppo", ENV_ID, str(trained), seed=0, eval_steps=60))
    assert summary.algo == "ppo-shipped" and summary.evaluation is not None
    assert summary.evaluation["assist_kp"] == 0.0
    assert config["env_kwargs"]["balance_assist"] is False


@pytest.mark.parametrize(
    "value",
    ["yes", 1, [True], {"norm_obs": 1}, {"norm_reward": "no"}, {"clip_obs": -1.0}, {"gamma": 1.5}, {"venv": None}],
)
def test_bad_normalize_values_are_refused_naming_it(value: object) -> None:
    with pytest.raises(ValueError, match="normalize"):
        normalize_kwargs(value)
    with pytest.raises(ValueError, match="normalize"):
        prepare(TrainConfig("ppo", ENV_ID, yaml_entry=ENTRY, hyperparams={"normalize": value}))


def test_normalize_follows_rl_zoo3() -> None:
    assert normalize_kwargs(None) is None and normalize_kwargs(False) is None
    assert normalize_kwargs(True) == {}
    # The algorithm's gamma becomes the reward normaliser's discount, unless the entry sets one.
    assert normalize_kwargs(True, gamma=0.95) == {"gamma": 0.95}
    assert normalize_kwargs({"norm_reward": False, "gamma": 0.9}, gamma=0.99) == {"norm_reward": False, "gamma": 0.9}
    settings = prepare(TrainConfig("ppo", ENV_ID, yaml_entry=ENTRY)).settings
    assert settings.normalize == {"norm_obs": True, "norm_reward": False, "gamma": 0.99}
    assert "normalize" not in settings.algo_kwargs
    # A fixed policy acts on the raw observation: normalize is refused for it.
    with pytest.raises(ValueError, match="normalize"):
        prepare(TrainConfig("balanced-gait", ENV_ID, hyperparams={"normalize": True}))


def test_the_residual_entries_hold_the_probe_settings() -> None:
    from baselines.balanced_gait import BalancedGait

    for algo in ("ppo", "sac"):
        for env_id, target in ((ENV_ID, 1.5), ("HumanoidWalkSlippery-v1", 0.8)):
            run = prepare(TrainConfig(algo, env_id, yaml_entry=f"{env_id}-residual"))
            assert run.env_kwargs == BalancedGait.env_kwargs()
            ((path, kwargs),) = run.settings.env_wrapper[0].items()
            assert path == "baselines.residual.wrap_residual" and kwargs["scale"] == 0.15
            assert kwargs["reward"] == {"target_speed": target, "fall_penalty": 5.0, "energy_weight": 0.0}
            assert run.settings.n_envs == 2 and run.settings.normalize["norm_reward"] is False
    ppo = prepare(TrainConfig("ppo", ENV_ID, yaml_entry=ENTRY)).settings.algo_kwargs
    assert {k: ppo[k] for k in ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda")} == {
        "n_steps": 1024, "batch_size": 256, "n_epochs": 5, "gamma": 0.99, "gae_lambda": 0.95,
    }  # fmt: skip  (SB3's defaults where the probe kept them: none of HumanoidWalk-v1's entry leaks in)
    assert ppo["policy_kwargs"] == {"net_arch": [64, 64], "log_std_init": -1.0}


def test_sac_trains_saves_and_plays_with_its_statistics(tmp_path: pathlib.Path) -> None:
    hyper = {"learning_starts": 50, "batch_size": 32, "buffer_size": 1000}
    config = TrainConfig("sac", ENV_ID, n_timesteps=120, seed=0, log_folder=str(tmp_path), yaml_entry=ENTRY)
    run = prepare(TrainConfig(**{**config.__dict__, "hyperparams": hyper}))
    summary = execute(run)
    assert summary.model_path and pathlib.Path(summary.model_path).exists()
    assert stats_path(run.run_dir, ENV_ID).exists()
    config = yaml.safe_load((run.run_dir / ENV_ID / "config.yml").read_text())
    assert config["algo"] == "sac" and config["buffer_size"] == 1000
    (result,) = watch(str(tmp_path), "sac", ENV_ID, seed=1)
    by_hand = _played_by_hand(tmp_path, "sac", 1, f"{ENV_ID}/vecnormalize.pkl")
    assert (result.distance, result.length, result.fell) == by_hand  # enjoy plays with the saved statistics


def test_greedy_evaluations_while_training_give_a_curve_and_keep_the_best(tmp_path: pathlib.Path) -> None:
    from humanoid_walk_cli.eval_curve import EVALUATIONS_FILE, read_evaluations

    run = prepare(
        TrainConfig("ppo", ENV_ID, n_timesteps=128, seed=1, log_folder=str(tmp_path), yaml_entry=ENTRY,
                    hyperparams=TINY, eval_freq=128)
    )  # fmt: skip
    execute(run)
    curve = read_evaluations(run.run_dir / EVALUATIONS_FILE)
    assert curve["agent_steps"] == [0.0, 128.0]  # where it starts from, then every 128 agent steps
    assert all(d > 10.0 for d in curve["mean_distance"]) and curve["episodes"] == [1.0, 1.0]  # over BalancedGait
    assert 0.0 in curve["falls"]  # a full episode (BalancedGait's walk, barely changed) keeps its model ...
    assert (run.run_dir / "best_model.zip").exists() and (run.run_dir / "best_vecnormalize.pkl").exists()
    (result,) = watch(str(tmp_path), "ppo", ENV_ID, seed=4, load_best=True)
    # --load-best plays best_model.zip through best_vecnormalize.pkl, the statistics it was kept with.
    best = _played_by_hand(tmp_path, "ppo", 4, "best_vecnormalize.pkl", best=True)
    assert (result.distance, result.length, result.fell) == best and result.distance > 10.0
    with pytest.raises(ValueError, match="--eval-freq"):
        prepare(TrainConfig("ppo", ENV_ID, yaml_entry=ENTRY, eval_freq=-1))


class _RawObservations(VecEnvWrapper):
    """Keeps every observation the env gives, before any normalisation above it."""

    def __init__(self, venv) -> None:
        super().__init__(venv)
        self.seen: list[np.ndarray] = []

    def reset(self):
        obs = self.venv.reset()
        self.seen.append(obs.copy())
        return obs

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        self.seen.append(obs.copy())
        return obs, rewards, dones, infos


def test_evaluations_while_training_normalise_with_trainings_settings_and_statistics(tmp_path: pathlib.Path) -> None:
    """--eval-freq picks the best model: it must see what training's policy sees. A YAML's clip_obs 0.5 and
    epsilon 0.25 apply to the evaluation too (VecNormalize's defaults are 10 and 1e-8)."""
    from stable_baselines3.common.logger import configure

    from humanoid_walk_cli.eval_curve import GreedyEvalCallback
    from humanoid_walk_cli.normalize import load_for_eval

    norm = {"norm_obs": True, "norm_reward": False, "clip_obs": 0.5, "epsilon": 0.25}
    run = prepare(
        TrainConfig("ppo", ENV_ID, n_timesteps=128, seed=2, log_folder=str(tmp_path), yaml_entry=ENTRY,
                    hyperparams={**TINY, "normalize": norm})
    )  # fmt: skip
    execute(run)
    train_norm = load_for_eval(make_vec_env(ENV_ID, run.env_kwargs, run.settings.env_wrapper, n_envs=2),
                               stats_path(run.run_dir, ENV_ID))  # fmt: skip
    assert (train_norm.clip_obs, train_norm.epsilon) == (0.5, 0.25) and train_norm.obs_rms.count > 128
    model = load_agent(get_algo("ppo"), run.run_dir, ENV_ID, read_config(run.run_dir, ENV_ID), train_norm)
    assert model.get_vec_normalize_env() is train_norm
    raw: list[_RawObservations] = []

    def make_venv():
        raw.append(_RawObservations(make_vec_env(ENV_ID, run.env_kwargs, run.settings.env_wrapper, n_envs=1)))
        return raw[-1]

    policy_saw: list[np.ndarray] = []
    predict = model.predict

    def recording_predict(obs, *args, **kwargs):
        policy_saw.append(np.array(obs, copy=True))
        return predict(obs, *args, **kwargs)

    model.predict = recording_predict
    model.set_logger(configure(None, []))
    callback = GreedyEvalCallback(make_venv, run.run_dir, every=1, episodes=1, seed=7)
    callback.init_callback(model)
    try:
        callback._evaluate()
    finally:
        train_norm.close()
    assert len(policy_saw) >= 100
    seen = np.concatenate(policy_saw)
    assert np.abs(seen).max() <= 0.5 and np.isclose(np.abs(seen).max(), 0.5)  # clipped at training's 0.5
    mean, var = train_norm.obs_rms.mean, train_norm.obs_rms.var
    for k, obs in enumerate(policy_saw):
        expected = np.clip((raw[0].seen[k] - mean) / np.sqrt(var + 0.25), -0.5, 0.5)
        np.testing.assert_allclose(obs, expected, rtol=1e-5, atol=1e-6)
