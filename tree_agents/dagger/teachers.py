"""Teachers DAgger can distil: any controller with SB3's ``predict(obs, state, episode_start, deterministic)``
on the env's own observation. :func:`make_teacher` builds the project's from a name (the YAML's ``teacher``):

- ``"balanced-gait"`` or ``{"balanced-gait": {gains: human_stride, recovery: true, ...}}``:
  :class:`baselines.BalancedGait` with those arguments;
- ``{"residual": {"folder": "pretrained/ppo/HumanoidWalk-v1_2"}}``: a residual walker, BalancedGait plus the
  PPO correction trained over it (:class:`ResidualTeacher`), read from a ``train`` or ``pretrained`` run folder.
"""

from __future__ import annotations

import pathlib
import pickle
from collections.abc import Mapping
from typing import Any

import numpy as np
import yaml

TEACHER_NAMES = ("balanced-gait", "residual")


def check_teacher(teacher: Any) -> Any:
    """``teacher`` itself if it has a callable ``predict``, else ValueError naming ``teacher``."""
    if teacher is None or not callable(getattr(teacher, "predict", None)):
        raise ValueError(
            "teacher must be a controller with predict(obs, state, episode_start, deterministic) "
            f"(e.g. baselines.BalancedGait(env)) or one of the names {list(TEACHER_NAMES)}, got {teacher!r}"
        )
    return teacher


class ResidualTeacher:
    """A residual walker as one controller: ``clip(controller(obs) + scale * residual_policy(obs'), -1, 1)``,
    where ``obs'`` is the observation with the controller's cycle phase appended, scaled by the run's saved
    VecNormalize statistics, exactly as ``ResidualActions`` and ``train`` built it.

    :param controller: the controller under the residual (``predict`` and ``phase(state)``)
    :param model: the residual's SB3 model (its greedy ``predict``)
    :param scale: the residual's reach, as in ``ResidualActions``
    :param obs_rms: the VecNormalize statistics (``obs_rms``, ``clip_obs``, ``epsilon``), or None for none
    :param append_phase: the residual policy reads the controller's phase last
    """

    def __init__(
        self, controller: Any, model: Any, scale: float | np.ndarray, obs_rms: Any = None, append_phase: bool = True
    ) -> None:
        self.controller = check_teacher(controller)
        self.model = model
        self.scale = np.asarray(scale, dtype=np.float32)
        self.obs_rms = obs_rms
        self.append_phase = append_phase

    def _normalise(self, obs: np.ndarray) -> np.ndarray:
        if self.obs_rms is None:
            return obs
        rms = self.obs_rms.obs_rms
        scaled = (obs - rms.mean) / np.sqrt(rms.var + self.obs_rms.epsilon)
        return np.clip(scaled, -self.obs_rms.clip_obs, self.obs_rms.clip_obs).astype(np.float32)

    def predict(
        self, observation: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, Any]:
        """The residual walker's action for one observation or a batch, and the controller's next state."""
        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == 1
        batch = obs.reshape(1, -1) if single else obs
        action, new_state = self.controller.predict(batch, state=state, episode_start=episode_start)
        action = np.asarray(action, dtype=np.float32).reshape(len(batch), -1)
        states = np.asarray(new_state).reshape(len(batch), -1)
        inputs = batch
        if self.append_phase:
            phases = np.array([[self.controller.phase(states[i])] for i in range(len(batch))], dtype=np.float32)
            inputs = np.concatenate([batch, phases], axis=1)
        residual, _ = self.model.predict(self._normalise(inputs), deterministic=True)
        out = np.clip(action + self.scale * np.clip(residual, -1.0, 1.0), -1.0, 1.0).astype(np.float32)
        return (out[0] if single else out), new_state


def residual_teacher(folder: str | pathlib.Path, env: Any) -> ResidualTeacher:
    """The residual walker of a run folder (``<algo>/<env>_<n>/``: ``<env>.zip``, and ``<env>/config.yml``
    naming the ``baselines.residual.wrap_residual`` settings and, with ``normalize``, ``<env>/vecnormalize.pkl``).

    :param folder: the run folder (a relative one that does not exist here is looked for in the project's root,
        where ``pretrained/`` lies)
    :param env: the env (or VecEnv) the controller acts in
    :raises ValueError: a folder that is not a residual run
    """
    from stable_baselines3 import PPO

    from baselines import BalancedGait

    run = pathlib.Path(folder)
    if not run.is_absolute() and not run.exists():
        run = pathlib.Path(__file__).resolve().parents[2] / run  # "pretrained/..." from a checkout's root
    configs = sorted(run.glob("*/config.yml"))
    if not configs:
        raise ValueError(f"teacher: residual folder {str(run)!r} has no <env>/config.yml")
    config = yaml.safe_load(configs[0].read_text()) or {}
    env_id = configs[0].parent.name
    wrapper = _residual_wrapper(config.get("env_wrapper"))
    if wrapper is None:
        raise ValueError(f"teacher: {configs[0]} has no baselines.residual.wrap_residual env_wrapper")
    # rl-zoo's layout, as enjoy reads it: <env>.zip and <env>/vecnormalize.pkl.
    model_path, stats_path = run / f"{env_id}.zip", run / env_id / "vecnormalize.pkl"
    controller = BalancedGait(env, **dict(wrapper.get("controller_kwargs") or {}))
    model = PPO.load(str(model_path), device="cpu")
    obs_rms = None
    if config.get("normalize"):
        with stats_path.open("rb") as stream:
            obs_rms = pickle.load(stream)  # a VecNormalize: only its statistics are used
    return ResidualTeacher(controller, model, wrapper.get("scale", 0.15), obs_rms, wrapper.get("append_phase", True))


def _residual_wrapper(env_wrapper: Any) -> dict[str, Any] | None:
    items = [env_wrapper] if isinstance(env_wrapper, (str, Mapping)) else list(env_wrapper or [])
    for item in items:
        if isinstance(item, Mapping):
            for path, kwargs in item.items():
                if str(path).endswith("wrap_residual"):
                    return dict(kwargs or {})
        elif str(item).endswith("wrap_residual"):
            return {}
    return None


def make_teacher(spec: Any, env: Any) -> Any:
    """A teacher from its name or a controller itself.

    :param spec: a controller (returned as is), ``"balanced-gait"``, ``{"balanced-gait": {kwargs}}`` or
        ``{"residual": {"folder": path}}``
    :param env: the env or VecEnv it acts in
    :raises ValueError: anything else, naming ``teacher``
    """
    if callable(getattr(spec, "predict", None)):
        return spec
    name, kwargs = spec, {}
    if isinstance(spec, Mapping) and len(spec) == 1:
        ((name, kwargs),) = spec.items()
        kwargs = dict(kwargs or {})
    if name == "balanced-gait":
        from baselines import BalancedGait

        try:
            return BalancedGait(env, **kwargs)
        except TypeError as error:
            raise ValueError(f"teacher: balanced-gait rejects {kwargs}: {error}") from error
    if name == "residual":
        if set(kwargs) != {"folder"}:
            raise ValueError(f"teacher: residual takes {{'folder': path}}, got {kwargs}")
        return residual_teacher(kwargs["folder"], env)
    if isinstance(spec, (str, Mapping)):
        _unknown(spec)
    return check_teacher(spec)  # neither a name nor a controller: raises, naming teacher


def _unknown(spec: Any) -> None:
    raise ValueError(
        f"teacher must be a controller with predict(obs, state, episode_start, deterministic) or one of "
        f"{list(TEACHER_NAMES)} (a name, or {{name: {{arguments}}}}), got {spec!r}"
    )
