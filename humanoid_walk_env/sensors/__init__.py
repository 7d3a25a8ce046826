"""What a robot's sensors and motor drivers add to the ideal simulator: noise and bias on the observation
(``noise.py``) and a control delay of whole steps (``delay.py``). Each is an env option whose default changes
nothing (``sensor_noise``, ``sensor_bias``, ``control_delay``; ``docs/environment.md``, Sensors)."""

from humanoid_walk_env.sensors.delay import MAX_CONTROL_DELAY, ActionDelay, check_control_delay
from humanoid_walk_env.sensors.noise import CHANNEL_GROUPS, IMU_NOISE, SensorNoise, noise_seed

__all__ = [
    "CHANNEL_GROUPS",
    "IMU_NOISE",
    "MAX_CONTROL_DELAY",
    "ActionDelay",
    "SensorNoise",
    "check_control_delay",
    "noise_seed",
]
