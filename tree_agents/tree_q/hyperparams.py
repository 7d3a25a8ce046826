"""PartitionTreeQ's tuned arguments per env id, read from ``tree_agents/hyperparams/tree_q.yml``.

The file is in rl-baselines3-zoo's format; the zoo-only keys (budget, policy, wrappers, env
arguments) are left out here so the result can be passed straight to ``PartitionTreeQ(...)``.
The entry's env (the balance aid on, PostureActions) is then yours to build: ``tree_agents.tuned.tuned_setup``
gives the arguments and that env together.
"""

from __future__ import annotations

import pathlib
from typing import Any

import yaml

HYPERPARAMS_FILE = pathlib.Path(__file__).resolve().parents[1] / "hyperparams" / "tree_q.yml"
ZOO_ONLY_KEYS = ("n_timesteps", "policy", "env_wrapper", "env_kwargs", "normalize", "n_envs", "frame_stack")


def tree_q_hyperparams(env_id: str) -> dict[str, Any]:
    """The model arguments of ``env_id``'s entry.

    :param env_id: a key of tree_q.yml (HumanoidWalk-v0, HumanoidWalkSlippery-v0, CartPole-v1)
    """
    entries = yaml.safe_load(HYPERPARAMS_FILE.read_text())
    if env_id not in entries:
        raise ValueError(f"env_id must be one of {sorted(entries)} (the entries of {HYPERPARAMS_FILE}), got {env_id!r}")
    return {k: v for k, v in entries[env_id].items() if k not in ZOO_ONLY_KEYS}
