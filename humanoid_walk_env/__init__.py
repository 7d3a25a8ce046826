"""humanoid_walk_env: the HumanoidWalk Gymnasium environments (PyBullet), their wrappers and metrics.

Importing the package registers the env ids, because Gymnasium 1.x loads no entry-point plugins:
``gymnasium.make("HumanoidWalk-v0")`` after ``import humanoid_walk_env``, or
``gymnasium.make("humanoid_walk_env:HumanoidWalk-v0")`` without it (also in SubprocVecEnv workers).
"""

from gymnasium.envs.registration import register, registry

# First: imports pybullet with its C banner filtered (c_output.py), before any module that uses it.
from humanoid_walk_env import c_output  # noqa: F401  (isort: keep first)
from humanoid_walk_env.walk_env import HIGH_FRICTION, LOW_FRICTION, HumanoidWalkEnv

#: Control steps per episode of the registered ids (16.7 s at 60 Hz).
MAX_EPISODE_STEPS = 1000
ENV_IDS = ("HumanoidWalk-v0", "HumanoidWalkSlippery-v0")


def _register() -> None:
    for env_id, friction in zip(ENV_IDS, (HIGH_FRICTION, LOW_FRICTION)):
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="humanoid_walk_env.walk_env:HumanoidWalkEnv",
                max_episode_steps=MAX_EPISODE_STEPS,
                kwargs={"ground_friction": friction},
            )


_register()

__all__ = ["ENV_IDS", "HIGH_FRICTION", "LOW_FRICTION", "MAX_EPISODE_STEPS", "HumanoidWalkEnv"]
