<!-- A small differential-drive robot: box chassis, two driven wheels, a rear caster.
     Laid out like a MuJoCo Menagerie model; see README.md for dimensions and sources. -->
<mujoco model="diffdrive">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="diffdrive">
      <joint armature="0.002" damping="0.002"/>
      <geom contype="1" conaffinity="1" solref="0.01 1"/>
      <default class="chassis">
        <geom type="box" mass="2.0" material="self"/>
      </default>
      <default class="wheel">
        <joint type="hinge" axis="0 1 0"/>
        <geom type="cylinder" size="0.05 0.012" mass="0.15" friction="1.0 0.005 0.0001"
              rgba="0.10 0.10 0.10 1" euler="1.5707963 0 0" conaffinity="1"/>
      </default>
      <default class="caster">
        <!-- priority 2 and condim 1: the caster slides without friction whatever the tile -->
        <geom type="sphere" size="0.02" mass="0.05" priority="2" condim="1" rgba="0.6 0.6 0.6 1"
              contype="2" conaffinity="1"/>
      </default>
      <default class="drive">
        <velocity kv="0.3" forcerange="-0.5 0.5" ctrlrange="-20 20"/>
      </default>
    </default>
  </default>

  <asset>
    <!-- dm_control's reward colouring (visualize_reward) blends "self" from its default
         to its highlight; "effector" and "target" complete the set it expects. -->
    <material name="self" rgba="0.20 0.35 0.60 1"/>
    <material name="self_default" rgba="0.20 0.35 0.60 1"/>
    <material name="self_highlight" rgba="0.20 0.70 0.30 1"/>
    <material name="effector" rgba="0.10 0.10 0.10 1"/>
    <material name="effector_default" rgba="0.10 0.10 0.10 1"/>
    <material name="effector_highlight" rgba="0.10 0.10 0.10 1"/>
    <material name="target" rgba="0.35 0.75 0.35 1"/>
    <material name="target_default" rgba="0.35 0.75 0.35 1"/>
    <material name="target_highlight" rgba="0.35 0.75 0.35 1"/>
  </asset>

  <worldbody>
    <body name="base" pos="0 0 0.05" childclass="diffdrive">
      <freejoint name="root"/>
      <!-- centre of mass between the axle and the caster, so the robot rests on wheels and caster;
           contype 3: the chassis also meets the floor if it ever tips -->
      <geom name="chassis" class="chassis" size="0.14 0.10 0.03" pos="-0.04 0 0.02" contype="3"/>
      <site name="imu" pos="0 0 0.02"/>
      <camera name="follow" mode="trackcom" pos="-0.9 0 0.7" xyaxes="0 -1 0 0.6 0 0.8"/>
      <body name="left_wheel" pos="0 0.13 0">
        <joint name="left_wheel" class="wheel"/>
        <!-- contype 2 / 4: each wheel touches only its own floor plane (floor_left / floor_right) -->
        <geom name="left_wheel" class="wheel" contype="2"/>
      </body>
      <body name="right_wheel" pos="0 -0.13 0">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_wheel" class="wheel" contype="4"/>
      </body>
      <geom name="caster" class="caster" pos="-0.14 0 -0.03"/>
    </body>
  </worldbody>

  <actuator>
    <velocity name="left_wheel" joint="left_wheel" class="drive"/>
    <velocity name="right_wheel" joint="right_wheel" class="drive"/>
  </actuator>

  <sensor>
    <actuatorfrc name="left_force" actuator="left_wheel"/>
    <actuatorfrc name="right_force" actuator="right_wheel"/>
    <jointvel name="left_speed" joint="left_wheel"/>
    <jointvel name="right_speed" joint="right_wheel"/>
    <framepos name="base_pos" objtype="site" objname="imu"/>
    <framelinvel name="base_vel" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
