<!-- The RV-2A alone on the table top (z = 0): the scene of the robot's own tests. -->
<mujoco model="rv2a scene">
  <include file="rv2a.xml"/>

  <statistic center="0.3 0 0.35" extent="0.9"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <quality offsamples="0" numslices="12" numstacks="6" shadowsize="0"/>
  </visual>

  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" castshadow="false"/>
    <geom name="table" type="plane" size="1 1 0.05" rgba="0.7 0.65 0.55 1"/>
  </worldbody>
</mujoco>
