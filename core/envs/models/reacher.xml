<!-- apprentice Reacher: a two-link planar arm (links 0.1 m and 0.11 m to the fingertip) in a
     0.6 m arena, and a target moved by two slide joints (range ±0.27). Motors gear 200, ctrl in
     [-1, 1]. RK4, 10 ms; the task steps it twice per action. -->
<mujoco model="apprentice-reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 -9.81"/>
  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom contype="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="ground" type="plane" size="1 1 10" contype="0" conaffinity="0"
          rgba="0.9 0.9 0.9 1"/>
    <geom name="wall_s" type="capsule" fromto="-0.3 -0.3 0.01 0.3 -0.3 0.01" size="0.02"
          conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    <geom name="wall_e" type="capsule" fromto="0.3 -0.3 0.01 0.3 0.3 0.01" size="0.02"
          conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    <geom name="wall_n" type="capsule" fromto="-0.3 0.3 0.01 0.3 0.3 0.01" size="0.02"
          conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    <geom name="wall_w" type="capsule" fromto="-0.3 -0.3 0.01 -0.3 0.3 0.01" size="0.02"
          conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" contype="0"
          conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    <body name="body0" pos="0 0 0.01">
      <joint name="joint0" type="hinge" axis="0 0 1" limited="false"/>
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" range="-3 3"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0 0.4 0.6 1"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" size="0.01" contype="0" rgba="0 0.8 0.6 1"/>
        </body>
      </body>
    </body>
    <body name="target" pos="0.1 -0.1 0.01">
      <!-- ref = the body offset, so qpos of target_x/target_y is the target's world x/y. -->
      <joint name="target_x" type="slide" axis="1 0 0" range="-0.27 0.27" ref="0.1" armature="0"
             damping="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" range="-0.27 0.27" ref="-0.1" armature="0"
             damping="0"/>
      <geom name="target" type="sphere" size="0.009" contype="0" conaffinity="0"
            rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint0" joint="joint0" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="joint1" joint="joint1" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
