"""humanoid_walk_sb3: the pieces that need Stable-Baselines3 (and torch's tensorboard writer) on top of the env
package, which itself needs only Gymnasium, PyBullet and NumPy.

- ``WalkingMetricsCallback``: logs the walking metrics (``humanoid_walk_env.metrics``) for any SB3 algorithm;
- ``run_policy``: runs any ``predict()`` policy through a VecEnv with the same metrics and keys;
- ``AssistCurriculum``: a callback that lowers the balance aid as the agent copes;
- ``env_facts``: dt, mass, m g h and reset infos read from a VecEnv.

Imports go one way: ``humanoid_walk_env`` <- ``humanoid_walk_sb3`` <- ``baselines`` <- ``tree_agents`` <-
``humanoid_walk_cli``. The old paths (``humanoid_walk_env.assist_curriculum``, ``humanoid_walk_env.metrics``'s
``WalkingMetricsCallback`` and ``run_policy``, ``humanoid_walk_env.metrics.callback``, ``.runner``,
``._env_facts``) still work for a deprecation period, with a ``DeprecationWarning``.
"""

from humanoid_walk_sb3.assist_curriculum import AssistCurriculum, ExplorationBoost
from humanoid_walk_sb3.metrics_callback import WalkingMetricsCallback
from humanoid_walk_sb3.runner import run_policy

__all__ = ["AssistCurriculum", "ExplorationBoost", "WalkingMetricsCallback", "run_policy"]
