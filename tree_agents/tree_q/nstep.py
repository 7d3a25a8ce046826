"""Per-env n-step return queues: turn a stream of (obs, action, reward) into Q-learning targets.

A target is ``G = r_t + gamma r_{t+1} + ... + gamma^(k-1) r_{t+k-1} + gamma^k max_a Q(s_{t+k}, a)``
with k = n while the episode runs. At an episode's end the queue is flushed with shorter k, and
the bootstrap term is kept only when the episode was cut by a time limit (truncation), never
when it terminated: a terminal state has no future, a truncated one does.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass
class PendingTarget:
    """A target waiting only for its bootstrap value.

    :param obs: the observation the action was taken in
    :param action: the action
    :param partial_return: the discounted rewards up to the bootstrap
    :param discount: gamma^k, the weight of the bootstrap value (0 if there is none)
    :param bootstrap_obs: the observation to bootstrap from, or None
    """

    obs: np.ndarray
    action: int
    partial_return: float
    discount: float
    bootstrap_obs: np.ndarray | None


class NStepQueues:
    """One queue of recent transitions per env.

    :param n_envs: the number of envs in the VecEnv
    :param n_step: the return horizon n (1 is one-step Q-learning, the paper's)
    :param gamma: the discount factor
    """

    def __init__(self, n_envs: int, n_step: int, gamma: float) -> None:
        self.n_step = int(n_step)
        self.gamma = float(gamma)
        self.queues: list[deque[tuple[np.ndarray, int, float]]] = [deque() for _ in range(n_envs)]

    def __len__(self) -> int:
        return len(self.queues)

    def _discounted(self, queue: deque[tuple[np.ndarray, int, float]], start: int) -> float:
        total, weight = 0.0, 1.0
        for k in range(start, len(queue)):
            total += weight * queue[k][2]
            weight *= self.gamma
        return total

    def push(
        self,
        env: int,
        obs: np.ndarray,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        done: bool,
        truncated: bool,
        final_obs: np.ndarray | None,
    ) -> list[PendingTarget]:
        """Add one transition of ``env``; return the targets it completes.

        :param env: the env index
        :param obs: the observation the action was taken in
        :param action: the action
        :param reward: the reward received
        :param next_obs: the observation after the step (the next episode's first if ``done``)
        :param done: whether the episode ended on this step
        :param truncated: whether it ended by a time limit rather than termination
        :param final_obs: the episode's true last observation (needed when truncated)
        """
        queue = self.queues[env]
        queue.append((obs, int(action), float(reward)))
        ready: list[PendingTarget] = []
        if done:
            bootstrap = final_obs if truncated else None
            for start in range(len(queue)):
                k = len(queue) - start
                discount = self.gamma**k if bootstrap is not None else 0.0
                o, a, _ = queue[start]
                ready.append(PendingTarget(o, a, self._discounted(queue, start), discount, bootstrap))
            queue.clear()
        elif len(queue) == self.n_step:
            o, a, _ = queue[0]
            ready.append(PendingTarget(o, a, self._discounted(queue, 0), self.gamma**self.n_step, next_obs))
            queue.popleft()
        return ready

    def clear(self) -> None:
        """Forget every queued transition (after an env reset)."""
        for queue in self.queues:
            queue.clear()
