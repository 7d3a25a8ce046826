"""Supervised training of the per-joint nets on the teacher's examples (phase 1's learning half).

Arrays in, arrays out: nothing here knows the env. ``imitation.py`` collects the examples.
"""

from __future__ import annotations

import numpy as np
import torch as th

from tree_agents.nn_delayed_q.nets import JointNets


class ImitationTrainer:
    """
    Keeps the examples seen so far (the newest ``max_examples``) and fits the nets to them with Adam.

    The loss of each net is taken on its tanh output, i.e. the label mapped onto the tanh's range, so
    that a knee and an ankle train at the same pace; errors are reported in radians squared.

    :param nets: the nets to train; their output range (``set_output_range``) must already be set
    :param learning_rate: Adam's step size
    :param batch_size: examples per gradient step
    :param max_examples: how many of the newest examples to keep
    :param seed: seed of the minibatch sampler
    """

    def __init__(
        self,
        nets: JointNets,
        learning_rate: float = 1e-2,
        batch_size: int = 256,
        max_examples: int = 200_000,
        seed: int | None = None,
    ) -> None:
        if learning_rate <= 0:
            raise ValueError(f"learning_rate must be > 0, got {learning_rate}")
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        if max_examples < 1:
            raise ValueError(f"max_examples must be >= 1, got {max_examples}")
        self.nets = nets
        self.batch_size = int(batch_size)
        self.max_examples = int(max_examples)
        self.optimizer = th.optim.Adam(nets.parameters(), lr=learning_rate)
        self.rng = np.random.default_rng(seed)
        n_joints = len(nets.joint_names)
        self._x = np.empty((0, nets.n_inputs), dtype=np.float32)
        self._y = np.empty((0, n_joints), dtype=np.float32)

    @property
    def n_examples(self) -> int:
        """How many examples are kept."""
        return len(self._x)

    def add_examples(self, x: np.ndarray, y: np.ndarray) -> None:
        """
        :param x: net inputs, shape (batch, n_inputs)
        :param y: the teacher's steps in radians, shape (batch, n_joints)
        """
        x = np.asarray(x, dtype=np.float32)
        y = np.asarray(y, dtype=np.float32)
        if x.ndim != 2 or x.shape[1] != self.nets.n_inputs or y.shape != (len(x), self._y.shape[1]):
            raise ValueError(
                f"x must be (batch, {self.nets.n_inputs}) and y (batch, {self._y.shape[1]}), "
                f"got {x.shape} and {y.shape}"
            )
        self._x = np.concatenate([self._x, x])[-self.max_examples :]
        self._y = np.concatenate([self._y, y])[-self.max_examples :]

    @th.no_grad()
    def mse(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """
        Each joint's mean squared error of the nets on the given examples.

        :param x: net inputs, shape (batch, n_inputs)
        :param y: the teacher's steps in radians, shape (batch, n_joints)
        :return: radians squared, shape (n_joints,)
        """
        pred = self.nets.predict_steps(x)
        return np.mean((pred - np.asarray(y, dtype=np.float64)) ** 2, axis=0)

    def mean_predictor_mse(self, y: np.ndarray | None = None) -> np.ndarray:
        """
        Each joint's error of the best constant guess (the mean of the kept examples): the bar a net
        has to clear to have learned anything.

        :param y: examples to score the constant on; default: the kept examples themselves
        :return: radians squared, shape (n_joints,)
        """
        if self.n_examples == 0:
            raise ValueError("mean_predictor_mse needs examples: call add_examples first")
        mean = self._y.astype(np.float64).mean(axis=0)
        y = self._y if y is None else np.asarray(y)
        return np.mean((np.asarray(y, dtype=np.float64) - mean) ** 2, axis=0)

    def train(self, gradient_steps: int) -> float:
        """
        Take gradient steps on minibatches drawn from the kept examples.

        :param gradient_steps: how many Adam steps
        :return: the last minibatch's loss (mean over joints, in units of each joint's largest step)
        """
        if self.n_examples == 0:
            raise ValueError("train needs examples: call add_examples first")
        scale = th.as_tensor(self.nets.max_steps, dtype=th.float32)
        offset = th.as_tensor(self.nets.offsets, dtype=th.float32)
        loss_value = float("nan")
        for _ in range(int(gradient_steps)):
            idx = self.rng.integers(0, self.n_examples, size=min(self.batch_size, self.n_examples))
            x = th.as_tensor(self._x[idx])
            y = (th.as_tensor(self._y[idx]) - offset) / scale
            loss = th.mean((self.nets.forward_normalized(x) - y) ** 2)
            self.optimizer.zero_grad()
            loss.backward()
            self.optimizer.step()
            loss_value = float(loss.detach())
        return loss_value
