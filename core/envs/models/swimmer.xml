<!-- apprentice Swimmer: three 1 m capsule links (radius 0.1) in a viscous fluid (viscosity 0.1,
     density 4000), no contacts. RK4, 10 ms; the task steps it 4 times per action. -->
<mujoco model="apprentice-swimmer">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" density="4000" viscosity="0.1" collision="predefined"/>
  <default>
    <joint armature="0.1"/>
    <geom contype="1" conaffinity="1" condim="1" density="1000" rgba="0.75 0.55 0.35 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="40 40 0.1" pos="0 0 -0.1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0">
      <joint name="slider1" type="slide" axis="1 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1"/>
      <geom name="front" type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1"/>
      <body name="mid" pos="0.5 0 0">
        <joint name="motor1_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
        <geom name="mid" type="capsule" fromto="0 0 0 -1 0 0" size="0.1"/>
        <body name="back" pos="-1 0 0">
          <joint name="motor2_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
          <geom name="back" type="capsule" fromto="0 0 0 -1 0 0" size="0.1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="motor1" joint="motor1_rot" gear="150"/>
    <motor name="motor2" joint="motor2_rot" gear="150"/>
  </actuator>
</mujoco>
