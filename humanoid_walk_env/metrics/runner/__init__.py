"""Moved to ``humanoid_walk_sb3.runner`` (it needs SB3); this path re-exports it for a deprecation period."""

from humanoid_walk_env._deprecated import moved

_new = moved("humanoid_walk_env.metrics.runner", "humanoid_walk_sb3.runner")
globals().update({k: v for k, v in vars(_new).items() if not k.startswith("__")})
