"""The per-joint neural nets of the paper's second approach (section 4.2).

One small net per controlled joint maps (cycle time, left foot contact, right foot contact, the
controlled joints' angles) to that joint's change in radians for one control step. The paper's
topology is 9 sigmoid units, then 3 sigmoid units, then one tanh output; the tanh is scaled to the
joint's largest step so that the output range is just wide enough for the teacher's commands.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import torch as th
from torch import nn

PHASE_ENCODINGS = ("linear", "sincos")


def n_phase_features(phase_encoding: str) -> int:
    """
    How many inputs the cycle phase takes.

    :param phase_encoding: ``"linear"`` (the paper's step / cycle length) or ``"sincos"``
        (sin and cos of the phase angle, which has no jump where the cycle wraps)
    :return: 1 or 2
    """
    if phase_encoding not in PHASE_ENCODINGS:
        raise ValueError(f"phase_encoding must be one of {PHASE_ENCODINGS}, got {phase_encoding!r}")
    return 1 if phase_encoding == "linear" else 2


def net_features(
    phase: np.ndarray,
    left_contact: np.ndarray,
    right_contact: np.ndarray,
    joint_pos: np.ndarray,
    phase_encoding: str = "linear",
) -> np.ndarray:
    """
    Build the nets' input vectors for a batch of configurations.

    :param phase: cycle phase as a fraction of the cycle in [0, 1), shape (batch,)
    :param left_contact: 1.0 where the left foot touches the ground, shape (batch,)
    :param right_contact: 1.0 where the right foot touches the ground, shape (batch,)
    :param joint_pos: the controlled joints' angles, normalised to [-1, 1] over each joint's range,
        shape (batch, n_joints)
    :param phase_encoding: ``"linear"`` or ``"sincos"``, see :func:`n_phase_features`
    :return: float32 array of shape (batch, n_phase_features + 2 + n_joints)
    """
    n_phase_features(phase_encoding)
    phase = np.asarray(phase, dtype=np.float64).reshape(-1)
    if phase_encoding == "linear":
        phase_cols = [phase]
    else:
        angle = 2.0 * np.pi * phase
        phase_cols = [np.sin(angle), np.cos(angle)]
    cols = [
        *phase_cols,
        np.asarray(left_contact, dtype=np.float64).reshape(-1),
        np.asarray(right_contact, dtype=np.float64).reshape(-1),
    ]
    return np.column_stack([*cols, np.asarray(joint_pos, dtype=np.float64)]).astype(np.float32)


class JointNets(nn.Module):
    """
    The controlled joints' nets, side by side, in the order of ``joint_names``.

    Each joint has its own weights (the nets share nothing); they are stored as stacked tensors of
    shape (n_joints, ...) so that one batched matrix product runs all six nets at once, which is
    several times faster on a CPU than looping over six tiny modules.

    :param joint_names: the controlled joints, in the order of the output columns
    :param n_inputs: length of each net's input vector
    :param hidden_sizes: units of each sigmoid hidden layer of every net; the paper's are (9, 3)
    """

    def __init__(self, joint_names: Sequence[str], n_inputs: int, hidden_sizes: Sequence[int] = (9, 3)) -> None:
        super().__init__()
        if len(joint_names) == 0:
            raise ValueError("joint_names must name at least one joint")
        if n_inputs < 1:
            raise ValueError(f"n_inputs must be >= 1, got {n_inputs}")
        if len(hidden_sizes) == 0 or any(int(h) < 1 for h in hidden_sizes):
            raise ValueError(f"hidden_sizes must be a non-empty sequence of ints >= 1, got {hidden_sizes}")
        self.joint_names = tuple(joint_names)
        self.n_inputs = int(n_inputs)
        self.hidden_sizes = tuple(int(h) for h in hidden_sizes)
        n_joints = len(self.joint_names)
        widths = [self.n_inputs, *self.hidden_sizes, 1]
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for fan_in, fan_out in itertools.pairwise(widths):
            # nn.Linear's default initialisation, drawn for each joint separately.
            bound = 1.0 / np.sqrt(fan_in)
            self.weights.append(nn.Parameter(th.empty(n_joints, fan_in, fan_out).uniform_(-bound, bound)))
            self.biases.append(nn.Parameter(th.empty(n_joints, fan_out).uniform_(-bound, bound)))
        # Buffers, not parameters: fixed from the teacher, and they travel in the state_dict so that a
        # loaded model scales its output exactly as the saved one did. The output is
        # offset + max_step * tanh(...): offset 0 for the paper's steps, the middle of the teacher's
        # range for nets that predict absolute targets (``net_output="target"``).
        self.register_buffer("max_step", th.ones(n_joints))
        self.register_buffer("offset", th.zeros(n_joints))

    def set_max_steps(self, max_steps: np.ndarray) -> None:
        """
        Fix each net's output scale.

        :param max_steps: each joint's largest step in radians, shape (n_joints,), all > 0
        """
        max_steps = np.asarray(max_steps, dtype=np.float64).reshape(-1)
        if max_steps.shape != (len(self.joint_names),) or not np.all(max_steps > 0):
            raise ValueError(f"max_steps must be {len(self.joint_names)} values > 0, got {max_steps}")
        self.max_step.copy_(th.as_tensor(max_steps, dtype=self.max_step.dtype))

    def set_output_range(self, low: np.ndarray, high: np.ndarray, margin: float = 1.25) -> None:
        """
        Fit each net's output to the range of its labels, widened by ``margin`` so that the tanh need
        not saturate to reach the extremes. A range symmetric about 0 keeps the offset at 0.

        :param low: each joint's smallest label, shape (n_joints,)
        :param high: each joint's largest label, shape (n_joints,)
        :param margin: factor on the half-range, >= 1
        """
        low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
        self.set_max_steps(np.maximum((high - low) / 2.0, 1e-6) * margin)
        self.offset.copy_(th.as_tensor((high + low) / 2.0, dtype=self.offset.dtype))

    @property
    def offsets(self) -> np.ndarray:
        """Each joint's output offset in radians, shape (n_joints,)."""
        return self.offset.detach().double().numpy().copy()

    @property
    def max_steps(self) -> np.ndarray:
        """Each joint's largest step in radians, shape (n_joints,)."""
        return self.max_step.detach().double().numpy().copy()

    def forward_normalized(self, x: th.Tensor) -> th.Tensor:
        """
        Every net's tanh output before scaling, in [-1, 1]: the loss is taken here, so that every
        joint trains on the same scale whatever its range.

        :param x: inputs, shape (batch, n_inputs)
        :return: shape (batch, n_joints)
        """
        # Every joint's net sees the same input: (n_joints, batch, n_inputs) @ (n_joints, n_inputs, width).
        h = th.baddbmm(
            self.biases[0].unsqueeze(1), x.unsqueeze(0).expand(len(self.joint_names), -1, -1), self.weights[0]
        )
        for w, b in zip(self.weights[1:], self.biases[1:]):
            h = th.baddbmm(b.unsqueeze(1), th.sigmoid(h), w)
        return th.tanh(h.squeeze(-1)).T

    def forward(self, x: th.Tensor) -> th.Tensor:
        """
        :param x: inputs, shape (batch, n_inputs)
        :return: every joint's output in radians (its step, or its target), shape (batch, n_joints)
        """
        return self.forward_normalized(x) * self.max_step + self.offset

    @th.no_grad()
    def predict_steps(self, x: np.ndarray) -> np.ndarray:
        """
        The nets' steps for a batch of numpy inputs. Runs in numpy on the current weights: in the
        control loop a batch is one observation per env, where torch's per-call overhead would
        cost more than the arithmetic.

        :param x: inputs, shape (batch, n_inputs)
        :return: float64 array of shape (batch, n_joints), radians
        """
        h = np.asarray(x, dtype=np.float64)[None, :, :]
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            if i > 0:
                h = 1.0 / (1.0 + np.exp(-h))
            h = h @ w.detach().double().numpy() + b.detach().double().numpy()[:, None, :]
        return np.tanh(h[..., 0]).T * self.max_steps + self.offsets
