<mujoco model="jam_jar">
  <!-- The jam jar. The jam is a contact-free volume (geom jam, 0.03 m deep): viscous jam does not push
       a knife back, it sticks to it; sim/task/scoring.py marks the knife loaded when its blade dips into the volume.
       Hollow from primitives (sim/world/props.py Jar): radius 0.04 m, height 0.08 m,
       walls 0.004 m, 12 box walls on a cylinder bottom. Origin at the centre of
       the bottom face, +z up. -->
  <default>
    <default class="jam_jar">
      <geom rgba="0.8 0.8 0.85 0.45" friction="0.6 0.005 0.0001" solref="0.005 1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="jam_jar">
      <inertial pos="0 0 0.0400" mass="0.3" diaginertia="3e-4 3e-4 2e-4"/>
      <geom name="jam_jar_bottom" class="jam_jar" type="cylinder" size="0.04 0.002" pos="0 0 0.002"/>
      <geom name="jam_jar_wall0" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03800 0.00000 0.0420" euler="0 0 0.00"/>
      <geom name="jam_jar_wall1" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03291 0.01900 0.0420" euler="0 0 30.00"/>
      <geom name="jam_jar_wall2" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.01900 0.03291 0.0420" euler="0 0 60.00"/>
      <geom name="jam_jar_wall3" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.00000 0.03800 0.0420" euler="0 0 90.00"/>
      <geom name="jam_jar_wall4" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.01900 0.03291 0.0420" euler="0 0 120.00"/>
      <geom name="jam_jar_wall5" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03291 0.01900 0.0420" euler="0 0 150.00"/>
      <geom name="jam_jar_wall6" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03800 0.00000 0.0420" euler="0 0 180.00"/>
      <geom name="jam_jar_wall7" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03291 -0.01900 0.0420" euler="0 0 210.00"/>
      <geom name="jam_jar_wall8" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.01900 -0.03291 0.0420" euler="0 0 240.00"/>
      <geom name="jam_jar_wall9" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.00000 -0.03800 0.0420" euler="0 0 270.00"/>
      <geom name="jam_jar_wall10" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.01900 -0.03291 0.0420" euler="0 0 300.00"/>
      <geom name="jam_jar_wall11" class="jam_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03291 -0.01900 0.0420" euler="0 0 330.00"/>
      <geom name="jam" type="cylinder" size="0.036000000000000004 0.015" pos="0 0 0.019" contype="0" conaffinity="0" group="1" rgba="0.6 0.05 0.15 1" mass="0"/>
    </body>
  </worldbody>
</mujoco>
