<mujoco model="apprentice-clip-insertion">
  <!-- apprentice 7-DoF arm (clip insertion: a flat 40 x 6 mm clip into a 48 x 13 mm slot 60 mm deep, turned 30 degrees). Kinematics: shoulder yaw j1 (z) at 0.1 m, shoulder
       pitch j2 (y) at 0.35 m, upper-arm roll j3 (z), elbow pitch j4 (y) 0.3 m further, forearm
       roll j5 (z), wrist pitch j6 (y) 0.28 m further, flange roll j7 (z) 0.06 m further; the
       tool hangs 0.1 m from the flange and the site "tool_tip" is its end.
       Control: one position servo per joint (kp 300/300/150/150/60/60/30, ctrlrange = joint
       range); the task integrates its actions into the servo targets. The arm is gravity-
       compensated, modelled as zero gravity: every other body is fixed (the fixture is a mocap
       body, so each episode may move it). Semi-implicit Euler, 2 ms; 10 substeps per action. -->
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 0"/>
  <default>
    <joint limited="true" armature="0.05" damping="20"/>
    <!-- Arm and tool (contype 2) touch only the table and the fixture (conaffinity 2), never
         each other. -->
    <geom contype="2" conaffinity="0" condim="3" friction="0.5 0.005 0.0001" solref="0.01 1"
          solimp="0.95 0.99 0.001" density="800" rgba="0.85 0.85 0.88 1"/>
    <position ctrllimited="true" forcelimited="true"/>
    <default class="fixture">
      <geom contype="1" conaffinity="2" rgba="0.35 0.45 0.6 1"/>
    </default>
  </default>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="table" type="plane" size="1.5 1.5 0.05" contype="1" conaffinity="2" rgba="0.7 0.65 0.55 1"/>
    <geom name="base" type="cylinder" fromto="0 0 0 0 0 0.1" size="0.07" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0.1">
      <joint name="j1" type="hinge" axis="0 0 1" range="-2.9 2.9" damping="25"/>
      <geom name="link1" type="capsule" fromto="0 0 0.02 0 0 0.2" size="0.05"
           />
      <body name="link2" pos="0 0 0.25">
        <joint name="j2" type="hinge" axis="0 1 0" range="-1.9 1.9" damping="25"/>
        <geom name="link2" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.045"
             />
        <body name="link3" pos="0 0 0">
          <joint name="j3" type="hinge" axis="0 0 1" range="-2.9 2.9" damping="12"/>
          <geom name="link3" type="capsule" fromto="0 0 0.05 0 0 0.26" size="0.04"/>
          <body name="link4" pos="0 0 0.3">
            <joint name="j4" type="hinge" axis="0 1 0" range="-2.6 2.6" damping="12"/>
            <geom name="link4" type="capsule" fromto="0 -0.05 0 0 0.05 0" size="0.04"
                 />
            <body name="link5" pos="0 0 0">
              <joint name="j5" type="hinge" axis="0 0 1" range="-2.9 2.9" damping="4"/>
              <geom name="link5" type="capsule" fromto="0 0 0.05 0 0 0.24" size="0.035"/>
              <body name="link6" pos="0 0 0.28">
                <joint name="j6" type="hinge" axis="0 1 0" range="-2.2 2.2" damping="4"/>
                <geom name="link6" type="capsule" fromto="0 -0.04 0 0 0.04 0" size="0.035"
                     />
                <body name="link7" pos="0 0 0">
                  <joint name="j7" type="hinge" axis="0 0 1" range="-2.9 2.9" damping="2"/>
                  <geom name="flange" type="cylinder" fromto="0 0 0.03 0 0 0.06" size="0.03"
                       />
                  <body name="tool" pos="0 0 0.06">
                    <!-- A flat clip: 40 mm wide (tool x), 6 mm thick (tool y), 100 mm long. -->
                    <geom name="clip" type="box" pos="0 0 0.05" size="0.02 0.003 0.05"
                          rgba="0.2 0.5 0.8 1"/>
                    <site name="tool_tip" pos="0 0 0.1" size="0.004" rgba="1 0 0 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- The fixture: an opening of half-widths (0.024, 0.0065) from z = 0.04 to 0.1 above a solid
         block; "goal" is the tool_tip pose at full insertion (bottom centre, tool z down). -->
    <body name="fixture" mocap="true" pos="0.42 0.1 0" euler="0 0 0.5235987756">
      <geom class="fixture" name="fixture_base" type="box" pos="0 0 0.02" size="0.07 0.07 0.02"/>
      <geom class="fixture" name="wall_px" type="box" pos="0.044 0 0.07" size="0.02 0.0465 0.03"/>
      <geom class="fixture" name="wall_nx" type="box" pos="-0.044 0 0.07" size="0.02 0.0465 0.03"/>
      <geom class="fixture" name="wall_py" type="box" pos="0 0.0265 0.07" size="0.024 0.02 0.03"/>
      <geom class="fixture" name="wall_ny" type="box" pos="0 -0.0265 0.07" size="0.024 0.02 0.03"/>
      <site name="goal" pos="0 0 0.04" euler="0 3.14159265358979 0" size="0.004"
            rgba="0 1 0 1"/>
    </body>
  </worldbody>
  <actuator>
    <position name="j1" joint="j1" kp="300" ctrlrange="-2.9 2.9" forcerange="-150 150"/>
    <position name="j2" joint="j2" kp="300" ctrlrange="-1.9 1.9" forcerange="-150 150"/>
    <position name="j3" joint="j3" kp="150" ctrlrange="-2.9 2.9" forcerange="-80 80"/>
    <position name="j4" joint="j4" kp="150" ctrlrange="-2.6 2.6" forcerange="-80 80"/>
    <position name="j5" joint="j5" kp="60" ctrlrange="-2.9 2.9" forcerange="-30 30"/>
    <position name="j6" joint="j6" kp="60" ctrlrange="-2.2 2.2" forcerange="-30 30"/>
    <position name="j7" joint="j7" kp="30" ctrlrange="-2.9 2.9" forcerange="-15 15"/>
  </actuator>
  <keyframe>
    <!-- Tool pointing straight down, tip about 0.3 m above the table. -->
    <key name="home" qpos="0 0.5 0 1.6 0 1.0416 0"/>
  </keyframe>
</mujoco>
