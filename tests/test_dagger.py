"""DAgger (tree_agents.dagger) on the real env: the student, an SB3 ActorCriticPolicy, learns from an injected
teacher on its own states, beats behaviour cloning on the same labels, and round-trips through save, ``enjoy``
and PPO with the same actions; bad arguments are refused by name."""

from __future__ import annotations

import pathlib
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch as th
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from tree_agents.dagger import DAgger, ResidualTeacher, evaluate_student, make_teacher, ppo_from_student

ROOT = pathlib.Path(__file__).parent.parent
# The issue asks for HumanoidWalk-v1 (BalancedGait's env): its notice that v2 exists is expected here.
pytestmark = pytest.mark.filterwarnings("ignore:.*HumanoidWalk-v1 is out of date")


def _venv(seed: int = 0):
    return make_vec_env("HumanoidWalk-v1", n_envs=1, seed=seed, env_kwargs=BalancedGait.env_kwargs())


def _dagger(venv, **kwargs) -> DAgger:
    settings = {"teacher": "balanced-gait", "steps_per_round": 600, "n_epochs": 3, "eval_seeds": None, "seed": 0}
    return DAgger("MlpPolicy", venv, **{**settings, **kwargs})


def test_dagger_beats_behaviour_cloning_on_the_same_labels():
    """9,000 labels each: behaviour cloning (the teacher always acts, 3 x 3,000) against DAgger (3 rounds of 3,000,
    the teacher acting with probability 1, 0.5, 0.25). Greedy on 3 evaluation seeds for up to 300 control steps,
    the behaviour-cloned student falls within about 80 steps (the paper's drop on switching) while the DAgger
    student's action error against the teacher on its own states is several times lower and it stays up longer
    (measured: MSE 0.005 against 0.071; 300, 300, 300 steps against 74, 79, 72)."""
    results = {}
    for name, schedule in (("bc", lambda i: 1.0), ("dagger", None)):
        model = DAgger(
            "MlpPolicy", _venv(0), teacher="balanced-gait", steps_per_round=3000, beta_schedule=schedule,
            eval_seeds=None, seed=0,
        )  # fmt: skip
        model.learn(9000)
        assert model.history[-1]["labels"] == 9000
        env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
        results[name] = evaluate_student(
            lambda o, m=model: m.predict(o, deterministic=True)[0], env, [600, 601, 602], BalancedGait(env), 300
        )
    bc, dagger = results["bc"], results["dagger"]
    assert dagger.action_mse < 0.5 * bc.action_mse, (dagger, bc)
    assert sum(dagger.lengths) > sum(bc.lengths), (dagger, bc)


def test_the_student_round_trips_through_save_load_and_ppo(tmp_path):
    venv = _venv(1)
    model = _dagger(venv)
    model.learn(1200)
    path = tmp_path / "student.zip"
    model.save(path)
    observations = np.stack([venv.observation_space.sample() * 0.1 for _ in range(32)])
    expected, _ = model.predict(observations, deterministic=True)

    loaded = DAgger.load(path, env=venv, device="cpu")  # no teacher needed to play
    assert loaded.teacher is None and loaded.steps_per_round == 600
    np.testing.assert_array_equal(loaded.predict(observations, deterministic=True)[0], expected)

    # PPO continues from the student's weights (actor, standardiser) with its architecture.
    ppo = ppo_from_student(str(path), venv, n_steps=64, batch_size=64, device="cpu")
    np.testing.assert_allclose(ppo.predict(observations, deterministic=True)[0], expected, atol=1e-6)
    ppo.save(tmp_path / "ppo.zip")
    again = PPO.load(tmp_path / "ppo.zip", env=venv, device="cpu")
    np.testing.assert_allclose(again.predict(observations, deterministic=True)[0], expected, atol=1e-6)
    # The standardiser's statistics are the data set's, and they travel in the state dict.
    scale = again.policy.pi_features_extractor.scale
    assert not th.allclose(scale, th.ones_like(scale))
    with pytest.raises(ValueError, match="path"):
        ppo_from_student(str(tmp_path / "missing.zip"), venv)


def test_train_and_enjoy_play_the_student_alone(tmp_path):
    """``humanoid-walk train --algo dagger`` then ``enjoy``: the played episode is the saved student's, step for
    step (a manual loop of DAgger.load on the same seed walks the same distance), and no controller is in the env."""
    from humanoid_walk_cli.enjoy import watch
    from humanoid_walk_cli.train import TrainConfig, execute, prepare

    overrides = {"steps_per_round": 500, "n_epochs": 2, "eval_seeds": [500], "eval_max_steps": 50}
    run = prepare(TrainConfig("dagger", "HumanoidWalk-v1", n_timesteps=1000, seed=2, log_folder=str(tmp_path),
                              hyperparams=overrides))  # fmt: skip
    summary = execute(run)
    assert summary.model_path and pathlib.Path(summary.model_path).exists()
    (episode,) = watch(str(tmp_path), "dagger", "HumanoidWalk-v1", episodes=1, seed=7)

    student = DAgger.load(summary.model_path, device="cpu")
    config = yaml.safe_load((run.run_dir / "HumanoidWalk-v1" / "config.yml").read_text())
    assert config["teacher"] == "balanced-gait" and not config.get("env_wrapper")
    env = gym.make("HumanoidWalk-v1", **config["env_kwargs"])
    assert not _controllers_in(env)
    result = evaluate_student(lambda o: student.predict(o, deterministic=True)[0], env, [7])
    assert result.lengths[0] == episode.length
    assert result.distances[0] == pytest.approx(episode.distance, abs=1e-9)


