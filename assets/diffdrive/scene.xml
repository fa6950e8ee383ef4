<!-- The robot on a plain 5 m floor, for looking at it on its own (arenas are built by
     embodied.executors.mujoco.mjcf, which includes diffdrive.xml the same way). -->
<mujoco model="diffdrive scene">
  <include file="diffdrive.xml"/>
  <option timestep="0.002" integrator="implicitfast" cone="pyramidal"/>
  <visual>
    <quality shadowsize="0" offsamples="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2.5 2.5 0.05" rgba="0.8 0.8 0.8 1" priority="1"/>
    <camera name="top" pos="0 0 6" xyaxes="1 0 0 0 1 0"/>
  </worldbody>
</mujoco>
