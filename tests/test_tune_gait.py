"""``humanoid-walk tune-gait``: the stride search's separable CMA-ES (the ``cmaes`` package) over BalancedGait's
settings, its episode wrapper, and its refusals (held-out seeds, bad settings) -- real PyBullet episodes."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from baselines.stride_search import COORDINATES, SteadySpeed, StrideSearch, bounds, search_stride, to_gains
from humanoid_walk_cli.__main__ import main
from humanoid_walk_env.seeds import HELD_OUT_SEEDS


def test_steady_speed_starts_its_count_again_after_a_fall():
    """A fall ends the episode early; the next episode's x is kept at its own ``after``-th step, not the first's."""
    env = SteadySpeed(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs()), after=5)
    env.reset(seed=0)
    terminated, steps = False, 0
    while not terminated:  # no action: the body falls
        *_, terminated, _, _ = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        steps += 1
    assert steps > 5 and env.x_after is not None
    env.reset(seed=1)
    assert env.steps == 0 and env.x_after is None
    for _ in range(5):
        *_, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    assert env.x_after == info["x_position"]
    env.close()


def test_coordinates_are_zero_at_the_start_and_clipped_to_their_bounds():
    start = BalancedGaitGains.human_stride()
    assert to_gains(start, np.zeros(len(COORDINATES))) == start
    box = bounds(start)
    assert np.all(box[:, 0] <= 0.0) and np.all(box[:, 1] >= 0.0)
    far = to_gains(start, np.full(len(COORDINATES), 1e3))
    assert far.swing_seconds == 0.4 and far.swing_hip == (0.2, 0.2)  # the highest of each


def test_the_cma_es_improves_a_cost_over_the_coordinates():
    """The library's separable CMA-ES, driven as the search drives it, on a known cost: the distance (in the
    search's units) to settings 1.5 units away on every coordinate."""
    start = BalancedGaitGains.human_stride()
    target = to_gains(start, np.full(len(COORDINATES), 1.5))

    def candidate(gains, search, seeds):
        x = np.array([(getattr(gains, n) if i is None else getattr(gains, n)[i]) for n, i, *_ in COORDINATES])
        t = np.array([(getattr(target, n) if i is None else getattr(target, n)[i]) for n, i, *_ in COORDINATES])
        units = np.array([u for _, _, u, _, _ in COORDINATES])
        return -float(np.linalg.norm((x - t) / units)), []

    lines = []
    search = StrideSearch(generations=40, popsize=10, sigma=0.6)
    best, value = search_stride(start, search, lines.append, evaluate_candidate=candidate)
    first = max(line["score"] for line in lines[: search.popsize])
    assert value > first + 3.0 and value == max(line["score"] for line in lines if "candidate" in line)
    assert sum(1 for line in lines if line.get("mean")) == 40


def test_the_command_runs_a_real_search_and_writes_every_candidate(tmp_path, capsys):
    out = tmp_path / "tune.jsonl"
    argv = ["tune-gait", "--seeds", "100", "--speeds", "1.4", "--steps", "200", "--generations", "1",
            "--popsize", "2", "-o", str(out)]  # fmt: skip
    assert main(argv) == 0
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    assert [line.get("candidate") for line in lines] == [0, 1, None] and lines[-1]["mean"]
    assert lines[0]["runs"][0]["seed"] == 100 and lines[0]["runs"][0]["steps"] <= 200
    best = max(lines[:2], key=lambda line: line["score"])
    assert f"best score {best['score']:.2f}" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "word"),
    [
        (["--seeds", str(HELD_OUT_SEEDS.start)], "held-out"),
        (["--popsize", "1"], "popsize"),
        (["--steps", "100"], "steps"),
        (["--speeds", "0"], "speeds"),
        (["--sigma", "0"], "sigma"),
        (["--start", "/nonexistent.jsonl"], "--start"),
    ],
)
def test_the_command_refuses_bad_settings_in_one_line(extra, word, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["tune-gait", *extra])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("humanoid-walk tune-gait: error:") and word in err
