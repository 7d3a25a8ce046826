"""ResidualScaleSchedule: the residual's reach moved linearly over training by an SB3 callback, reached from the
YAML through rl-zoo3's ``callback`` key. Real PPO on the real residual env (v1, no aid), tiny budgets."""

from __future__ import annotations

import pathlib

import gymnasium as gym
import numpy as np
import pytest
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from baselines.balanced_gait import BalancedGait
from baselines.residual import wrap_residual
from baselines.residual_schedule import ResidualScaleSchedule
from humanoid_walk_cli.train import TrainConfig, execute, make_callbacks, prepare

ENV_ID = "HumanoidWalk-v1"


class _Scales(ResidualScaleSchedule):
    """Records the env's own scale at every step (what ResidualActions was told, not what the callback thinks)."""

    def _on_step(self) -> bool:
        result = super()._on_step()
        self.seen.append(float(self.training_env.get_attr("scale")[0][0]))
        return result

    def _on_training_start(self) -> None:
        self.seen: list[float] = []
        super()._on_training_start()


def test_the_scale_moves_linearly_to_its_end_and_stays_there():
    venv = DummyVecEnv([lambda: wrap_residual(gym.make(ENV_ID, **BalancedGait.env_kwargs()), scale=0.3)])
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu")
    schedule = _Scales(start=0.02, end=0.12, fraction=0.5, update_every=8)
    model.learn(128, callback=schedule)
    seen = np.array(schedule.seen)
    assert seen[0] == pytest.approx(0.02, abs=1e-6)  # set before the first step, over the wrapper's own 0.3
    assert np.all(np.diff(seen) >= -1e-7)  # rising ...
    assert seen[63:].min() == pytest.approx(0.12, abs=1e-6)  # ... to the end by half the budget, then held
    assert 0.02 < seen[32] < 0.12  # in between on the way
    assert schedule.scale_at(32) == pytest.approx(0.07)
    venv.close()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"start": -0.1, "end": 0.1}, "start"), ({"start": 0.1, "end": 3}, "end"), ({"start": 0, "end": True}, "end"),
     ({"start": 0, "end": 0.1, "fraction": 0}, "fraction"),
     ({"start": 0, "end": 0.1, "update_every": 0}, "update_every")],
)  # fmt: skip
def test_bad_schedule_arguments_are_refused_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ResidualScaleSchedule(**kwargs)


def test_an_env_without_a_residual_is_refused():
    venv = DummyVecEnv([lambda: gym.make(ENV_ID, **BalancedGait.env_kwargs())])
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=16, n_epochs=1, device="cpu")
    with pytest.raises(ValueError, match="set_scale"):
        model.learn(16, callback=ResidualScaleSchedule(start=0.0, end=0.1))
    venv.close()


def test_the_yaml_callback_key_reaches_it_through_train(tmp_path: pathlib.Path):
    run = prepare(
        TrainConfig(
            "ppo", ENV_ID, n_timesteps=128, log_folder=str(tmp_path), yaml_entry="HumanoidWalk-v1-residual-ramp",
            hyperparams={"n_steps": 64, "batch_size": 64, "n_epochs": 1}, tensorboard_log=str(tmp_path / "tb"),
        )
    )  # fmt: skip
    (callback,) = make_callbacks(run.settings.callback)
    assert isinstance(callback, ResidualScaleSchedule) and (callback.start, callback.end) == (0.05, 0.15)
    execute(run)
    config = yaml.safe_load((run.run_dir / ENV_ID / "config.yml").read_text())
    assert config["callback"] == [
        {"baselines.residual_schedule.ResidualScaleSchedule": {"start": 0.05, "end": 0.15, "fraction": 0.5}}
    ]
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    (events,) = (tmp_path / "tb" / ENV_ID).iterdir()
    accumulator = EventAccumulator(str(events))
    accumulator.Reload()
    assert "train/residual_scale" in accumulator.Tags()["scalars"]


@pytest.mark.parametrize(
    ("callback", "message"),
    [("nothing", "callback"), ({"baselines.residual_schedule.Nope": {}}, "cannot import"),
     ({"baselines.residual_schedule.ResidualScaleSchedule": {"start": 5, "end": 0}}, "start")],
)  # fmt: skip
def test_bad_callback_entries_are_refused_before_training(callback, message):
    with pytest.raises(ValueError, match=message):
        prepare(TrainConfig("ppo", ENV_ID, yaml_entry="HumanoidWalk-v1-residual", hyperparams={"callback": callback}))