def _controllers_in(env: gym.Env) -> list[object]:
    found, layer = [], env
    while True:
        found += [v for v in vars(layer).values() if isinstance(v, BalancedGait)]
        if not isinstance(layer, gym.Wrapper):
            return found
        layer = layer.env


def test_learn_logs_calls_back_and_stops(tmp_path):
    venv = _venv(3)
    model = _dagger(venv, eval_seeds=[500], eval_max_steps=30)
    model.set_logger(configure(str(tmp_path), ["csv"]))

    class StopAt(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.steps, self.rounds = 0, 0

        def _on_step(self) -> bool:
            assert "infos" in self.locals and "dones" in self.locals
            self.steps += 1
            return self.steps < 900

        def _on_rollout_end(self) -> None:
            self.rounds += 1

    callback = StopAt()
    model.learn(6000, callback=callback)
    assert callback.steps == 900 and callback.rounds == 2 and model.num_timesteps == 900
    header = (tmp_path / "progress.csv").read_text().splitlines()[0].split(",")
    for key in ("dagger/beta", "dagger/onpolicy_mse", "dagger/train_mse", "dagger/labels", "eval/mean_distance"):
        assert key in header
    assert [r["beta"] for r in model.history] == [1.0, 0.5]


def test_an_interrupted_learn_leaves_the_best_student_so_far(monkeypatch):
    """Ctrl-C in the middle of the third round's fit (the weights already moved): the policy is the best evaluated
    round's, not the half-trained one, so what ``train`` saves on Ctrl-C is the best student so far."""
    import copy

    model = _dagger(_venv(5), eval_seeds=[500], eval_max_steps=40)
    snapshots: list[dict] = []
    fit = model._fit

    def interrupted_fit(dataset):
        if len(snapshots) == 2:
            with th.no_grad():
                for parameter in model.policy.parameters():
                    parameter.add_(0.01)
            raise KeyboardInterrupt
        return fit(dataset)

    class Snapshots(BaseCallback):
        def _on_step(self) -> bool:
            return True

        def _on_rollout_end(self) -> None:
            snapshots.append(copy.deepcopy(self.model.policy.state_dict()))

    monkeypatch.setattr(model, "_fit", interrupted_fit)
    with pytest.raises(KeyboardInterrupt):
        model.learn(6000, callback=Snapshots())
    assert model.best_round in (0, 1) and model.rounds_done == 2
    best = snapshots[model.best_round]
    for name, value in model.policy.state_dict().items():
        assert th.equal(value, best[name]), name


def test_bad_arguments_are_refused_by_name():
    venv = _venv(4)
    for teacher in (None, object(), "no-such-teacher", {"residual": {}}):
        with pytest.raises(ValueError, match="teacher"):
            _dagger(venv, teacher=teacher)
    for name, value in (("beta_decay", 1.5), ("beta_decay", -0.1), ("beta_decay", "half")):
        with pytest.raises(ValueError, match=name):
            _dagger(venv, **{name: value})
    for name in ("steps_per_round", "n_epochs", "batch_size"):
        with pytest.raises(ValueError, match=name):
            _dagger(venv, **{name: 0})
    with pytest.raises(ValueError, match="eval_seeds"):
        _dagger(venv, eval_seeds=[90_000])
    with pytest.raises(ValueError, match="beta_schedule"):
        _dagger(venv, beta_schedule=0.5)
    model = _dagger(venv, beta_schedule=lambda i: 2.0)
    with pytest.raises(ValueError, match=r"beta_schedule\(0\)"):
        model.learn(600)


def test_the_residual_teacher_is_the_shipped_residual_walker():
    """The shipped residual walker as one controller on the raw observation acts as ``enjoy`` plays it (its
    wrapper stack: ResidualActions, VecNormalize statistics): the same body positions after 120 steps."""
    folder = ROOT / "pretrained" / "ppo" / "HumanoidWalk-v1_2"
    config = yaml.safe_load((folder / "HumanoidWalk-v1" / "config.yml").read_text())
    raw = gym.make("HumanoidWalk-v1", **config["env_kwargs"])
    teacher = make_teacher({"residual": {"folder": str(folder)}}, raw)
    assert isinstance(teacher, ResidualTeacher)

    from humanoid_walk_cli.enjoy import load_agent, normalized
    from humanoid_walk_cli.envs import make_env

    played = normalized(make_env("HumanoidWalk-v1", config["env_kwargs"], config["env_wrapper"]), folder,
                        "HumanoidWalk-v1", {**config, "normalize": config["normalize"]}, best=False)  # fmt: skip
    agent = load_agent(__import__("humanoid_walk_cli.algos").algos.get_algo("ppo"), folder, "HumanoidWalk-v1",
                       config, played)  # fmt: skip
    obs_a, info_a = raw.reset(seed=11)
    obs_b, _ = played.reset(seed=11)
    state, start = None, np.ones(1, dtype=bool)
    for _ in range(120):
        action, state = teacher.predict(obs_a, state, start)
        start = np.zeros(1, dtype=bool)
        obs_a, _, _, _, info_a = raw.step(action)
        obs_b, _, _, _, info_b = played.step(agent.predict(obs_b, deterministic=True)[0])
    assert info_a["x_position"] == pytest.approx(info_b["x_position"], abs=1e-6)


def test_the_yaml_entry_is_balanced_gaits_env():
    entries = yaml.safe_load((ROOT / "tree_agents" / "hyperparams" / "dagger.yml").read_text())
    assert entries["HumanoidWalk-v1"]["env_kwargs"] == BalancedGait.env_kwargs()
    # v2 as registered is BalancedGait's env: no servo-gain warning, no aid, and the CLI's default env id.
    assert entries["HumanoidWalk-v2"]["env_kwargs"] == {}
    env = gym.make("HumanoidWalk-v2")
    assert env.unwrapped.control == "pd" and not env.unwrapped.balance_assist
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        BalancedGait(env)


#: The shipped controller-free walkers (``pretrained/dagger/HumanoidWalk-v1_<n>``), by run number.
SHIPPED = sorted(
    int(p.name.rpartition("_")[2]) for p in (ROOT / "pretrained" / "dagger").glob("HumanoidWalk-v1_*") if p.is_dir()
)


@pytest.mark.parametrize("exp_id", SHIPPED)
def test_a_shipped_student_walks_through_enjoy_with_no_controller(monkeypatch, exp_id):
    """``enjoy -f pretrained --algo dagger --exp-id n``: each shipped student walks a full episode of at least
    15 m, and no controller (BalancedGait, a residual or controller wrapper) is built anywhere in the loop."""
    import baselines.balanced_gait
    import humanoid_walk_env.wrappers as wrappers
    from humanoid_walk_cli.enjoy import watch

    built: list[str] = []
    for cls in (baselines.balanced_gait.BalancedGait, wrappers.ResidualActions, wrappers.ControllerCommandActions,
                wrappers.ScaledControllerActions):  # fmt: skip
        original = cls.__init__

        def spy(self, *args, _original=original, _name=cls.__name__, **kwargs):
            built.append(_name)
            _original(self, *args, **kwargs)

        monkeypatch.setattr(cls, "__init__", spy)
    (episode,) = watch(str(ROOT / "pretrained"), "dagger", "HumanoidWalk-v1", episodes=1, seed=0, exp_id=exp_id)
    assert built == []
    assert not episode.fell and episode.length == 1000 and episode.distance >= 15.0, episode


def test_a_residual_over_the_frozen_student_starts_from_its_walk():
    """``wrap_student_residual`` (what ``examples/finetune_student.py --residual-scale`` trains in): with a zero
    residual the body moves exactly as the student alone moves it; a residual of 1 moves each joint target by
    ``scale``; bad arguments are refused by name."""
    from tree_agents.dagger import wrap_student_residual

    path = "pretrained/dagger/HumanoidWalk-v1_1/HumanoidWalk-v1.zip"  # relative: found from the project's root
    alone = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    wrapped = wrap_student_residual(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs()), path, 0.15, False)
    student = DAgger.load(str(ROOT / path), device="cpu")
    obs_a, _ = alone.reset(seed=13)
    obs_b, _ = wrapped.reset(seed=13)
    np.testing.assert_array_equal(obs_a, obs_b)  # the residual reads the student's observation, nothing appended
    for _ in range(120):
        obs_a, _, _, _, info_a = alone.step(student.predict(obs_a, deterministic=True)[0])
        obs_b, _, _, _, info_b = wrapped.step(np.zeros(wrapped.action_space.shape, dtype=np.float32))
    assert info_a["x_position"] == info_b["x_position"] and info_a["x_position"] > 0.5
    _, _, _, _, info = wrapped.step(np.ones(wrapped.action_space.shape, dtype=np.float32))
    np.testing.assert_allclose(info["residual"], 1.0)
    assert 0.0 < info["residual_magnitude"] <= 0.15 + 1e-6
    with pytest.raises(ValueError, match="student"):
        wrap_student_residual(alone, "no/such/student.zip")
    with pytest.raises(ValueError, match="student"):
        wrap_student_residual(alone, object())
    with pytest.raises(ValueError, match="reward"):
        wrap_student_residual(alone, student, reward=True)
