<mujoco model="pouring">
  <!-- The pouring task: the lab (options, lights, cameras, table) and the RV-2A at the origin.
       sim/world/scene.py attaches the props at their poses (the environment state), the held tool to
       the flange site with its grasp offset (sim/robot/grasps.py) and the granules. -->
  <include file="lab.xml"/>
  <include file="../rv2a/rv2a.xml"/>
</mujoco>
