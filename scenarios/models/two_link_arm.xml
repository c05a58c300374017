<!-- A two-link arm on the horizontal plane, the paper's setting (gravity along the vertical
     joint axes does no work), for plant.type: mujoco (scenarios/mujoco_two_link_arm.yaml).
     Shoulder and elbow are hinges about z; each link is a capsule of uniform density along x:
     upper arm 0.5 m, 2 kg; forearm 0.4 m, 1 kg (MuJoCo computes their inertias from the
     geometry). RK4 at 1 ms; no contacts. -->
<mujoco model="two_link_arm">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="upper_arm">
      <joint name="shoulder" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.04" mass="2"/>
      <body name="forearm" pos="0.5 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.03" mass="1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
