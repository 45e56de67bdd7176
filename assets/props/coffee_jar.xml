<mujoco model="coffee_jar">
  <!-- A coffee-task jar (C, D, E: coffee, sugar, creamer). Its loose content is a contact-free volume
       (geom content, up to 0.065 m, coloured by sim/world/scene.py): loose grains yield to a spoon. sim/task/scoring.py
       puts a spoonful of the jar's granules into the spoon's bowl when the bowl comes back up out of it.
       Hollow from primitives (sim/world/props.py Jar): radius 0.04 m, height 0.08 m,
       walls 0.004 m, 12 box walls on a cylinder bottom. Origin at the centre of
       the bottom face, +z up. -->
  <default>
    <default class="coffee_jar">
      <geom rgba="0.55 0.45 0.35 0.5" friction="0.6 0.005 0.0001" solref="0.005 1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="coffee_jar">
      <inertial pos="0 0 0.0400" mass="0.3" diaginertia="3e-4 3e-4 2e-4"/>
      <geom name="coffee_jar_bottom" class="coffee_jar" type="cylinder" size="0.04 0.002" pos="0 0 0.002"/>
      <geom name="coffee_jar_wall0" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03800 0.00000 0.0420" euler="0 0 0.00"/>
      <geom name="coffee_jar_wall1" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03291 0.01900 0.0420" euler="0 0 30.00"/>
      <geom name="coffee_jar_wall2" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.01900 0.03291 0.0420" euler="0 0 60.00"/>
      <geom name="coffee_jar_wall3" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.00000 0.03800 0.0420" euler="0 0 90.00"/>
      <geom name="coffee_jar_wall4" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.01900 0.03291 0.0420" euler="0 0 120.00"/>
      <geom name="coffee_jar_wall5" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03291 0.01900 0.0420" euler="0 0 150.00"/>
      <geom name="coffee_jar_wall6" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03800 0.00000 0.0420" euler="0 0 180.00"/>
      <geom name="coffee_jar_wall7" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.03291 -0.01900 0.0420" euler="0 0 210.00"/>
      <geom name="coffee_jar_wall8" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.01900 -0.03291 0.0420" euler="0 0 240.00"/>
      <geom name="coffee_jar_wall9" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="-0.00000 -0.03800 0.0420" euler="0 0 270.00"/>
      <geom name="coffee_jar_wall10" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.01900 -0.03291 0.0420" euler="0 0 300.00"/>
      <geom name="coffee_jar_wall11" class="coffee_jar" type="box" size="0.0020 0.01122 0.0380" pos="0.03291 -0.01900 0.0420" euler="0 0 330.00"/>
      <geom name="content" type="cylinder" size="0.0355 0.0305" pos="0 0 0.0345" contype="0" conaffinity="0" group="1" rgba="0.5 0.4 0.3 1" mass="0"/>
    </body>
  </worldbody>
</mujoco>
