<!-- the scene shared by the four Fetch tasks (fetch_spec.md sections 1.1, 1.3, 1.4, 2.1). fetch_model.cc
     fills the @...@ markers per task: the floor placement, the robot (fetch_robot.xml), the table and
     object bodies, and the finger actuators of PickAndPlace. -->
<mujoco model="@MODEL@">
  <compiler angle="radian" coordinate="local" inertiafromgeom="auto"/>
  <option timestep="0.002">
    <flag warmstart="enable"/>
  </option>
  <size njmax="500" nconmax="100"/>

  <!-- robot geoms have contype 2 / conaffinity 1: they touch the world but not each other -->
  <default>
    <default class="robot0:fetch">
      <geom conaffinity="1" contype="2" margin="0.001" rgba="0.6 0.6 0.6 1" solimp="0.99 0.99 0.01"
            solref="0.01 1" type="box"/>
      <joint armature="1" damping="50" frictionloss="0" stiffness="0"/>
      <default class="robot0:fetchGripper">
        <geom condim="4" friction="1 0.05 0.01" rgba="0.35 0.35 0.35 1" type="box"/>
        <joint armature="100" damping="1000" limited="true" solimplimit="0.99 0.999 0.01"
               solreflimit="0.01 1" type="slide"/>
      </default>
    </default>
  </default>

  <worldbody>
    <geom condim="3" name="floor0" pos="@FLOOR_POS@" rgba="0.2 0.3 0.4 1" size="@FLOOR_SIZE@"
          type="plane"/>
    <body name="floor0" pos="@FLOOR_POS@">
      <site name="target0" pos="0 0 0.5" rgba="1 0 0 1" size="0.02 0.02 0.02" type="sphere"/>
    </body>
    <!-- @ROBOT@ -->
    <!-- @TABLE@ -->
    <!-- @OBJECT@ -->
    <light ambient="0.2 0.2 0.2" castshadow="false" diffuse="0.8 0.8 0.8" dir="0 0 -1"
           directional="true" name="light0" pos="0 0 4" specular="0.3 0.3 0.3"/>
  </worldbody>

  <!-- the gripper follows the mocap; FetchEnv writes the identity relative pose at setup -->
  <equality>
    <weld body1="robot0:mocap" body2="robot0:gripper_link" solimp="0.9 0.95 0.001" solref="0.02 1"/>
  </equality>

  <contact>
    <exclude body1="robot0:r_gripper_finger_link" body2="robot0:l_gripper_finger_link"/>
    <exclude body1="robot0:torso_lift_link" body2="robot0:torso_fixed_link"/>
    <exclude body1="robot0:torso_lift_link" body2="robot0:shoulder_pan_link"/>
  </contact>
  <!-- @ACTUATORS@ -->
</mujoco>
