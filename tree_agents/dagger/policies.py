"""The student's policy: SB3's ``ActorCriticPolicy`` whose features extractor standardises the observation
with fixed statistics (a mean and a scale per entry, kept as torch buffers in the policy's state dict).

Why inside the policy and not a ``VecNormalize`` beside the model: the teacher labels the env's raw
observation, the statistics are those of the labelled data set (not a running average that moves while PPO
fine-tunes), and they travel with the weights. So ``enjoy`` plays the student on the plain env, and PPO that
continues from it (``set_parameters`` or :func:`tree_agents.dagger.ppo_from_student`) reads the same inputs
with no statistics file to carry.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

#: The smallest scale an entry is divided by: an entry that never moved in the data (a contact flag that
#: stayed on) is left near its raw size instead of blown up.
MIN_SCALE = 1e-2
#: Standardised entries are clipped to this many scales (as VecNormalize's clip_obs).
CLIP = 10.0


class StandardizedObservation(BaseFeaturesExtractor):
    """``clip((obs - mean) / scale, -10, 10)``, flattened; mean 0 and scale 1 until :meth:`set_statistics`.

    :param observation_space: a Box
    """

    def __init__(self, observation_space: spaces.Box) -> None:
        n = int(np.prod(observation_space.shape))
        super().__init__(observation_space, features_dim=n)
        self.register_buffer("mean", th.zeros(n))
        self.register_buffer("scale", th.ones(n))

    def set_statistics(self, observations: np.ndarray) -> None:
        """Standardise by the mean and standard deviation of ``observations`` (batch, obs_dim) from now on."""
        flat = np.asarray(observations, dtype=np.float64).reshape(len(observations), -1)
        self.mean.copy_(th.as_tensor(flat.mean(axis=0), dtype=th.float32))
        self.scale.copy_(th.as_tensor(np.maximum(flat.std(axis=0), MIN_SCALE), dtype=th.float32))

    def forward(self, observations: th.Tensor) -> th.Tensor:
        flat = th.flatten(observations, start_dim=1)
        return th.clamp((flat - self.mean) / self.scale, -CLIP, CLIP)


def student_policy_kwargs(**overrides: Any) -> dict[str, Any]:
    """The student's ``policy_kwargs``: 256-256 tanh actor and critic over standardised inputs, a small
    ``log_std`` (-2, so a PPO that continues from it starts with a gentle exploration noise of 0.14 in the
    env's normalised action units). ``overrides`` win.
    """
    return {
        "net_arch": {"pi": [256, 256], "vf": [256, 256]},
        "activation_fn": th.nn.Tanh,
        "features_extractor_class": StandardizedObservation,
        "log_std_init": -2.0,
        **overrides,
    }


def mean_action(policy: ActorCriticPolicy, observations: th.Tensor) -> th.Tensor:
    """The policy's greedy action before clipping (the Gaussian's mean): what DAgger fits to the teacher's."""
    features = policy.extract_features(observations, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))


def standardizer(policy: ActorCriticPolicy) -> StandardizedObservation | None:
    """The policy's standardiser, or None where its extractor is another one."""
    extractor = policy.pi_features_extractor
    return extractor if isinstance(extractor, StandardizedObservation) else None
