<mujoco model="spoon">
  <!-- The coffee spoon (sim/world/props.py Spoon): length 0.16 m, bowl radius 0.018 m, bowl
       depth 0.008 m. Tool frame: origin at the bowl centre (half way up the bowl), +x along the
       handle towards its end, +z normal to the bowl's opening. The bowl is a thin disc and a
       ring of 10 boxes so that it can hold granules (mesh collision would be convex). -->
  <default>
    <default class="spoon">
      <geom rgba="0.75 0.75 0.78 1" friction="0.8 0.005 0.0001" solref="0.005 1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="spoon">
      <inertial pos="0.05 0 0" mass="0.03" diaginertia="1e-5 6e-5 6e-5"/>
      <geom name="spoon_bowl" class="spoon" type="cylinder" size="0.018 0.00075" pos="0 0 -0.00475"/>
      <geom name="spoon_rim_wall0" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="0.01725 0.00000 0.0000" euler="0 0 0.00"/>
      <geom name="spoon_rim_wall1" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="0.01396 0.01014 0.0000" euler="0 0 36.00"/>
      <geom name="spoon_rim_wall2" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="0.00533 0.01641 0.0000" euler="0 0 72.00"/>
      <geom name="spoon_rim_wall3" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="-0.00533 0.01641 0.0000" euler="0 0 108.00"/>
      <geom name="spoon_rim_wall4" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="-0.01396 0.01014 0.0000" euler="0 0 144.00"/>
      <geom name="spoon_rim_wall5" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="-0.01725 0.00000 0.0000" euler="0 0 180.00"/>
      <geom name="spoon_rim_wall6" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="-0.01396 -0.01014 0.0000" euler="0 0 216.00"/>
      <geom name="spoon_rim_wall7" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="-0.00533 -0.01641 0.0000" euler="0 0 252.00"/>
      <geom name="spoon_rim_wall8" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="0.00533 -0.01641 0.0000" euler="0 0 288.00"/>
      <geom name="spoon_rim_wall9" class="spoon" type="box" size="0.0008 0.00635 0.0040" pos="0.01396 -0.01014 0.0000" euler="0 0 324.00"/>
      <geom name="spoon_handle" class="spoon" type="box" size="0.0620 0.005 0.0015" pos="0.0800 0 0.0040"/>
      <site name="spoon_bowl_centre" pos="0 0 0" size="0.002" rgba="0 1 0 1"/>
    </body>
  </worldbody>
</mujoco>
