<!-- Mitsubishi RV-2A, built from its Denavit-Hartenberg table (dissertation Table 4.3, with the
     lengths of a public RV-2A controller program). How each body pose follows from the table, and
     which numbers are assumptions, is written down in README.md beside this file. -->
<mujoco model="rv2a">
  <compiler angle="radian" autolimits="true"/>

  <option integrator="implicitfast" timestep="0.0017730496453900709"/>

  <default>
    <default class="rv2a">
      <joint type="hinge" axis="0 0 1" damping="0.5" frictionloss="0"/>
      <site group="4" rgba="1 0.3 0.3 1" size="0.006"/>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" density="0" material="rv2a_white"/>
      </default>
      <default class="collision">
        <!-- contype 2 / conaffinity 1: links touch the world (table, props) but not each other. -->
        <geom type="capsule" contype="2" conaffinity="1" group="3" density="0" rgba="0.4 0.6 0.9 0.3"/>
      </default>
      <default class="axis_large">
        <joint armature="0.2"/>
      </default>
      <default class="axis_middle">
        <joint armature="0.1"/>
      </default>
      <default class="axis_small">
        <joint armature="0.02" damping="0.05"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="rv2a_white" rgba="0.92 0.92 0.9 1"/>
    <material name="rv2a_grey" rgba="0.35 0.36 0.38 1"/>
    <material name="rv2a_black" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <worldbody>
    <!-- DH frame 0: at the base, on the table (z = 0), z up, x forward. -->
    <body name="base_link" childclass="rv2a">
      <inertial pos="0 0 0.06" mass="12" diaginertia="0.04 0.04 0.05"/>
      <geom class="visual" type="cylinder" fromto="0 0 0 0 0 0.12" size="0.09" material="rv2a_grey"/>

      <!-- link1 = DH frame 0 turned by joint 1 (theta1 = q1). -->
      <body name="link1" gravcomp="1">
        <inertial pos="0.03 0 0.25" mass="6" diaginertia="0.06 0.06 0.03"/>
        <joint name="joint1" class="axis_large" range="-2.792526803190927 2.792526803190927"/>
        <geom class="visual" type="cylinder" fromto="0 0 0.12 0 0 0.30" size="0.075"/>
        <geom class="visual" type="box" pos="0.05 0 0.33" size="0.065 0.06 0.05"/>
        <geom class="collision" type="cylinder" fromto="0 0 0.13 0 0 0.30" size="0.075"/>
        <geom class="collision" type="box" pos="0.05 0 0.33" size="0.065 0.06 0.05"/>

        <!-- link2 frame: Tz(d1) Tx(a1) Rx(alpha1 = -pi/2) Rz(offset2 = -pi/2); x along the upper arm. -->
        <body name="link2" pos="0.1 0 0.35" quat="0.5 -0.5 -0.5 -0.5" gravcomp="1">
          <inertial pos="0.125 0 0" mass="4" diaginertia="0.004 0.025 0.025"/>
          <joint name="joint2" class="axis_large" range="-0.7853981633974483 2.356194490192345"/>
          <geom class="visual" type="cylinder" fromto="0 0 -0.07 0 0 0.07" size="0.06" material="rv2a_grey"/>
          <geom class="visual" fromto="0 0 0 0.25 0 0" size="0.05"/>
          <geom class="collision" fromto="0 0 0 0.25 0 0" size="0.05"/>

          <!-- link3 frame: Tx(a2) Rz(offset3 = -pi/2); x along the elbow offset a3. -->
          <body name="link3" pos="0.25 0 0" quat="0.7071067811865476 0 0 -0.7071067811865476" gravcomp="1">
            <inertial pos="0.1 0.05 0" mass="2.5" diaginertia="0.008 0.008 0.006"/>
            <joint name="joint3" class="axis_middle" range="0.8726646259971648 2.9670597283903604"/>
            <geom class="visual" type="cylinder" fromto="0 0 -0.06 0 0 0.06" size="0.05" material="rv2a_grey"/>
            <geom class="visual" fromto="0 0 0 0.13 0 0" size="0.045"/>
            <geom class="visual" fromto="0.13 0 0 0.13 0.11 0" size="0.042"/>
            <geom class="collision" fromto="0 0 0 0.13 0 0" size="0.045"/>
            <geom class="collision" fromto="0.13 0 0 0.13 0.11 0" size="0.042"/>

            <!-- link4 frame: Tx(a3) Rx(alpha3 = -pi/2); z along the forearm (joint 4 axis). -->
            <body name="link4" pos="0.13 0 0" quat="0.7071067811865476 -0.7071067811865476 0 0" gravcomp="1">
              <inertial pos="0 0 0.17" mass="1.5" diaginertia="0.004 0.004 0.001"/>
              <joint name="joint4" class="axis_small" range="-2.792526803190927 2.792526803190927"/>
              <geom class="visual" fromto="0 0 0.12 0 0 0.2" size="0.036"/>
              <geom class="collision" fromto="0 0 0.12 0 0 0.2" size="0.036"/>

              <!-- link5 frame: Tz(d4) Rx(alpha4 = +pi/2); origin at the wrist centre. -->
              <body name="link5" pos="0 0 0.25" quat="0.7071067811865476 0.7071067811865476 0 0" gravcomp="1">
                <inertial pos="0 0 0" mass="0.8" diaginertia="0.0006 0.0006 0.0005"/>
                <joint name="joint5" class="axis_small" range="-2.0943951023931953 2.0943951023931953"/>
                <geom class="visual" type="cylinder" fromto="0 0 -0.035 0 0 0.035" size="0.034" material="rv2a_grey"/>
                <geom class="collision" type="cylinder" fromto="0 0 -0.035 0 0 0.035" size="0.034"/>

                <!-- link6 frame: Rx(alpha5 = -pi/2); z out of the flange (joint 6 axis). -->
                <body name="link6" quat="0.7071067811865476 -0.7071067811865476 0 0" gravcomp="1">
                  <inertial pos="0 0 0.055" mass="0.2" diaginertia="0.0001 0.0001 0.00008"/>
                  <joint name="joint6" class="axis_small" range="-3.490658503988659 3.490658503988659"/>
                  <geom class="visual" type="cylinder" fromto="0 0 0.035 0 0 0.068" size="0.025" material="rv2a_black"/>
                  <geom class="visual" type="cylinder" fromto="0 0 0.068 0 0 0.07" size="0.03" material="rv2a_black"/>
                  <geom class="collision" type="cylinder" fromto="0 0 0.035 0 0 0.07" size="0.028"/>
                  <!-- DH frame 6: Tz(d6 = 0.07 m, assumption) from the wrist centre. -->
                  <site name="flange" pos="0 0 0.07"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Position servo plus a velocity term per joint: force = kp (q_ref - q) + kv (qd_ref - qd).
       kp and kv are assumptions sized for ~100 rad/s bandwidth at the estimated joint inertia
       (README.md); the velocity ctrlrange is the maximum joint speed of Table 4.2. -->
  <actuator>
    <position name="joint1" joint="joint1" kp="10000" inheritrange="1"/>
    <position name="joint2" joint="joint2" kp="10000" inheritrange="1"/>
    <position name="joint3" joint="joint3" kp="4000" inheritrange="1"/>
    <position name="joint4" joint="joint4" kp="500" inheritrange="1"/>
    <position name="joint5" joint="joint5" kp="400" inheritrange="1"/>
    <position name="joint6" joint="joint6" kp="250" inheritrange="1"/>
    <velocity name="joint1_velocity" joint="joint1" kv="200" ctrlrange="-2.6179938779914944 2.6179938779914944"/>
    <velocity name="joint2_velocity" joint="joint2" kv="200" ctrlrange="-2.6179938779914944 2.6179938779914944"/>
    <velocity name="joint3_velocity" joint="joint3" kv="80" ctrlrange="-3.141592653589793 3.141592653589793"/>
    <velocity name="joint4_velocity" joint="joint4" kv="10" ctrlrange="-4.1887902047863905 4.1887902047863905"/>
    <velocity name="joint5_velocity" joint="joint5" kv="8" ctrlrange="-3.141592653589793 3.141592653589793"/>
    <velocity name="joint6_velocity" joint="joint6" kv="5" ctrlrange="-5.759586531581287 5.759586531581287"/>
  </actuator>

  <keyframe>
    <!-- Mitsubishi's safe pose: J3 = 90 deg (forearm level), J5 = 90 deg (flange pointing down). -->
    <key name="home" qpos="0 0 1.5707963267948966 0 1.5707963267948966 0"
         ctrl="0 0 1.5707963267948966 0 1.5707963267948966 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
