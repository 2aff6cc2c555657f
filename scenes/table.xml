<!--
  The sorting cell without objects: table, the three placement bins of paper
  Table 2, lights and the overhead camera. Scenes include it after the arm.
  Metres; world = robot base frame B, table top z = 0.
-->
<mujoco model="sorting_cell">
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality offsamples="0" shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <map znear="0.01" zfar="5"/>
  </visual>

  <asset>
    <material name="table" rgba="0.55 0.55 0.55 1" specular="0.05"/>
    <material name="bin" rgba="0.93 0.93 0.9 1" specular="0.05"/>
    <material name="red" rgba="0.80 0.08 0.08 1" specular="0.1"/>
    <material name="green" rgba="0.10 0.60 0.18 1" specular="0.1"/>
    <material name="blue" rgba="0.08 0.20 0.80 1" specular="0.1"/>
  </asset>

  <default>
    <default class="cell">
      <geom condim="3" friction="0.8 0.005 0.0001"/>
      <default class="bin_wall">
        <geom type="box" material="bin" size="0.048 0.003 0.02"/>
      </default>
      <!-- 2 cm diameter, 1 cm tall cylinder, about 4 g (PLA). condim 6: a cylinder knocked
           onto its side rolls to a stop (rolling friction 0.5 mm) instead of rolling for ever. -->
      <default class="object">
        <geom type="cylinder" size="0.01 0.005" mass="0.004" condim="6" friction="1 0.005 0.0005"
              solref="0.004 1" priority="1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="0 0.45 1.2" dir="0 0 -1" diffuse="0.5 0.5 0.5" specular="0 0 0"
           castshadow="false"/>
    <!-- A plane, not a box: MuJoCo 2.2.2 gives a cylinder on a plane several contact points
         (on a box, one, through its general convex collider), so objects stand still. -->
    <geom name="table" class="cell" type="plane" pos="0 0.3 0" size="0.6 0.5 0.05" material="table"/>
    <!-- Overhead camera (Logitech C310, 640x480): 52 cm above the table, centred on
         (-0.5, 44) cm, looking straight down; image right = +x, image up = +y. -->
    <camera name="overhead" pos="-0.005 0.44 0.52" xyaxes="1 0 0 0 1 0" fovy="32.2"/>
    <!-- A view of the whole cell from beyond the table, on the right, for videos (mearm sort --video). -->
    <camera name="perspective" pos="0.25 0.85 0.45" xyaxes="-0.878 0.479 0 -0.244 -0.447 0.863" fovy="65"/>
    <!-- Placement bins, centred on the Table 2 positions (x, y) = (-20, 35 | 45 | 55) cm:
         9 cm inside (the 10 cm spacing allows), walls 4 cm tall: an object dropped from the
         place height onto the ones already there tumbles but stays in. -->
    <body name="bin_red" pos="-0.20 0.35 0" childclass="cell">
      <geom class="bin_wall" pos="0 0.045 0.02"/>
      <geom class="bin_wall" pos="0 -0.045 0.02"/>
      <geom class="bin_wall" pos="0.045 0 0.02" euler="0 0 1.5707963"/>
      <geom class="bin_wall" pos="-0.045 0 0.02" euler="0 0 1.5707963"/>
    </body>
    <body name="bin_green" pos="-0.20 0.45 0" childclass="cell">
      <geom class="bin_wall" pos="0 0.045 0.02"/>
      <geom class="bin_wall" pos="0 -0.045 0.02"/>
      <geom class="bin_wall" pos="0.045 0 0.02" euler="0 0 1.5707963"/>
      <geom class="bin_wall" pos="-0.045 0 0.02" euler="0 0 1.5707963"/>
    </body>
    <body name="bin_blue" pos="-0.20 0.55 0" childclass="cell">
      <geom class="bin_wall" pos="0 0.045 0.02"/>
      <geom class="bin_wall" pos="0 -0.045 0.02"/>
      <geom class="bin_wall" pos="0.045 0 0.02" euler="0 0 1.5707963"/>
      <geom class="bin_wall" pos="-0.045 0 0.02" euler="0 0 1.5707963"/>
    </body>
  </worldbody>
  <!-- The pads' edges on the table: the bare plate (acrylic on a table, friction 0.4), not
       the pads' rubber faces (1.5, which their priority would give every pad contact); the
       fingers' own contacts with the world body (the table) are excluded so that only these
       count. Without them a pad pressed on the table near the base jammed the gripper arm
       (models/README.md: the gripper's rework). -->
  <contact>
    <exclude body1="finger_left" body2="world"/>
    <exclude body1="finger_right" body2="world"/>
    <pair geom1="pad_left" geom2="table" condim="3" friction="0.4 0.4 0.005 0.0001 0.0001"/>
    <pair geom1="pad_right" geom2="table" condim="3" friction="0.4 0.4 0.005 0.0001 0.0001"/>
    <pair geom1="tip_left" geom2="table" condim="3" friction="0.4 0.4 0.005 0.0001 0.0001"/>
    <pair geom1="tip_right" geom2="table" condim="3" friction="0.4 0.4 0.005 0.0001 0.0001"/>
  </contact>
</mujoco>
