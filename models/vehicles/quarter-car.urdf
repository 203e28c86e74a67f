<?xml version="1.0"?>
<!-- A quarter car: a sprung mass (one corner of the body) and an unsprung mass (wheel, hub, brake, half the
     suspension links), two free bodies with no joints; the suspension and the tyre are couplings in
     postures/vehicles/quarter-car.yaml. Masses: a generic passenger-car corner, ours (ASSUMED; issue 11).
     The inertias are placeholders: both bodies translate only (their pitch is held).
     The <visual> elements are a drawing for the recordings only (no mass, no contact): the corner of the
     body as a translucent block above the wheel (its frame 0.6 m above the road), and the wheel of radius
     0.3 m (the tyre coupling's contact point) at the right side (y = −0.35 m), a disc whose axis is y. -->
<robot name="quarter-car">
  <link name="body">
    <inertial><origin xyz="0 0 0"/><mass value="300"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.9 0.5 0.2"/></geometry>
      <material name="body"><color rgba="0.45 0.55 0.70 0.45"/></material></visual>
  </link>
  <link name="wheel">
    <inertial><origin xyz="0 0 0"/><mass value="40"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 -0.35 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry>
      <material name="tyre"><color rgba="0.12 0.12 0.12 1"/></material></visual>
    <visual><origin xyz="0 -0.46 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.02"/></geometry>
      <material name="hub"><color rgba="0.70 0.70 0.72 1"/></material></visual>
  </link>
</robot>
