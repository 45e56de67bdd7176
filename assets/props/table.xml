<mujoco model="table">
  <!-- The table (sim/world/props.py Table): its top face is the plane z = 0 of the world. -->
  <worldbody>
    <body name="table">
      <geom name="table_top" type="box" size="0.5 0.7 0.02" pos="0.3 0 -0.02" rgba="0.55 0.42 0.3 1" friction="0.7 0.005 0.0001" solref="0.005 1"/>
    </body>
  </worldbody>
</mujoco>
