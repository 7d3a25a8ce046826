"""WalkingMetricsCallback across learn() calls: with reset_num_timesteps=True learn() resets the envs,
and the callback must restart its in-flight episodes there; it used to count minus the unfinished
episode's distance as the first step's progress."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import DQN
from stable_baselines3.common.callbacks import BaseCallback

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import WalkingMetricsCallback


class FirstStepRecorder(BaseCallback):
    """Keeps the reset infos at training start and the infos of the first step."""

    def _on_training_start(self) -> None:
        self.reset_infos = [dict(i) for i in self.training_env.reset_infos]
        self.first_infos = None
        self.first_dones = None

    def _on_step(self) -> bool:
        if self.first_infos is None:
            self.first_infos = [dict(i) for i in self.locals["infos"]]
            self.first_dones = np.array(self.locals["dones"])
        return True


@pytest.mark.parametrize("reset_num_timesteps", [True, False])
def test_second_learn_counts_only_real_progress(reset_num_timesteps):
    env = PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True), decision_interval=5)
    model = DQN("MlpPolicy", env, learning_starts=10_000, train_freq=1, seed=0, device="cpu")  # one step per learn(1)
    metrics_cb = WalkingMetricsCallback(interval_seconds=1000.0)  # no interval closes: progress adds up
    model.learn(37, callback=metrics_cb)
    metrics = metrics_cb.metrics
    progress_before = metrics._total["progress"]
    x_in_flight = float(metrics._x_prev[0])
    owed = float(metrics._owed_fall_x[0])
    assert abs(x_in_flight - metrics._episode_start_x[0]) > 1e-3  # an episode in flight, away from its start
    recorder = FirstStepRecorder()
    model.learn(1, callback=[recorder, metrics_cb], reset_num_timesteps=reset_num_timesteps)
    assert recorder.first_infos is not None
    x_after = recorder.first_infos[0]["x_position"]
    if reset_num_timesteps:  # the step started at the new reset position
        x_start = recorder.reset_infos[0]["x_position"]
        expected = x_after - x_start + (x_start - owed if not np.isnan(owed) else 0.0)
    else:  # the same episode went on
        expected = x_after - x_in_flight
    assert metrics._total["progress"] - progress_before == pytest.approx(expected, abs=1e-12)
    env.close()
