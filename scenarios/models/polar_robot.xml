<!-- The polar robot of the paper's Example 2 (docs/paper-spec.md §4) as a MuJoCo model, for
     plant.type: mujoco (scenarios/mujoco_polar_robot.yaml). An arm turns about the vertical
     axis (joint theta) on the horizontal plane; a carriage slides along it (joint r, its
     distance from the axis) and carries the load at the offset l = 0.6 m further out:
       (mB + mL) r'' - S(r) theta'^2 = F,   J(r) theta'' + 2 S(r) r' theta' = M,
       S(r) = mB r + mL (r + l),   J(r) = I3 + mB r^2 + mL (r + l)^2,
     with mB = 39.28 kg, mL = 10 kg, I3 = 1.93 kg m^2 (the built-in polar_robot's defaults).
     The carriage and the load are point masses: MuJoCo needs every body's inertia > 0, so each
     gets 1e-6 kg m^2, taken off the arm's, and J(r) stays I3 + mB r^2 + mL (r + l)^2. The arm's
     own mass sits on the axis and moves no joint. No gravity (the plane is horizontal; along
     the vertical axis it would do no work anyway), no contacts; RK4, whose 1 ms steps divide
     the scenario's T = 0.1 s. -->
<mujoco model="polar_robot">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 0">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="arm">
      <joint name="theta" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1.929998"/>
      <body name="carriage">
        <joint name="r" type="slide" axis="1 0 0"/>
        <inertial pos="0 0 0" mass="39.28" diaginertia="1e-6 1e-6 1e-6"/>
        <body name="load" pos="0.6 0 0">
          <inertial pos="0 0 0" mass="10" diaginertia="1e-6 1e-6 1e-6"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
