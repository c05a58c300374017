<!-- A six-joint arm of the UR5e's class in 3D with gravity, for plant.type: mujoco
     (scenarios/mujoco_ur5e_class_arm.yaml). Not Universal Robots' model: its kinematics and
     masses only, with capsules for the links.
     Kinematics: the UR5e's published standard DH parameters (Universal Robots, "DH parameters
     for calculations of kinematics and dynamics"): d1 0.1625, a2 -0.425, a3 -0.3922,
     d4 0.1333, d5 0.0997, d6 0.0996 m, alpha1 = alpha4 = pi/2, alpha5 = -pi/2. Each joint is a
     hinge about its body's z; body i+1 sits at Tz(d_i) Tx(a_i) Rx(alpha_i) in body i
     (pos = "a_i 0 d_i", quat = "cos(alpha_i/2) sin(alpha_i/2) 0 0").
     Masses: the same source's link masses, 3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg, each on a
     capsule from its joint to the next one (MuJoCo computes the inertias from the capsules;
     the radii, 0.06 down to 0.03 m, are this model's choice, not published figures).
     Base upright, gravity -z; RK4 at 1 ms; no contacts. -->
<mujoco model="ur5e_class_arm">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="shoulder_link">
      <joint name="shoulder_pan" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0 0 0.1625" size="0.06" mass="3.761"/>
      <body name="upper_arm_link" pos="0 0 0.1625" quat="0.7071067811865476 0.7071067811865476 0 0">
        <joint name="shoulder_lift" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 -0.425 0 0" size="0.05" mass="8.058"/>
        <body name="forearm_link" pos="-0.425 0 0">
          <joint name="elbow" type="hinge" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 0 -0.3922 0 0" size="0.04" mass="2.846"/>
          <body name="wrist_1_link" pos="-0.3922 0 0">
            <joint name="wrist_1" type="hinge" axis="0 0 1"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.1333" size="0.035" mass="1.37"/>
            <body name="wrist_2_link" pos="0 0 0.1333" quat="0.7071067811865476 0.7071067811865476 0 0">
              <joint name="wrist_2" type="hinge" axis="0 0 1"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.0997" size="0.035" mass="1.3"/>
              <body name="wrist_3_link" pos="0 0 0.0997" quat="0.7071067811865476 -0.7071067811865476 0 0">
                <joint name="wrist_3" type="hinge" axis="0 0 1"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.0996" size="0.03" mass="0.365"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
