<!--
  humanoid17_v1: the body of HumanoidWalk-v1, humanoid17 changed so that it can balance without the aid.

  Still 17 hinges, derived from humanoid17.xml (v0, frozen). The changes, each measured in
  docs/humanoid_walk_v1.md (and in shared/design/findings.md's body probe):
  F  flat box feet 0.25 x 0.09 x 0.05 m (human size), the ankle over the rear third: contact over
     an area instead of along the two thin capsules' lines, a support polygon that does not roll;
  H  hip_x -25..+15 deg (real adduction, the swing foot can be placed under the body), and
     ankle_x about (1, 0, 0) instead of the oblique (1, 0, 0.5) whose roll also yawed the foot;
  I  explicit <inertial> elements: PyBullet's MJCF import puts a body's centre of mass at its last
     geom's centre if that is a fromto capsule and otherwise at the body origin, and ignores a
     geom's pos. The torso's mass sat on the uwaist capsule, 0.155 m below the three geoms'
     centre of mass; the box feet and the lower arms (capsule + hand sphere) needed it as well.
     The values are the geoms' own mass properties at density 1000 (masses unchanged);
  Y  hip_z (yaw, -30..+30 deg) in place of shoulder2, so heading can be held: the count stays 17.
  The floor is left out as in v0: the environment adds its own plane.
-->
<mujoco model="humanoid17_v1">
    <compiler inertiafromgeom="true" angle="degree"/>
    <default>
        <joint limited="true" damping="1" armature="0"/>
        <geom contype="1" conaffinity="1" condim="3" rgba="0.8 0.6 0.4 1" margin="0.001"/>
    </default>
    <worldbody>
        <body name="torso" pos="0 0 1.4">
            <!-- torso1 + head + uwaist: 8.91 kg, centre of mass 0.035 m above the origin -->
            <inertial pos="-0.0025 0 0.0347" mass="8.9115" diaginertia="0.1734 0.1542 0.0413"/>
            <geom name="torso1" type="capsule" fromto="0 -.07 0 0 .07 0" size="0.07"/>
            <geom name="head" type="sphere" pos="0 0 .19" size=".09"/>
            <geom name="uwaist" type="capsule" fromto="-.01 -.06 -.12 -.01 .06 -.12" size="0.06"/>
            <body name="lwaist" pos="-.01 0 -0.260" quat="1.000 0 -0.002 0">
                <geom name="lwaist" type="capsule" fromto="0 -.06 0 0 .06 0" size="0.06"/>
                <joint name="abdomen_y" type="hinge" pos="0 0 0.065" axis="0 1 0" range="-75 30"/>
                <body name="pelvis" pos="0 0 -0.165" quat="1.000 0 -0.002 0">
                    <geom name="butt" type="capsule" fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
                    <body name="right_thigh" pos="0 -0.1 -0.04">
                        <joint name="right_hip_x" type="hinge" pos="0 0 0" axis="1 0 0" range="-25 15"/>
                        <joint name="right_hip_z" type="hinge" pos="0 0 0" axis="0 0 1" range="-30 30"/>
                        <joint name="right_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20"/>
                        <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -.34" size="0.06"/>
                        <body name="right_shin" pos="0 0.01 -0.403">
                            <joint name="right_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2"/>
                            <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
                            <body name="right_foot" pos="0 0 -.39">
                                <inertial pos="0.0417 0 0" mass="1.125" diaginertia="0.000994 0.006094 0.006619"/>
                                <joint name="right_ankle_y" type="hinge" pos="0 0 0.08" axis="0 1 0" range="-50 50"/>
                                <joint name="right_ankle_x" type="hinge" pos="0 0 0.04" axis="1 0 0" range="-50 50"/>
                                <geom name="right_foot" type="box" pos="0.0417 0 0" size="0.125 0.045 0.025"/>
                            </body>
                        </body>
                    </body>
                    <body name="left_thigh" pos="0 0.1 -0.04">
                        <joint name="left_hip_x" type="hinge" pos="0 0 0" axis="-1 0 0" range="-25 15"/>
                        <joint name="left_hip_z" type="hinge" pos="0 0 0" axis="0 0 -1" range="-30 30"/>
                        <joint name="left_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20"/>
                        <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
                        <body name="left_shin" pos="0 -0.01 -0.403">
                            <joint name="left_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2"/>
                            <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
                            <body name="left_foot" pos="0 0 -.39">
                                <inertial pos="0.0417 0 0" mass="1.125" diaginertia="0.000994 0.006094 0.006619"/>
                                <joint name="left_ankle_y" type="hinge" pos="0 0 0.08" axis="0 1 0" range="-50 50"/>
                                <joint name="left_ankle_x" type="hinge" pos="0 0 0.04" axis="1 0 0" range="-50 50"/>
                                <geom name="left_foot" type="box" pos="0.0417 0 0" size="0.125 0.045 0.025"/>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="right_upper_arm" pos="0 -0.17 0.06">
                <joint name="right_shoulder1" type="hinge" pos="0 0 0" axis="2 1 1" range="-85 60"/>
                <geom name="right_uarm1" type="capsule" fromto="0 0 0 .16 -.16 -.16" size="0.04 0.16"/>
                <body name="right_lower_arm" pos=".18 -.18 -.18">
                    <!-- forearm capsule + hand sphere, principal axis along the forearm (1, 1, 1) -->
                    <inertial pos="0.1095 0.1094 0.1094" quat="0.8881 -0.3251 0.3251 0" mass="1.2231"
                              diaginertia="0.01362 0.01362 0.000619"/>
                    <joint name="right_elbow" type="hinge" pos="0 0 0" axis="0 -1 1" range="-90 50"/>
                    <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 .17 .17 .17" size="0.031"/>
                    <geom name="right_hand" type="sphere" pos=".18 .18 .18" size="0.04"/>
                </body>
            </body>
            <body name="left_upper_arm" pos="0 0.17 0.06">
                <joint name="left_shoulder1" type="hinge" pos="0 0 0" axis="2 -1 1" range="-60 85"/>
                <geom name="left_uarm1" type="capsule" fromto="0 0 0 .16 .16 -.16" size="0.04 0.16"/>
                <body name="left_lower_arm" pos=".18 .18 -.18">
                    <inertial pos="0.1098 -0.1098 0.1098" quat="0.8881 0.3251 0.3251 0" mass="1.2223"
                              diaginertia="0.01359 0.01359 0.000616"/>
                    <joint name="left_elbow" type="hinge" pos="0 0 0" axis="0 -1 -1" range="-90 50"/>
                    <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 .17 -.17 .17" size="0.031"/>
                    <geom name="left_hand" type="sphere" pos=".18 -.18 .18" size="0.04"/>
                </body>
            </body>
        </body>
    </worldbody>
</mujoco>
