"""NNDelayedQ's own training env: a VecEnvWrapper over the plain envs it was given, whose action is a decision
(each joint's scale, or a teacher's command) and whose observation is the nets' view (``NetsActor.observation``).

Each ``step`` runs the agent's actor for ``decision_interval`` control steps (fewer where an episode ends), so
the env underneath sees joint actions only and holds nothing of the agent's: the same actor ``predict`` uses.
Who drives during training (the teacher in phase 1, the nets in phase 2, a mix for DAgger) is ``nets_share``,
the probability that the nets drive an env's control step.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from humanoid_walk_env.wrappers.repeat_means import RepeatMeans
from tree_agents.nn_delayed_q.acting import NetsActor, State


class DecisionVecEnv(VecEnvWrapper):
    """
    :param venv: the plain envs (the env's own observation and joint action)
    :param actor: the agent's actor
    :param observation_space: the nets' view of an observation
    :param action_space: the decisions (``MultiDiscrete`` per joint, or ``Discrete``)
    :param rng: draws who drives each control step when ``nets_share`` is strictly between 0 and 1
    """

    def __init__(
        self,
        venv: VecEnv,
        actor: NetsActor,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        rng: np.random.Generator,
    ) -> None:
        if venv.num_envs > 1 and actor.decision_interval > 1:
            # A VecEnv steps every env together: one env's decision cannot end early while the others go on.
            raise ValueError(
                f"env has {venv.num_envs} envs and decision_interval is {actor.decision_interval}: "
                "NNDelayedQ trains several envs only with decision_interval=1"
            )
        super().__init__(venv, observation_space=observation_space, action_space=action_space)
        self.actor = actor
        self.rng = rng
        #: the probability that the nets drive a control step (0: the teacher, phase 1; 1: the nets, phase 2)
        self.nets_share = 0.0
        #: put each control step's view and the teacher's output in ``info`` (imitation's labels)
        self.record = False
        #: control steps stepped so far, and how many of them the nets drove (DAgger's mixing, measured)
        self.control_steps = 0
        self.nets_steps = 0
        self._obs: np.ndarray | None = None
        self._state: State | None = None
        self._decisions: np.ndarray | None = None

    @property
    def state(self) -> State | None:
        """The actor's recurrent state of every env (None before the first reset)."""
        return self._state

    def start(self, obs: np.ndarray) -> np.ndarray:
        """Begin every env's episode at ``obs``, the observation the plain envs' reset gave.

        :param obs: the plain envs' reset observations
        :return: the nets' view of them
        """
        self._obs = np.asarray(obs, dtype=np.float32)
        self._state = self.actor.initial_state(self.num_envs)
        return self.actor.observation(self._obs, self._state)

    def reset(self) -> np.ndarray:
        return self.start(self.venv.reset())

    def step_async(self, actions: np.ndarray) -> None:
        self._decisions = np.asarray(actions)

    def _drivers(self) -> np.ndarray:
        if self.nets_share <= 0.0:
            return np.zeros(self.num_envs, dtype=bool)
        if self.nets_share >= 1.0:
            return np.ones(self.num_envs, dtype=bool)
        return self.rng.random(self.num_envs) < self.nets_share

    def step_wait(self) -> Any:
        assert self._obs is not None and self._state is not None and self._decisions is not None
        n = self.num_envs
        rewards = np.zeros(n, dtype=np.float32)
        means = [RepeatMeans() for _ in range(n)]
        seen: list[list[np.ndarray]] = [[] for _ in range(n)]
        labels: list[list[np.ndarray]] = [[] for _ in range(n)]
        driven: list[list[bool]] = [[] for _ in range(n)]
        dones = np.zeros(n, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(n)]
        obs = self._obs
        for _ in range(self.actor.decision_interval):
            use_nets = self._drivers()
            step = self.actor.step(obs, self._state, self._decisions, use_nets)
            obs, step_rewards, step_dones, step_infos = self.venv.step(step.actions)
            self.control_steps += n
            self.nets_steps += int(use_nets.sum())
            obs = np.asarray(obs, dtype=np.float32)
            state = step.state
            for i in range(n):
                rewards[i] += float(step_rewards[i])
                means[i].add(step_infos[i])
                infos[i] = step_infos[i]
                if self.record:
                    seen[i].append(step.seen[i])
                    labels[i].append(step.teacher[i])
                    driven[i].append(bool(use_nets[i]))
            if step_dones.any():
                for i in np.flatnonzero(step_dones):
                    terminal = np.asarray(step_infos[i]["terminal_observation"], dtype=np.float32)[None]
                    view = self.actor.observation(terminal, tuple(s[i : i + 1] for s in state))[0]
                    infos[i] = {**step_infos[i], "terminal_observation": view}
                state = self.actor.restart(state, n, step_dones)
            self._state = state
            dones |= step_dones
            if dones.any():
                break  # one env, or one control step per decision (checked at construction)
        self._obs = obs
        out_infos = []
        for i in range(n):
            info = {**means[i].info(infos[i])}
            if self.record:
                info["controller_observations"] = np.stack(seen[i])
                info["controller_actions"] = np.stack(labels[i])
                info["nets_drove"] = np.array(driven[i])
            out_infos.append(info)
        return self.actor.observation(obs, self._state), rewards, dones, out_infos
