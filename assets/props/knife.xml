<mujoco model="knife">
  <!-- The jam knife (sim/world/props.py Knife): blade 0.1 x 0.02 x 0.002 m,
       handle 0.1 m. Tool frame: origin at the centre of the blade, +x along the blade
       towards the handle, +z normal to the flat. The handle sits flush with the blade's underside
       so that the blade can lie flat on the toast. -->
  <default>
    <default class="knife">
      <geom friction="0.4 0.005 0.0001" solref="0.005 1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="knife">
      <inertial pos="0.06 0 0" mass="0.05" diaginertia="1e-5 8e-5 8e-5"/>
      <geom name="knife_blade" class="knife" type="box" size="0.05 0.01 0.001" rgba="0.8 0.8 0.85 1"/>
      <geom name="knife_handle" class="knife" type="capsule" fromto="0.0580 0 0.0070 0.1420 0 0.0070" size="0.008" rgba="0.2 0.15 0.1 1"/>
      <site name="knife_blade_centre" pos="0 0 0" size="0.002" rgba="0 1 0 1"/>
    </body>
  </worldbody>
</mujoco>
