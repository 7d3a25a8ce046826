"""Named sets of PartitionTreeQ arguments.

``PAPER_SETTINGS`` is the paper's agent (Hulsizer, Houck and Reid, section 3): one-step Q-learning,
children of a split that start from nothing (``inherit_q=False``: the old partition's knowledge is
thrown away, the paper's "knowledge leak"), the std rule with 20 examples and no other guard, no
replay, no traces, plain one-step epsilon-greedy. It sets the learning rule only; the step size,
discount and epsilon schedule stay the task's (the class defaults, or a ``tree_q.yml`` entry),
which the paper does not give.

    PartitionTreeQ.paper("TreeQPolicy", env)                 # the classmethod
    PartitionTreeQ("TreeQPolicy", env, **PAPER_SETTINGS)     # the same
    humanoid-walk train --algo tree-q --hyperparams preset:paper
"""

from __future__ import annotations

from typing import Any

PAPER_SETTINGS: dict[str, Any] = {
    "n_step": 1,
    "inherit_q": False,
    "criterion": "std",
    "min_samples_split": 20,
    "min_samples_leaf": 1,
    "split_prior": 0.0,
    "refresh_targets": False,
    "trace_lambda": 0.0,
    "replay_size": 0,
    "exploration_hold": 0.0,
}

#: The presets ``--hyperparams preset:NAME`` knows.
PRESETS: dict[str, dict[str, Any]] = {"paper": PAPER_SETTINGS}
