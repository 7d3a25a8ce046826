"""``AssistCurriculum``: an SB3 callback that weans any agent off the balance aid during training.

Yu, Turk and Liu ("Learning Symmetric and Low-Energy Locomotion", SIGGRAPH 2018) train with an
assisting controller and multiply its gains by 0.75 whenever the agent copes, down to none. Here the
aid is the torso PD of ``balance_assist.py`` and "copes" is measured on the episodes finished at the
current level: they last long enough and walk fast enough. It reaches the envs through
``VecEnv.env_method("set_assist", ...)``, so it works through wrappers and subprocesses, and with every
agent that trains by SB3's ``learn`` (PartitionTreeQ, NNDelayedQ, DQN, PPO).

Each env switches to a new level at its next episode end (between episodes, never mid-episode, a resumed
``learn`` included), and only episodes that ran wholly at the current level count towards its criterion.
The state travels with the model (``model.assist_curriculum_state``, saved by SB3's ``save``), the
exploration boost included, so a loaded model resumes at the level it reached, with its boost.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from humanoid_walk_env.checks import check_fraction, check_int, check_number
from humanoid_walk_sb3.model_files import atomic_save

#: The attribute of the model that holds the curriculum's state (saved with the model).
STATE_ATTRIBUTE = "assist_curriculum_state"
KEY_ASSIST_KP = "walk/assist_kp"


class ExplorationBoost:
    """An exploration schedule raised after a level change: ``max(base(p), boost)`` with the boost falling
    linearly to 0 over ``steps`` agent steps from ``start_step``.

    It counts agent steps (``clock()``, the model's ``num_timesteps``), not the progress its caller passes:
    agents map progress differently (NNDelayedQ's schedule runs on phase 2's progress, SB3's on the whole
    run's), and steps mean the same to all. The clock is not pickled: without it (a model loaded without
    its curriculum) it is the base schedule; ``AssistCurriculum`` re-installs the boost when training resumes.

    :param base: the agent's own schedule (progress remaining -> epsilon)
    :param boost: epsilon right after the change
    :param start_step: the agent step count at the change
    :param steps: agent steps over which the boost fades
    :param clock: returns the agent's step count now
    """

    def __init__(
        self, base: Callable[[float], float], boost: float, start_step: int, steps: int, clock: Callable[[], int]
    ) -> None:
        self.base, self.boost = base, float(boost)
        self.start_step, self.steps, self.clock = int(start_step), max(int(steps), 1), clock

    def boost_now(self) -> float:
        """The boost's epsilon now (0 once faded, or without a clock)."""
        if self.clock is None:
            return 0.0
        elapsed = max(int(self.clock()) - self.start_step, 0)
        return self.boost * max(0.0, 1.0 - elapsed / self.steps)

    def __call__(self, progress_remaining: float) -> float:
        return max(float(self.base(progress_remaining)), self.boost_now())

    def __getstate__(self) -> dict[str, Any]:
        return {**self.__dict__, "clock": None}  # the clock is a bound method of the model: not saved


class AssistCurriculum(BaseCallback):
    """Lowers the balance aid in stages whenever the agent copes at the current level.

    At each level it waits for ``window`` episodes that ran wholly at that level; when their mean length
    is at least ``min_episode_length`` control steps and their mean velocity is at least ``min_velocity``
    and at least ``velocity_fraction`` of the best window seen at this level, kp is multiplied by
    ``factor`` (kd follows at ``kd_ratio``). A kp below ``floor`` becomes 0 (no aid). If, after
    ``patience`` control steps at a level below the start, the window's mean length is under
    ``collapse_length``, the aid goes back up one stage (to the level before), so the agent is never
    stuck in a regime it cannot learn in; it comes back down once it meets the criterion there again.

    :param factor: kp multiplier per stage, in (0, 1); 0.75 as Yu et al. 2018
    :param min_episode_length: mean episode length (control steps) the window needs to lower the aid
    :param velocity_fraction: fraction of the best window velocity at this level the window needs, in [0, 1]
    :param min_velocity: mean forward velocity (m/s) the window needs
    :param window: finished episodes per window
    :param floor: kp (N*m) below which the aid goes to 0
    :param kd_ratio: kd = kd_ratio * kp
    :param patience: control steps at a level before a collapse may raise the aid (0: never raise)
    :param collapse_length: a window mean length (control steps) below this after ``patience`` is a collapse;
        None: ``min_episode_length`` (any level it does not cope with within ``patience`` is given up)
    :param save_path: a folder where the model is saved each time a level's criterion is met, as
        ``assist_kp_<kp>.zip`` (the agent that walked at that level; the lowest one is the weaned agent),
        or None
    :param exploration_boost: epsilon the agent's ``exploration_schedule`` is raised to after each lowering
        (fading over ``boost_steps``); 0: none. Agents without a schedule (PPO) ignore it.
    :param boost_steps: agent steps over which the boost fades
    :param verbose: 1 prints each level change
    """

    def __init__(
        self,
        factor: float = 0.75,
        min_episode_length: float = 600.0,
        velocity_fraction: float = 0.7,
        min_velocity: float = 0.5,
        window: int = 5,
        floor: float = 50.0,
        kd_ratio: float = 0.1,
        patience: int = 30_000,
        collapse_length: float | None = None,
        save_path: str | None = None,
        exploration_boost: float = 0.0,
        boost_steps: int = 5_000,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose=verbose)
        self.factor = check_fraction("factor", factor, low_open=True, high_open=True)
        self.min_episode_length = check_number("min_episode_length", min_episode_length, 0.0)
        self.velocity_fraction = check_fraction("velocity_fraction", velocity_fraction)
        self.min_velocity = check_number("min_velocity", min_velocity)
        self.window = check_int("window", window, 1)
        self.floor = check_number("floor", floor, 0.0)
        self.kd_ratio = check_number("kd_ratio", kd_ratio, 0.0)
        if isinstance(patience, bool) or not isinstance(patience, (int, np.integer)) or patience < 0:
            raise ValueError(f"patience must be an integer >= 0, got {patience!r}")
        self.patience = int(patience)
        self.collapse_length = (
            self.min_episode_length
            if collapse_length is None
            else check_number("collapse_length", collapse_length, 0.0)
        )
        self.save_path = save_path
        self.exploration_boost = check_fraction("exploration_boost", exploration_boost)
        self.boost_steps = check_int("boost_steps", boost_steps, 1)
        self.state: dict[str, Any] = {}
        self._episodes: deque[tuple[float, float]] = deque(maxlen=self.window)

    # ------------------------------------------------------------------ state
    @property
    def kp(self) -> float:
        """The current level's kp (N*m)."""
        return float(self.state["kp"])

    @property
    def lowest_kp(self) -> float:
        """The lowest level whose criterion was met (that the agent walked at), N*m; the start kp if none yet."""
        return float(self.state["lowest_met_kp"])

    def _on_training_start(self) -> None:
        env = self.training_env
        n_envs = env.num_envs
        saved = getattr(self.model, STATE_ATTRIBUTE, None)
        if saved:
            self.state = dict(saved)  # resume where the saved model stopped
            if self.state.get("boost_start_step") is not None:
                self._install_boost()  # a loaded model's schedule is rebuilt without it
        elif not self.state:
            if not env.has_attr("set_assist"):
                raise ValueError("AssistCurriculum needs HumanoidWalkEnv envs (they have set_assist)")
            kp = float(env.get_attr("assist_kp", indices=[0])[0])
            if not kp > 0.0:
                raise ValueError(
                    f"AssistCurriculum: the envs start with no aid (assist_kp {kp}); build them with "
                    "balance_assist=True and assist_kp > 0"
                )
            self.state = {
                "kp": kp,
                "start_kp": kp,
                "lowest_met_kp": kp,
                "stage": 0,
                "best_velocity": -math.inf,
                "stage_start": 0,  # control steps at the level's start
                "control_steps": 0,
                "history": [[0, kp]],  # (control steps, kp) at every change
            }
        self._dt = float(env.get_attr("dt", indices=[0])[0])
        self._episodes.clear()
        self._length = np.zeros(n_envs)
        self._distance = np.zeros(n_envs)
        # The kp each env's running episode started with: envs switch at their own next episode end.
        self._episode_kp = np.asarray(env.get_attr("assist_kp"), dtype=np.float64)
        # An env whose episode has begun (a resumed learn does not reset the envs) keeps its gains to the
        # end of that episode; one that has just been reset takes the level now.
        for i in np.flatnonzero(self._at_episode_start()):
            self.training_env.env_method("set_assist", self.kp, self.kd_ratio * self.kp, indices=[int(i)])
            self._episode_kp[i] = self.kp
        self._save_state()

    def _at_episode_start(self) -> np.ndarray:
        """Per env, True where no control step of the running episode has been taken (TimeLimit's count);
        without a TimeLimit, True only when this ``learn`` reset the envs (``reset_num_timesteps``)."""
        env = self.training_env
        try:
            elapsed = env.get_attr("_elapsed_steps")
        except AttributeError:
            reset = bool((self.locals or {}).get("reset_num_timesteps", False))
            return np.full(env.num_envs, reset)
        return np.array([not e for e in elapsed], dtype=bool)  # None (never stepped) or 0

    def _save_state(self) -> None:
        setattr(self.model, STATE_ATTRIBUTE, dict(self.state))

    # ------------------------------------------------------------------ per step
    def _on_step(self) -> bool:
        infos, dones = self.locals["infos"], self.locals["dones"]
        for i, info in enumerate(infos):
            n = int(info.get("control_steps", 1))
            self.state["control_steps"] += n
            self._length[i] += n
            self._distance[i] += float(info.get("x_velocity", 0.0)) * n * self._dt
            if not dones[i]:
                continue
            if self._episode_kp[i] == self.kp and self._length[i] > 0:
                self._episodes.append((self._length[i], self._distance[i] / (self._length[i] * self._dt)))
                self._judge()
            self._length[i] = self._distance[i] = 0.0
            if self._episode_kp[i] != self.kp:  # a new level was decided: this env's next episode runs at it
                self.training_env.env_method("set_assist", self.kp, self.kd_ratio * self.kp, indices=[i])
                self._episode_kp[i] = self.kp
        self.logger.record(KEY_ASSIST_KP, self.kp, exclude="tensorboard")
        self.logger.record("curriculum/stage", self.state["stage"], exclude="tensorboard")
        return True

    def _judge(self) -> None:
        """Decide on the current window."""
        s = self.state
        if len(self._episodes) < self.window:
            return
        lengths, velocities = np.array(self._episodes).T
        length, velocity = float(lengths.mean()), float(velocities.mean())
        s["best_velocity"] = max(s["best_velocity"], velocity)
        met = (
            length >= self.min_episode_length
            and velocity >= self.min_velocity
            and (self.velocity_fraction == 0.0 or velocity >= self.velocity_fraction * s["best_velocity"])
        )
        if met and not s.get("level_saved", False):
            self._save_walker()  # once per visit of a level (at kp 0 the window is met again every episode)
            s["level_saved"] = True
        if met and s["kp"] > 0.0:
            s["lowest_met_kp"] = min(s["lowest_met_kp"], s["kp"])
            lower = s["kp"] * self.factor
            self._change(0.0 if lower < self.floor else lower, s["stage"] + 1, "lowered")
            return
        if met:
            s["lowest_met_kp"] = 0.0
        in_stage = s["control_steps"] - s["stage_start"]
        if self.patience and s["kp"] < s["start_kp"] and in_stage >= self.patience and length < self.collapse_length:
            higher = s["kp"] / self.factor if s["kp"] > 0.0 else self.floor
            higher = min(max(higher, self.floor), s["start_kp"])
            self._change(higher, max(s["stage"] - 1, 0), "raised (collapse)")

    def _save_walker(self) -> None:
        if self.save_path is None:
            return
        import pathlib

        folder = pathlib.Path(self.save_path)
        folder.mkdir(parents=True, exist_ok=True)
        self._save_state()
        atomic_save(self.model, folder / f"assist_kp_{self.kp:.0f}.zip")

    def _change(self, kp: float, stage: int, why: str) -> None:
        s = self.state
        s.update(kp=float(kp), stage=int(stage), best_velocity=-math.inf, stage_start=s["control_steps"])
        s["level_saved"] = False
        s["history"] = [*s["history"], [int(s["control_steps"]), float(kp)]]
        self._episodes.clear()
        if why == "lowered" and self.exploration_boost > 0.0:
            self._boost_exploration()
        self._save_state()
        if self.verbose:
            print(f"AssistCurriculum: aid {why} to kp {kp:.0f} N m at {s['control_steps']} control steps")

    def _boost_exploration(self) -> None:
        if getattr(self.model, "exploration_schedule", None) is None:
            return
        self.state["boost_start_step"] = int(self.model.num_timesteps)
        self.state["boost"] = [self.exploration_boost, self.boost_steps]
        self._install_boost()

    def _install_boost(self) -> None:
        """Raise the model's schedule by the boost of the state (saved with the model, so it survives a load)."""
        model = self.model
        schedule = getattr(model, "exploration_schedule", None)
        if schedule is None:
            return
        base = schedule.base if isinstance(schedule, ExplorationBoost) else schedule
        boost, steps = self.state["boost"]

        def clock() -> int:
            return int(model.num_timesteps)

        model.exploration_schedule = ExplorationBoost(base, boost, self.state["boost_start_step"], steps, clock)
