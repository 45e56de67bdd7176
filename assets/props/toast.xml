<mujoco model="toast">
  <!-- A slice of toast (sim/world/props.py Toast): 0.1 x 0.1 x 0.012 m, lying flat.
       Origin at the centre of the bottom face; its edges are the body's x and y axes. -->
  <worldbody>
    <body name="toast">
      <geom name="toast" type="box" size="0.05 0.05 0.006" pos="0 0 0.006" rgba="0.85 0.65 0.35 1" friction="0.8 0.005 0.0001" solref="0.005 1"/>
    </body>
  </worldbody>
</mujoco>
