"""One PyBullet physics client per environment: connect, ground, stepping with frame skip, state, close."""

from __future__ import annotations

import functools

import pybullet
import pybullet_data
from pybullet_utils.bullet_client import BulletClient


class Simulation:
    """Owns one ``BulletClient`` so that envs in one process (or in subprocesses) never share physics.

    The physics runs at ``physics_hz``; a control step is ``frame_skip`` physics steps, taken by one
    ``stepSimulation`` call with ``numSubSteps = frame_skip``. Bullet then runs exactly the same
    1/physics_hz steps a manual loop would, and a TORQUE_CONTROL command or an external torque
    (both cleared after every ``stepSimulation``) holds for the whole control step without being
    resent: one Python round trip per control step instead of ``frame_skip``.

    :param physics_hz: physics steps per simulated second.
    :param frame_skip: physics steps per control step.
    :param gui: open PyBullet's GUI (needs a display) instead of the headless DIRECT mode.
    """

    def __init__(self, physics_hz: float, frame_skip: int, gui: bool = False) -> None:
        self.physics_hz = float(physics_hz)
        self.frame_skip = int(frame_skip)
        self.client: BulletClient | None = BulletClient(pybullet.GUI if gui else pybullet.DIRECT)
        self.client.setAdditionalSearchPath(pybullet_data.getDataPath())
        self.client.setGravity(0.0, 0.0, -9.81)
        self.client.setPhysicsEngineParameter(
            fixedTimeStep=self.frame_skip / self.physics_hz, numSubSteps=self.frame_skip
        )
        if gui:
            self.client.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        # Bound once: BulletClient builds a new partial on every attribute access (hot path).
        self._step = functools.partial(pybullet.stepSimulation, physicsClientId=self.client._client)
        self.ground_id = -1

    @property
    def dt(self) -> float:
        """Simulated seconds per control step."""
        return self.frame_skip / self.physics_hz

    def add_ground(self, friction: float) -> int:
        """Load a flat plane with the given lateral friction coefficient and return its body id."""
        self.ground_id = self.client.loadURDF("plane.urdf", useFixedBase=True)
        self.client.changeDynamics(self.ground_id, -1, lateralFriction=float(friction))
        return self.ground_id

    def step(self) -> None:
        """Advance one control step (``frame_skip`` physics steps)."""
        self._step()

    def save_state(self) -> int:
        return self.client.saveState()

    def restore_state(self, state_id: int) -> None:
        self.client.restoreState(stateId=state_id)

    def close(self) -> None:
        """Disconnect the client; safe to call more than once."""
        if self.client is not None:
            try:
                self.client.disconnect()
            except pybullet.error:
                pass  # the server is already gone (e.g. the GUI window was closed by hand)
            self.client = None
