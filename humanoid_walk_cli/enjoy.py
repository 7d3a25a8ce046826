"""``enjoy``: run a saved agent for a few episodes, print each episode's distance, velocity and gait, and
optionally record the first one as a headless mp4 (PyBullet's rgb_array renderer, no GUI) and draw the gait
cycle of all of them (``gait_cycle.png``: hip, knee and ankle over the normalised stride)."""

from __future__ import annotations

import pathlib
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
import yaml

from humanoid_walk_cli.algos import AlgoSpec, get_algo
from humanoid_walk_cli.envs import check_env_id, make_env, normalise_env_kwargs
from humanoid_walk_cli.hyperparams import RunSettings
from humanoid_walk_cli.normalize import BEST_VECNORMALIZE_FILE, NormalizedObservations, stats_path, used_normalize
from humanoid_walk_cli.parsing import UsageError

if TYPE_CHECKING:
    from humanoid_walk_env.metrics import EpisodeRecord
    from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder
    from humanoid_walk_env.metrics.gait_parameters import GaitParameters


@dataclass(frozen=True)
class EpisodeResult:
    """One watched episode.

    :param distance: forward distance of the torso, metres
    :param velocity: distance / simulated duration, m/s
    :param length: control steps
    :param fell: True if it ended in a fall
    :param gait: the episode's gait parameters (``gait.describe()`` for a line)
    :param aid: the balance aid it walked with: ``no aid`` or ``aid kp <kp>``
    """

    distance: float
    velocity: float
    length: int
    fell: bool
    gait: GaitParameters | None = None
    aid: str = "n/a"


