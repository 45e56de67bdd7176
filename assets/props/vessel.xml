<mujoco model="vessel">
  <!-- A round cup, hollow from primitives (sim/world/props.py Vessel): outer radius 0.035 m,
       height 0.09 m, walls 0.004 m; 8 box walls on a cylinder bottom.
       Body frame: origin at the centre of the bottom face, +z towards the opening, +x the lip. -->
  <default>
    <default class="vessel">
      <geom rgba="0.85 0.85 0.9 0.6" friction="0.6 0.005 0.0001" solref="0.005 1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="vessel">
      <inertial pos="0 0 0.0450" mass="0.08" diaginertia="1e-4 1e-4 5e-5"/>
      <geom name="vessel_bottom" class="vessel" type="cylinder" size="0.035 0.002" pos="0 0 0.002"/>
      <geom name="vessel_wall0" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="0.03300 0.00000 0.0470" euler="0 0 0.00"/>
      <geom name="vessel_wall1" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="0.02333 0.02333 0.0470" euler="0 0 45.00"/>
      <geom name="vessel_wall2" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="0.00000 0.03300 0.0470" euler="0 0 90.00"/>
      <geom name="vessel_wall3" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="-0.02333 0.02333 0.0470" euler="0 0 135.00"/>
      <geom name="vessel_wall4" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="-0.03300 0.00000 0.0470" euler="0 0 180.00"/>
      <geom name="vessel_wall5" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="-0.02333 -0.02333 0.0470" euler="0 0 225.00"/>
      <geom name="vessel_wall6" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="-0.00000 -0.03300 0.0470" euler="0 0 270.00"/>
      <geom name="vessel_wall7" class="vessel" type="box" size="0.0020 0.01500 0.0430" pos="0.02333 -0.02333 0.0470" euler="0 0 315.00"/>
      <site name="vessel_lip" pos="0.035 0 0.09" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
