<!--
  paper12: the 12 objects of paper Table 5 (M red, H green, B blue) on the
  sorting cell. Load in MuJoCo's viewer: mujoco-simulate scenes/paper12.xml
  The same layout as JSON: scenes/paper12.json.
-->
<mujoco model="paper12">
  <include file="../models/mearm/mearm.xml"/>
  <include file="table.xml"/>
  <worldbody>
    <body name="obj00_red" pos="-0.1099 0.4970 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="red"/>
    </body>
    <body name="obj01_red" pos="-0.0075 0.5372 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="red"/>
    </body>
    <body name="obj02_red" pos="-0.0040 0.4201 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="red"/>
    </body>
    <body name="obj03_red" pos="0.0808 0.4671 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="red"/>
    </body>
    <body name="obj04_green" pos="-0.0831 0.5381 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="green"/>
    </body>
    <body name="obj05_green" pos="-0.0457 0.4758 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="green"/>
    </body>
    <body name="obj06_green" pos="0.0515 0.5338 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="green"/>
    </body>
    <body name="obj07_green" pos="0.1174 0.4288 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="green"/>
    </body>
    <body name="obj08_blue" pos="-0.1008 0.4403 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="blue"/>
    </body>
    <body name="obj09_blue" pos="0.0203 0.4857 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="blue"/>
    </body>
    <body name="obj10_blue" pos="0.0693 0.4111 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="blue"/>
    </body>
    <body name="obj11_blue" pos="0.1215 0.5186 0.005" childclass="cell">
      <joint type="free"/>
      <geom class="object" material="blue"/>
    </body>
  </worldbody>
</mujoco>
