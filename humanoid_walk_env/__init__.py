"""humanoid_walk_env: the HumanoidWalk Gymnasium environments (PyBullet), their wrappers and metrics.

Importing the package registers the env ids, because Gymnasium 1.x loads no entry-point plugins:
``gymnasium.make("HumanoidWalk-v2")`` after ``import humanoid_walk_env``, or
``gymnasium.make("humanoid_walk_env:HumanoidWalk-v2")`` without it (also in SubprocVecEnv workers).
"""

from gymnasium.envs.registration import register, registry

# First: imports pybullet with its C banner filtered (c_output.py), before any module that uses it.
from humanoid_walk_env import c_output  # noqa: F401  (isort: keep first)
from humanoid_walk_env.pd_servos import TUNED_KD, TUNED_KP
from humanoid_walk_env.walk_env import HIGH_FRICTION, LOW_FRICTION, HumanoidWalkEnv

#: Control steps per episode of the registered ids (16.7 s at 60 Hz).
MAX_EPISODE_STEPS = 1000
#: v0 (the paper's body, frozen), v1 (a body that can balance: ``humanoid17_v1``, frozen) and v2 (v1's body with
#: defaults a learner can use: pd servos, the walking task), each on two grounds; v2 also on a ground that changes
#: every episode (friction, slope, ice, pushes: ``arenas.RandomArena``), for training under perturbation.
ENV_IDS = (
    "HumanoidWalk-v0", "HumanoidWalkSlippery-v0", "HumanoidWalk-v1", "HumanoidWalkSlippery-v1", "HumanoidWalk-v2",
    "HumanoidWalkSlippery-v2", "HumanoidWalkPerturbed-v2",
)  # fmt: skip
#: The newest id: what the CLI and the README start from.
LATEST_ENV_ID = "HumanoidWalk-v2"
_VERSION_MODELS = {"v0": "humanoid17", "v1": "humanoid17_v1", "v2": "humanoid17_v1"}
#: What v2 registers beside v1's body (the class docstring's Version History says why). Flat keywords, so that a
#: group passed to ``gymnasium.make`` (``servos={...}``, ``task={...}``) overrides them.
V2_KWARGS = {
    "control": "pd", "pd_kp": dict(TUNED_KP), "pd_kd": dict(TUNED_KD), "task": "walking", "physics_rate_power": True,
}  # fmt: skip


def _register() -> None:
    for env_id in ENV_IDS:
        version = env_id.rsplit("-", 1)[1]
        friction = LOW_FRICTION if env_id.startswith("HumanoidWalkSlippery") else HIGH_FRICTION
        kwargs: dict = {"ground_friction": friction}
        if env_id.startswith("HumanoidWalkPerturbed"):
            kwargs = {"arena": "random"}  # the arena draws each episode's ground
        if version != "v0":  # v0's kwargs stay exactly as registered (its model is the default)
            kwargs["model"] = _VERSION_MODELS[version]
        if version == "v2":
            kwargs.update(V2_KWARGS)
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="humanoid_walk_env.walk_env:HumanoidWalkEnv",
                max_episode_steps=MAX_EPISODE_STEPS,
                kwargs=kwargs,
            )


_register()

__all__ = ["ENV_IDS", "HIGH_FRICTION", "LATEST_ENV_ID", "LOW_FRICTION", "MAX_EPISODE_STEPS", "HumanoidWalkEnv"]
