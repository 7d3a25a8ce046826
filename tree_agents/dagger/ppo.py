"""PPO that continues from a DAgger student: the same ``ActorCriticPolicy`` (architecture and the
standardiser's statistics), its weights loaded by ``set_parameters``."""

from __future__ import annotations

import zipfile
from typing import Any

from stable_baselines3 import PPO
from stable_baselines3.common.save_util import load_from_zip_file


def ppo_from_student(path: str, env: Any, log_std: float | None = None, **ppo_kwargs: Any) -> PPO:
    """A PPO whose policy is the saved student's (actor, critic head and standardiser), ready to ``learn``.

    :param path: a DAgger model zip
    :param env: the env to fine-tune in (the student's observation: no controller wrapper)
    :param log_std: set the exploration noise's log standard deviation to this (None: the student's)
    :param ppo_kwargs: PPO's arguments (``policy_kwargs`` is the student's and may not be given)
    :raises ValueError: a zip that is not a DAgger model, or ``policy_kwargs`` given
    """
    if "policy_kwargs" in ppo_kwargs:
        raise ValueError("ppo_kwargs: policy_kwargs is the student's; it cannot be given")
    try:
        data, _, _ = load_from_zip_file(path, device="cpu")
    except (zipfile.BadZipFile, ValueError, FileNotFoundError) as error:
        raise ValueError(f"path: {path!r} is not a readable model zip ({error})") from error
    if not data or "policy_kwargs" not in data or "steps_per_round" not in data:
        raise ValueError(f"path: {path!r} is not a DAgger student (no steps_per_round in its data)")
    model = PPO("MlpPolicy", env, policy_kwargs=data["policy_kwargs"], **ppo_kwargs)
    model.set_parameters(path, exact_match=False, device=model.device)
    if log_std is not None:
        model.policy.log_std.data.fill_(float(log_std))
    return model
