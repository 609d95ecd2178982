<?xml version="1.0"?>
<!-- One free body with a non-diagonal inertia tensor: its principal axes are not the
     link axes, so the builder must rotate them into the Bullet link frame. -->
<robot name="skewed">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="1.0" ixy="0.3" ixz="-0.2" iyy="2.0" iyz="0.1" izz="3.0"/>
    </inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="tip">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6"/></inertial>
  </link>
  <joint name="spin" type="revolute">
    <parent link="body"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0.001" velocity="1"/>
  </joint>
</robot>
