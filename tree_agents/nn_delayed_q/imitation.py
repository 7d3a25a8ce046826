"""Phase 1: the teacher walks, the nets learn to imitate its per-joint steps.

The teacher (the hand-coded gait) drives the env through ``ScaledControllerActions`` at scale 1.0,
so the env's own respawn after a fall (the VecEnv's auto-reset) gives the paper's "respawned each
time it falls"; every valid step is one example. Examples come in chunks: each chunk is first scored
by the nets as they are (an honest, held-out error over time, the paper's Figure 2), then added to
the kept examples, then trained on. Training stops once every joint's held-out error is below
``threshold`` times the error of predicting the mean, or when the caller's budget runs out.
"""

from __future__ import annotations

import numpy as np

from humanoid_walk_env.wrappers import JointController
from tree_agents.nn_delayed_q.controller import FeatureReader
from tree_agents.nn_delayed_q.imitation_trainer import ImitationTrainer


def teacher_labels(
    teacher: JointController, observations: np.ndarray, joint_index: np.ndarray, net_output: str = "step"
) -> np.ndarray:
    """
    What the nets learn for each controlled joint, from wrapped observations (phase last): the
    teacher's step (``net_output="step"``, the paper's), or its target at the phase (``"target"``,
    which needs the teacher's ``targets_at``).

    :param teacher: the controller being imitated
    :param observations: ScaledControllerActions observations, shape (batch, obs_dim + 1)
    :param joint_index: action indices of the controlled joints
    :param net_output: ``"step"`` or ``"target"``
    :return: radians, shape (batch, n_joints)
    """
    obs = np.atleast_2d(observations)
    if net_output == "target":
        return np.asarray(teacher.targets_at(obs[:, -1].astype(np.float64)))[:, joint_index]
    return np.stack([np.asarray(teacher.propose(o[:-1], float(o[-1])))[joint_index] for o in obs])


class ImitationPhase:
    """
    Gathers examples from the teacher's rollouts chunk by chunk and trains the nets on them.

    :param trainer: holds the nets, the kept examples and the optimiser
    :param teacher: the controller being imitated
    :param reader: reads the nets' inputs from observations
    :param joint_index: action indices of the controlled joints
    :param chunk_size: examples per chunk (scored, then trained on)
    :param gradient_steps: Adam steps after each chunk
    :param threshold: stop when every joint's held-out MSE is below this fraction of the MSE of
        predicting the mean step
    :param step_margin: each net's output range is the range of the first chunk's labels widened by
        this, so that the tanh need not saturate to reach the teacher's extremes
    :param net_output: what the nets learn, see :func:`teacher_labels`
    """

    def __init__(
        self,
        trainer: ImitationTrainer,
        teacher: JointController,
        reader: FeatureReader,
        joint_index: np.ndarray,
        chunk_size: int = 500,
        gradient_steps: int = 100,
        threshold: float = 0.05,
        step_margin: float = 1.25,
        net_output: str = "step",
    ) -> None:
        self.trainer = trainer
        self.teacher = teacher
        self.reader = reader
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        self.chunk_size = int(chunk_size)
        self.gradient_steps = int(gradient_steps)
        self.threshold = float(threshold)
        self.step_margin = float(step_margin)
        self.net_output = net_output
        self._x: list[np.ndarray] = []
        self._y: list[np.ndarray] = []
        self.converged = False

    @property
    def n_pending(self) -> int:
        """Examples gathered and not yet scored and trained on."""
        return sum(len(x) for x in self._x)

    def add(self, observations: np.ndarray, valid: np.ndarray) -> bool:
        """
        Record the examples of one VecEnv step, taken at ``observations`` (before the step).

        :param observations: the wrapped observations the teacher acted on, shape (n_envs, obs_dim + 1)
        :param valid: False for envs whose observation is not a real configuration (none here, the
            VecEnv's reset observation is one), shape (n_envs,)
        :return: whether a chunk is full and :meth:`finish_chunk` should run
        """
        obs = np.asarray(observations)[np.asarray(valid, dtype=bool)]
        if len(obs):
            self._x.append(self.reader.features(obs, obs[:, -1]))
            self._y.append(teacher_labels(self.teacher, obs, self.joint_index, self.net_output))
        return self.n_pending >= self.chunk_size

    def add_labelled(self, features: np.ndarray, labels: np.ndarray) -> bool:
        """Record examples whose labels were recorded as they happened (a feedback teacher's actions).

        :param features: the nets' inputs, shape (batch, n_inputs)
        :param labels: the teacher's outputs for the driven joints, shape (batch, n_joints)
        :return: whether a chunk is full and :meth:`finish_chunk` should run
        """
        if len(features):
            self._x.append(np.asarray(features, dtype=np.float32))
            self._y.append(np.asarray(labels, dtype=np.float64))
        return self.n_pending >= self.chunk_size

    def finish_chunk(self) -> tuple[np.ndarray, np.ndarray]:
        """
        Score the nets on the waiting chunk, then keep it and train.

        :return: (held-out MSE per joint in radians squared, the same relative to predicting the mean)
        """
        x, y = np.concatenate(self._x), np.concatenate(self._y)
        self._x, self._y = [], []
        if self.trainer.n_examples == 0:
            # "Scaled to the joint's largest step": known once the teacher has walked a while.
            if self.net_output == "step":
                largest = np.abs(y).max(axis=0)
                self.trainer.nets.set_output_range(-largest, largest, self.step_margin)
            else:
                self.trainer.nets.set_output_range(y.min(axis=0), y.max(axis=0), self.step_margin)
        mse = self.trainer.mse(x, y)
        self.trainer.add_examples(x, y)
        # The mean of all examples kept so far, scored on this chunk: the constant guess to beat.
        relative = mse / np.maximum(self.trainer.mean_predictor_mse(y), 1e-12)
        self.trainer.train(self.gradient_steps)
        self.converged = bool(np.all(relative < self.threshold))
        return mse, relative
