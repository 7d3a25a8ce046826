"""Moved to ``humanoid_walk_sb3.env_facts`` (it needs SB3); this path re-exports it for a deprecation period."""

from humanoid_walk_env._deprecated import moved

_new = moved("humanoid_walk_env.metrics._env_facts", "humanoid_walk_sb3.env_facts")
globals().update({k: v for k, v in vars(_new).items() if not k.startswith("__")})
