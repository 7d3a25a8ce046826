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
#: v0 (the paper's body, frozen) and v1 (a body that can balance: ``humanoid17_v1``), each on two grounds.
ENV_IDS = ("HumanoidWalk-v0", "HumanoidWalkSlippery-v0", "HumanoidWalk-v1", "HumanoidWalkSlippery-v1")
_VERSION_MODELS = {"v0": "humanoid17", "v1": "humanoid17_v1"}


def _register() -> None:
    for env_id in ENV_IDS:
        version = env_id.rsplit("-", 1)[1]
        friction = LOW_FRICTION if env_id.startswith("HumanoidWalkSlippery") else HIGH_FRICTION
        kwargs = {"ground_friction": friction}
        if version != "v0":  # v0's kwargs stay exactly as registered (its model is the default)
            kwargs["model"] = _VERSION_MODELS[version]
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="humanoid_walk_env.walk_env:HumanoidWalkEnv",
                max_episode_steps=MAX_EPISODE_STEPS,
                kwargs=kwargs,
            )


_register()

__all__ = ["ENV_IDS", "HIGH_FRICTION", "LOW_FRICTION", "MAX_EPISODE_STEPS", "HumanoidWalkEnv"]
