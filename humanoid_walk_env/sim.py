"""One PyBullet physics client per environment: connect, ground, stepping with frame skip, state, close."""

from __future__ import annotations

import functools

import pybullet
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.c_output import filtered_c_output
from humanoid_walk_env.display import check_gui_display


class Simulation:
    """Owns one ``BulletClient`` so that envs in one process (or in subprocesses) never share physics.

    The physics runs at ``physics_hz``; a control step is ``frame_skip`` physics steps. By default
    one ``stepSimulation`` call with ``numSubSteps = frame_skip`` takes them: Bullet runs exactly
    the same 1/physics_hz steps a manual loop would, and a TORQUE_CONTROL command (cleared after
    every ``stepSimulation``) holds for the whole control step: one Python round trip per control
    step instead of ``frame_skip``. With ``manual_substeps`` each call is one physics step, so that
    hooks can run around each (``substeps.py``), for feedback that must be recomputed at the physics
    rate: the balance aid held over a whole 60 Hz control step flung a crouching body into the air,
    recomputed at 240 Hz it held it.

    :param physics_hz: physics steps per simulated second.
    :param frame_skip: physics steps per control step.
    :param manual_substeps: one physics step per ``stepSimulation`` call.
    :param gui: open PyBullet's GUI (needs a display) instead of the headless DIRECT mode.
    :raises display.NoDisplayError: ``gui`` where no display can be opened (PyBullet's own failure there ends
        the process with nothing printed)
    """

    def __init__(self, physics_hz: float, frame_skip: int, manual_substeps: bool = False, gui: bool = False) -> None:
        self.physics_hz = float(physics_hz)
        self.frame_skip = int(frame_skip)
        self.manual_substeps = bool(manual_substeps)
        if gui:
            check_gui_display()
        with filtered_c_output():  # connect echoes ``argv[0]=`` from C on every client
            self.client: BulletClient | None = BulletClient(pybullet.GUI if gui else pybullet.DIRECT)
        self.client.setAdditionalSearchPath(pybullet_data.getDataPath())
        self.client.setGravity(0.0, 0.0, -9.81)
        calls = self.frame_skip if self.manual_substeps else 1
        self.client.setPhysicsEngineParameter(
            fixedTimeStep=self.frame_skip / (self.physics_hz * calls),
            numSubSteps=self.frame_skip // calls,
            # Without it the broadphase orders contact pairs by memory address, so two clients
            # in one process (or one client over time) can diverge from the same state.
            deterministicOverlappingPairs=1,
        )
        if gui:
            self.client.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        #: One ``stepSimulation`` call: a whole control step, or with ``manual_substeps`` one physics step
        #: (``substeps.SubstepLoop`` takes the control step). Bound once: BulletClient builds a new partial on
        #: every attribute access (hot path).
        self.step_call = functools.partial(pybullet.stepSimulation, physicsClientId=self.client._client)
        self.ground_id = -1

    @property
    def dt(self) -> float:
        """Simulated seconds per control step."""
        return self.frame_skip / self.physics_hz

    def add_ground(self, friction: float, orientation: tuple[float, float, float, float] | None = None) -> int:
        """Load a plane through the origin with the given lateral friction coefficient and return its body id.

        :param friction: the plane's lateral friction coefficient
        :param orientation: the plane's quaternion (x, y, z, w); None: level
        """
        if orientation is None:
            self.ground_id = self.client.loadURDF("plane.urdf", useFixedBase=True)
        else:
            self.ground_id = self.client.loadURDF("plane.urdf", baseOrientation=orientation, useFixedBase=True)
        self.client.changeDynamics(self.ground_id, -1, lateralFriction=float(friction))
        return self.ground_id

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