class _JointRecorder(gym.Wrapper):
    """Hands every control step's joint angles and info to a GaitCycleRecorder (innermost, under any
    action-repeat wrapper, so the cycle is sampled at the control rate)."""

    def __init__(self, env: gym.Env, recorder: GaitCycleRecorder) -> None:
        super().__init__(env)
        self.recorder = recorder

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        self.recorder.end_episode()
        return self.env.reset(**kwargs)

    def step(self, action: Any) -> tuple[Any, Any, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.recorder.record(self.env.unwrapped.joint_positions(), info)
        return obs, reward, terminated, truncated, info


def find_run(log_folder: str, algo: str, env_id: str, exp_id: int = 0) -> pathlib.Path:
    """The run folder ``<log_folder>/<algo>/<env>_<exp_id>`` (``exp_id`` 0: the latest), as rl-zoo3 finds it.

    :param log_folder: the log folder given to ``train``
    :param algo: the algo name
    :param env_id: the env id
    :param exp_id: the run number, 0 for the latest
    :raises UsageError: no such run
    """
    algo_dir = pathlib.Path(log_folder) / algo
    ids = sorted(
        int(p.name.rpartition("_")[2])
        for p in algo_dir.glob(f"{env_id}_*")
        if p.is_dir() and p.name.rpartition("_")[2].isdigit()
    )
    if not ids:
        raise UsageError(f"-f/--folder: no run of {algo} on {env_id} under {algo_dir} (train one first)")
    chosen = ids[-1] if exp_id == 0 else exp_id
    if chosen not in ids:
        raise UsageError(f"--exp-id: no run {chosen} of {algo} on {env_id}; there are {ids}")
    return algo_dir / f"{env_id}_{chosen}"


def read_config(run_dir: pathlib.Path, env_id: str) -> dict[str, Any]:
    """The config ``train`` used (``<run>/<env>/config.yml``).

    :param run_dir: the run folder
    :param env_id: the env id
    """
    path = run_dir / env_id / "config.yml"
    if not path.exists():
        raise UsageError(f"-f/--folder: {run_dir} has no {env_id}/config.yml (not made by humanoid-walk train)")
    return yaml.safe_load(path.read_text()) or {}


def model_files(run_dir: pathlib.Path, env_id: str, best: bool = False) -> tuple[pathlib.Path, pathlib.Path]:
    """The model zip and its VecNormalize statistics: ``<env>.zip`` and ``<env>/vecnormalize.pkl``, or with
    ``best`` ``best_model.zip`` and ``best_vecnormalize.pkl`` (``<env>/vecnormalize.pkl`` where a run kept
    no statistics of its best model).

    :param run_dir: the run folder
    :param env_id: the env id
    :param best: the best model an evaluation kept instead of the last
    """
    if not best:
        return run_dir / f"{env_id}.zip", stats_path(run_dir, env_id)
    stats = run_dir / BEST_VECNORMALIZE_FILE
    return run_dir / "best_model.zip", stats if stats.exists() else stats_path(run_dir, env_id)


def load_agent(
    spec: AlgoSpec, run_dir: pathlib.Path, env_id: str, config: dict[str, Any], env: Any, best: bool = False
) -> Any:
    """The saved learner, or the fixed policy rebuilt from its config.

    :param spec: the agent
    :param run_dir: the run folder
    :param env_id: the env id
    :param config: the run's config
    :param env: the env to act in (for a run trained with ``normalize``: with its statistics loaded,
        :func:`normalized` or ``normalize.maybe_load``)
    :param best: load ``best_model.zip`` instead of ``<env>.zip``
    """
    if not spec.learner:
        fixed = {k: v for k, v in config.items() if k not in _RUN_KEYS}
        return spec.build(env, RunSettings(algo_kwargs=fixed, env_id=env_id), None, None)  # type: ignore[arg-type]
    model, _ = model_files(run_dir, env_id, best)
    if not model.exists():
        raise UsageError(f"-f/--folder: no saved model {model}" + (" (--load-best: none kept)" if best else ""))
    return spec.load(str(model), env)  # type: ignore[arg-type]


def normalized(env: gym.Env, run_dir: pathlib.Path, env_id: str, config: dict[str, Any], best: bool = False) -> gym.Env:
    """One env as the run's learner saw it: its observations scaled by the saved VecNormalize statistics
    (frozen) when the run trained with ``normalize``, else ``env`` itself.

    :param env: the env to play in
    :param run_dir: the run folder
    :param env_id: the env id
    :param config: the run's config
    :param best: the statistics of ``best_model.zip``
    """
    if not used_normalize(config):
        return env
    return NormalizedObservations(env, model_files(run_dir, env_id, best)[1])


_RUN_KEYS = ("algo", "env_id", "policy", "n_timesteps", "env_wrapper", "env_kwargs", "n_envs", "normalize", "seed")


def watch(
    log_folder: str,
    algo: str,
    env_id: str,
    episodes: int = 1,
    exp_id: int = 0,
    video: str | None = None,
    deterministic: bool = True,
    seed: int | None = 0,
    env_kwargs: Mapping[str, Any] | None = None,
    gait_cycle: str | None = None,
    load_best: bool = False,
) -> list[EpisodeResult]:
    """Run the saved agent for ``episodes`` episodes.

    :param log_folder: the log folder given to ``train``
    :param algo: the algo name
    :param env_id: the env id
    :param episodes: number of episodes, >= 1
    :param exp_id: the run number, 0 for the latest
    :param video: record the first episode to this path, or None: ``.mp4`` films every control step,
        ``.gif`` keeps a short, small clip (``gif.GifRecorder``: 15 frames/s, at most 8 s)
    :param deterministic: greedy actions (SB3's ``deterministic``)
    :param seed: seed of the first reset
    :param env_kwargs: env arguments that win over the ones the run was trained with (``--env-kwargs``,
        train's syntax: e.g. another aid level or ground friction)
    :param gait_cycle: draw the episodes' gait cycle into this PNG path, or None
    :param load_best: play ``best_model.zip`` (with ``best_vecnormalize.pkl``) instead of ``<env>.zip``
    :return: one result per episode
    """
    spec = get_algo(algo)
    check_env_id(env_id)
    if episodes < 1:
        raise UsageError(f"--episodes: must be >= 1, got {episodes}")
    if video is not None and not video.endswith((".mp4", ".gif")):
        raise UsageError(f"--video: must be a path ending in .mp4 or .gif, got {video!r}")
    gif = video if video is not None and video.endswith(".gif") else None
    overrides = normalise_env_kwargs(env_kwargs or {})
    if gait_cycle is not None and not gait_cycle.endswith(".png"):
        raise UsageError(f"--gait-cycle: must be a path ending in .png, got {gait_cycle!r}")
    run_dir = find_run(log_folder, algo, env_id, exp_id)
    config = read_config(run_dir, env_id)
    # A folder that does not exist yet: RecordVideo warns about overwriting an existing one.
    video_dir = str(pathlib.Path(tempfile.mkdtemp(prefix="humanoid-walk-")) / "video") if video and not gif else None

    cycles: GaitCycleRecorder | None = None

    def inner(env: gym.Env) -> gym.Env:
        nonlocal cycles
        if gait_cycle is not None:
            from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder

            cycles = GaitCycleRecorder(env.unwrapped.joint_names)
            env = _JointRecorder(env, cycles)
        if gif is not None:
            from humanoid_walk_cli.gif import GifRecorder

            env = GifRecorder(env, gif)
        if video_dir is not None:
            from gymnasium.wrappers import RecordVideo

            env = RecordVideo(env, video_dir, episode_trigger=lambda k: k == 0, name_prefix="episode")
        return env

    try:
        env = make_env(
            env_id,
            {**(config.get("env_kwargs") or {}), **overrides},
            config.get("env_wrapper"),
            render_mode="rgb_array" if video else None,
            inner_wrapper=inner if (video or gait_cycle) else None,
        )
    except ValueError as error:  # the env rejects a value: a usage error, not a traceback
        raise UsageError(f"--env-kwargs: {error}") from error
    base = env.unwrapped
    aid = f"aid kp {base.assist_kp:g}" if getattr(base, "balance_assist", False) else "no aid"
    print(f"enjoy: {spec.label} on {env_id} ({aid})", flush=True)  # the console names the aid level
    try:
        if spec.learner:
            env = normalized(env, run_dir, env_id, config, load_best)
        agent = load_agent(spec, run_dir, env_id, config, env, load_best)
        results = [
            replace(_episode(agent, env, deterministic, None if seed is None else seed + k), aid=aid)
            for k in range(episodes)
        ]
    finally:
        env.close()  # closes the recorder too, which writes the mp4
    if video_dir is not None and video is not None:
        _move_video(video_dir, video)
    if gait_cycle is not None and cycles is not None:
        from humanoid_walk_cli.gait_plot import plot_gait_cycle
        from humanoid_walk_env.metrics.joint_ranges import joint_ranges, reference_table

        title = f"{spec.label} on {env_id} ({aid}), {episodes} episode(s) from seed {seed}"
        legs = cycles.cycles()
        plot_gait_cycle(legs, pathlib.Path(gait_cycle), title)
        # The figure's peaks in numbers, beside the adult reference (docs/gait_lab.md).
        print(reference_table(joint_ranges(legs), title=spec.label))
    return results


def _episode(agent: Any, env: gym.Env, deterministic: bool, seed: int | None) -> EpisodeResult:
    from humanoid_walk_env.metrics import WalkingMetrics  # SB3 underneath: imported once input is checked

    base = env.unwrapped
    metrics = WalkingMetrics(base.dt, base.total_mass)
    obs, info = env.reset(seed=seed)
    metrics.start([info])
    state = None
    start = np.ones(1, dtype=bool)
    record: EpisodeRecord | None = None
    while record is None:
        action, state = agent.predict(obs, state=state, episode_start=start, deterministic=deterministic)
        obs, _, terminated, truncated, info = env.step(action)
        start = np.zeros(1, dtype=bool)
        done = terminated or truncated
        # WalkingMetrics reads a time-limit end from SB3's key; a plain env loop has to set it.
        _, ended = metrics.update([{**info, "TimeLimit.truncated": truncated and not terminated}], [done])
        if ended:
            record = ended[0]
    seconds = record.length * base.dt
    return EpisodeResult(record.distance, record.distance / seconds, record.length, record.fell, record.gait)


def _move_video(video_dir: str, target: str) -> None:
    files = sorted(pathlib.Path(video_dir).glob("*.mp4"))
    if not files:
        raise RuntimeError(f"the video recorder wrote no mp4 into {video_dir}")
    pathlib.Path(target).parent.mkdir(parents=True, exist_ok=True)
    shutil.move(str(files[0]), target)
    shutil.rmtree(pathlib.Path(video_dir).parent, ignore_errors=True)
