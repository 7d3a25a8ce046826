"""The tabular half of phase 2: Q-tables over scale choices and the paper's delayed update.

The paper (section 4.1) replaces Q-learning's next reward and next state by those ``delay`` steps
later, because one 60 Hz step of a scaled joint command has too little effect to be credited:

    Q(s_t, a_t) += alpha * (r_{t+delay} + gamma * max_a Q(s_{t+delay}, a) - Q(s_t, a_t))

With ``delay=1`` this is plain one-step Q-learning. A Q-table here has shape
(n_states, n_heads, n_actions): one head per joint, each choosing that joint's scale on its own
(the paper's independent learners, all fed the same reward), or a single head over the joint
choices of all joints together (``coordinated``, 3^6 actions for six joints). Epsilon-greedy over
these tables is ``tree_agents.common.epsilon_greedy_actions``, shared with PartitionTreeQ.
"""

from __future__ import annotations

import numpy as np


def decode_joint_actions(index: np.ndarray, n_joints: int, n_scales: int) -> np.ndarray:
    """
    Split coordinated action indices into one scale index per joint (base-``n_scales`` digits,
    the first joint most significant).

    :param index: coordinated actions in [0, n_scales ** n_joints), shape (batch,)
    :param n_joints: number of joints
    :param n_scales: number of scales per joint
    :return: shape (batch, n_joints)
    """
    index = np.asarray(index, dtype=np.int64).reshape(-1)
    powers = n_scales ** np.arange(n_joints - 1, -1, -1, dtype=np.int64)
    return (index[:, None] // powers) % n_scales


def encode_joint_actions(joint_actions: np.ndarray, n_scales: int) -> np.ndarray:
    """
    The inverse of :func:`decode_joint_actions`.

    :param joint_actions: one scale index per joint, shape (batch, n_joints)
    :param n_scales: number of scales per joint
    :return: coordinated action indices, shape (batch,)
    """
    joint_actions = np.asarray(joint_actions, dtype=np.int64)
    powers = n_scales ** np.arange(joint_actions.shape[1] - 1, -1, -1, dtype=np.int64)
    return joint_actions @ powers


def q_update(
    q_table: np.ndarray,
    states: np.ndarray,
    actions: np.ndarray,
    rewards: np.ndarray,
    next_states: np.ndarray,
    bootstrap: np.ndarray,
    alpha: float,
    gamma: float,
) -> np.ndarray:
    """
    Apply the Q-learning update in place to a batch of (delayed) transitions, every head at once.

    k transitions of the batch on one (state, head, action) entry move it ``1 - (1 - alpha)^k`` of the way
    to their mean target, as k sequential steps would (``TreeQTable.update_batch`` does the same): summing
    k steps of ``alpha`` overshoots once ``k * alpha > 1``, and an episode's end releases up to ``delay``
    pairs at once, often in one coarse state with the same actions. One transition on an entry moves it by
    ``alpha`` exactly, as before.

    :param q_table: shape (n_states, n_heads, n_actions), updated in place
    :param states: the states the actions were taken in, shape (batch,)
    :param actions: each head's action, shape (batch, n_heads)
    :param rewards: the reward credited to each transition, shape (batch,)
    :param next_states: the states to bootstrap from, shape (batch,)
    :param bootstrap: False where the episode terminated (no value beyond it), shape (batch,)
    :param alpha: learning rate
    :param gamma: discount factor
    :return: the TD errors, shape (batch, n_heads)
    """
    if len(states) == 0:
        return np.zeros((0, q_table.shape[1]))
    heads = np.arange(q_table.shape[1])
    next_value = q_table[next_states].max(axis=-1) * np.asarray(bootstrap, dtype=np.float64)[:, None]
    target = np.asarray(rewards, dtype=np.float64)[:, None] + gamma * next_value
    current = q_table[states[:, None], heads[None, :], actions]
    td_error = target - current
    shape = actions.shape
    index = (np.broadcast_to(states[:, None], shape), np.broadcast_to(heads[None, :], shape), actions)
    flat = np.ravel_multi_index(index, q_table.shape).ravel()
    cells, inverse, counts = np.unique(flat, return_inverse=True, return_counts=True)
    mean_td = np.bincount(inverse.ravel(), weights=td_error.ravel(), minlength=len(cells)) / counts
    step = np.where(counts == 1, alpha, 1.0 - (1.0 - alpha) ** counts)
    q_table.flat[cells] += step * mean_td  # cells are unique: one read-modify-write each
    return td_error


class DelayedTransitions:
    """
    Holds each env's last ``delay`` (state, action) pairs until their delayed reward is known.

    At every step, :meth:`push` takes (s_t, a_t), the reward r_{t+1} and the state s_{t+1} of every
    env, and returns the transitions now ready for :func:`q_update`: the pair taken ``delay - 1``
    steps ago, credited with r_{t+1} and bootstrapped from s_{t+1}, i.e. (s_{t'}, a_{t'},
    r_{t'+delay}, s_{t'+delay}). When an episode ends, every pair still waiting is credited with
    the last reward and state there are (the episode has no later ones); it bootstraps from that
    state if the episode was truncated, and not if it terminated.

    :param n_envs: number of envs stepped together
    :param n_heads: actions per step (joints, or 1 when coordinated)
    :param delay: steps between an action and the reward that is credited to it, >= 1
    """

    def __init__(self, n_envs: int, n_heads: int, delay: int) -> None:
        if int(delay) != delay or delay < 1:
            raise ValueError(f"delay must be an integer >= 1, got {delay}")
        self.n_envs = int(n_envs)
        self.delay = int(delay)
        self._states = np.zeros((self.n_envs, self.delay), dtype=np.int64)
        self._actions = np.zeros((self.n_envs, self.delay, int(n_heads)), dtype=np.int64)
        self._start = np.zeros(self.n_envs, dtype=np.int64)
        self._fill = np.zeros(self.n_envs, dtype=np.int64)

    def clear(self) -> None:
        """Forget every waiting pair (for instance when the envs are reset from outside)."""
        self._fill[:] = 0
        self._start[:] = 0

    def push(
        self,
        states: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_states: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """
        Record one step of every env and release the transitions whose delayed reward has come.

        :param states: s_t, shape (n_envs,)
        :param actions: a_t, shape (n_envs, n_heads)
        :param rewards: r_{t+1}, shape (n_envs,)
        :param next_states: s_{t+1} (the final state where the episode ended), shape (n_envs,)
        :param terminated: the episode ended in a terminal state, shape (n_envs,)
        :param truncated: the episode was cut by a time limit, shape (n_envs,)
        :return: (states, actions, rewards, next_states, bootstrap) of the released transitions
        """
        envs = np.arange(self.n_envs)
        slot = (self._start + self._fill) % self.delay
        self._states[envs, slot] = states
        self._actions[envs, slot] = actions
        self._fill += 1
        done = np.asarray(terminated, dtype=bool) | np.asarray(truncated, dtype=bool)

        # Envs still running whose oldest pair is now `delay - 1` steps old: release that one.
        ready = np.flatnonzero((self._fill == self.delay) & ~done)
        out_s = [self._states[ready, self._start[ready]]]
        out_a = [self._actions[ready, self._start[ready]]]
        out_r = [np.asarray(rewards, dtype=np.float64)[ready]]
        out_next = [np.asarray(next_states)[ready]]
        out_boot = [np.ones(len(ready), dtype=bool)]
        self._start[ready] = (self._start[ready] + 1) % self.delay
        self._fill[ready] -= 1

        # Envs whose episode ended: release everything they hold.
        for env in np.flatnonzero(done):
            slots = (self._start[env] + np.arange(self._fill[env])) % self.delay
            out_s.append(self._states[env, slots])
            out_a.append(self._actions[env, slots])
            out_r.append(np.full(len(slots), float(rewards[env])))
            out_next.append(np.full(len(slots), int(next_states[env]), dtype=np.int64))
            out_boot.append(np.full(len(slots), not bool(terminated[env])))
            self._start[env] = 0
            self._fill[env] = 0

        return (
            np.concatenate(out_s),
            np.concatenate(out_a),
            np.concatenate(out_r),
            np.concatenate(out_next).astype(np.int64),
            np.concatenate(out_boot),
        )
