<!--
  humanoid17: the project's own 17-hinge humanoid (the paper's count of actuated degrees of freedom).

  Geometry and masses are those of pybullet_data's mjcf/humanoid.xml (itself from MuJoCo), cut down
  to the hinges that walking in the sagittal plane needs, with ankles kept:
    abdomen_y; per leg hip_x, hip_y, knee, ankle_y, ankle_x; per arm shoulder1, shoulder2, elbow.
  abdomen_z, abdomen_x and hip_z are removed (their bodies are welded), and so is the floor: the
  environment adds its own plane, whose friction is an argument.
  PyBullet's MJCF import ignores damping, armature and motor gears: torque limits live in body.py.
-->
<mujoco model="humanoid17">
    <compiler inertiafromgeom="true" angle="degree"/>
    <default>
        <joint limited="true" damping="1" armature="0"/>
        <geom contype="1" conaffinity="1" condim="3" rgba="0.8 0.6 0.4 1" margin="0.001"/>
    </default>
    <worldbody>
        <body name="torso" pos="0 0 1.4">
            <geom name="torso1" type="capsule" fromto="0 -.07 0 0 .07 0" size="0.07"/>
            <geom name="head" type="sphere" pos="0 0 .19" size=".09"/>
            <geom name="uwaist" type="capsule" fromto="-.01 -.06 -.12 -.01 .06 -.12" size="0.06"/>
            <body name="lwaist" pos="-.01 0 -0.260" quat="1.000 0 -0.002 0">
                <geom name="lwaist" type="capsule" fromto="0 -.06 0 0 .06 0" size="0.06"/>
                <joint name="abdomen_y" type="hinge" pos="0 0 0.065" axis="0 1 0" range="-75 30"/>
                <body name="pelvis" pos="0 0 -0.165" quat="1.000 0 -0.002 0">
                    <geom name="butt" type="capsule" fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
                    <body name="right_thigh" pos="0 -0.1 -0.04">
                        <joint name="right_hip_x" type="hinge" pos="0 0 0" axis="1 0 0" range="-25 5"/>
                        <joint name="right_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20"/>
                        <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -.34" size="0.06"/>
                        <body name="right_shin" pos="0 0.01 -0.403">
                            <joint name="right_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2"/>
                            <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
                            <body name="right_foot" pos="0 0 -.39">
                                <joint name="right_ankle_y" type="hinge" pos="0 0 0.08" axis="0 1 0" range="-50 50"/>
                                <joint name="right_ankle_x" type="hinge" pos="0 0 0.04" axis="1 0 0.5" range="-50 50"/>
                                <geom name="right_foot_cap1" type="capsule" fromto="-.07 -0.02 0 0.14 -0.04 0" size="0.027"/>
                                <geom name="right_foot_cap2" type="capsule" fromto="-.07 0 0 0.14  0.02 0" size="0.027"/>
                            </body>
                        </body>
                    </body>
                    <body name="left_thigh" pos="0 0.1 -0.04">
                        <joint name="left_hip_x" type="hinge" pos="0 0 0" axis="-1 0 0" range="-25 5"/>
                        <joint name="left_hip_y" type="hinge" pos="0 0 0" axis="0 1 0" range="-110 20"/>
                        <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
                        <body name="left_shin" pos="0 -0.01 -0.403">
                            <joint name="left_knee" type="hinge" pos="0 0 .02" axis="0 -1 0" range="-160 -2"/>
                            <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
                            <body name="left_foot" pos="0 0 -.39">
                                <joint name="left_ankle_y" type="hinge" pos="0 0 0.08" axis="0 1 0" range="-50 50"/>
                                <joint name="left_ankle_x" type="hinge" pos="0 0 0.04" axis="1 0 0.5" range="-50 50"/>
                                <geom name="left_foot_cap1" type="capsule" fromto="-.07 0.02 0 0.14 0.04 0" size="0.027"/>
                                <geom name="left_foot_cap2" type="capsule" fromto="-.07 0 0 0.14  -0.02 0" size="0.027"/>
                            </body>
                        </body>
                    </body>
                </body>
            </body>
            <body name="right_upper_arm" pos="0 -0.17 0.06">
                <joint name="right_shoulder1" type="hinge" pos="0 0 0" axis="2 1 1" range="-85 60"/>
                <joint name="right_shoulder2" type="hinge" pos="0 0 0" axis="0 -1 1" range="-85 60"/>
                <geom name="right_uarm1" type="capsule" fromto="0 0 0 .16 -.16 -.16" size="0.04 0.16"/>
                <body name="right_lower_arm" pos=".18 -.18 -.18">
                    <joint name="right_elbow" type="hinge" pos="0 0 0" axis="0 -1 1" range="-90 50"/>
                    <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 .17 .17 .17" size="0.031"/>
                    <geom name="right_hand" type="sphere" pos=".18 .18 .18" size="0.04"/>
                </body>
            </body>
            <body name="left_upper_arm" pos="0 0.17 0.06">
                <joint name="left_shoulder1" type="hinge" pos="0 0 0" axis="2 -1 1" range="-60 85"/>
                <joint name="left_shoulder2" type="hinge" pos="0 0 0" axis="0 1 1" range="-60 85"/>
                <geom name="left_uarm1" type="capsule" fromto="0 0 0 .16 .16 -.16" size="0.04 0.16"/>
                <body name="left_lower_arm" pos=".18 .18 -.18">
                    <joint name="left_elbow" type="hinge" pos="0 0 0" axis="0 -1 -1" range="-90 50"/>
                    <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 .17 -.17 .17" size="0.031"/>
                    <geom name="left_hand" type="sphere" pos=".18 -.18 .18" size="0.04"/>
                </body>
            </body>
        </body>
    </worldbody>
</mujoco>
