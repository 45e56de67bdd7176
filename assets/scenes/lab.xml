<mujoco model="lab">
  <!-- The tabletop lab every task scene shares: physics options, lights, cameras, the table.
       Timestep 1/564 s: 4 substeps per 141 Hz command. CG with an elliptic
       cone ran granules without leaks; 10 iterations at tolerance 1e-5 pour the same as 20 at
       1e-6 in half the time (tests/benchmarks/bench_pouring.py), 6 at 1e-4 leaked every
       granule. solref 0.005 s on props and granules is more than 2 timesteps. implicitfast as
       the robot file uses (its joint damping). Without the robot (sim/world/scene.py robot=False)
       this file is the whole world. -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0017730496453900709" integrator="implicitfast" solver="CG" cone="elliptic"
          iterations="10" tolerance="1e-5"/>
  <size memory="64M"/>
  <!-- Fixed, so that free bodies compiled far away (granules before they are placed) do not
       stretch the extent, which scales the near clipping plane of every camera. -->
  <statistic center="0.3 0 0.2" extent="1.2"/>
  <visual>
    <quality offsamples="0" numslices="12" numstacks="6" shadowsize="0"/>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>
  <worldbody>
    <light name="key" pos="0.6 -0.6 1.6" dir="-0.2 0.3 -1" castshadow="false" diffuse="0.5 0.5 0.5"/>
    <camera name="front" pos="1.1 -0.85 0.8" xyaxes="0.695 0.719 0 -0.308 0.298 0.904" fovy="50"/>
    <camera name="top" pos="0.35 0 1.2" xyaxes="0 -1 0 1 0 0" fovy="50"/>
  </worldbody>
  <include file="../props/table.xml"/>
</mujoco>
