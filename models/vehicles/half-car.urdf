<?xml version="1.0"?>
<!-- A half car (bicycle model, one side of a passenger car): the sprung body in bounce and pitch, and a
     front and a rear unsprung mass in bounce; suspensions and tyres are couplings in
     postures/vehicles/half-car.yaml. Every value ASSUMED (issue 11), chosen consistent with the quarter car:
     sprung mass 600 kg = two 300 kg corners; pitch inertia 850 kg·m² (a pitch radius of gyration of 1.19 m,
     dynamic index iyy/(m·a·b) = 0.84 with a = 1.2 m, b = 1.4 m: the order of a passenger car's 0.8–1.2);
     unsprung 40 kg per axle.
     The <visual> elements are a drawing for the recordings only (no mass, no contact), in each link's frame
     (the body's at its centre of mass, 0.6 m above the road; the wheels' at their hubs, 0.3 m up): a floor
     pan whose top is the occupant's floor (0.42 m below the seat pan mounted at the centre of mass height), a
     firewall and bonnet ahead of the front axle, a boot behind the rear one, translucent so an occupant is
     seen through them; wheels of radius 0.3 m (the tyre couplings' contact points) drawn at the right side
     (y = −0.35 m), as discs whose axis is y (roll π/2). -->
<robot name="half-car">
  <link name="body">
    <inertial><origin xyz="0 0 0"/><mass value="600"/><inertia ixx="1" iyy="850" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="-0.1 0 -0.44"/><geometry><box size="4.0 0.5 0.04"/></geometry>
      <material name="floor_pan"><color rgba="0.35 0.37 0.40 1"/></material></visual>
    <visual><origin xyz="1.0 0 -0.15"/><geometry><box size="0.06 0.5 0.6"/></geometry>
      <material name="firewall"><color rgba="0.45 0.55 0.70 0.45"/></material></visual>
    <visual><origin xyz="1.55 0 -0.1"/><geometry><box size="1.1 0.5 0.3"/></geometry>
      <material name="bonnet"><color rgba="0.45 0.55 0.70 0.35"/></material></visual>
    <visual><origin xyz="-1.75 0 -0.1"/><geometry><box size="0.8 0.5 0.3"/></geometry>
      <material name="boot"><color rgba="0.45 0.55 0.70 0.35"/></material></visual>
  </link>
  <link name="front_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="40"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 -0.35 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry>
      <material name="tyre"><color rgba="0.12 0.12 0.12 1"/></material></visual>
    <visual><origin xyz="0 -0.46 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.02"/></geometry>
      <material name="hub"><color rgba="0.70 0.70 0.72 1"/></material></visual>
  </link>
  <link name="rear_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="40"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 -0.35 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.3" length="0.2"/></geometry>
      <material name="tyre"><color rgba="0.12 0.12 0.12 1"/></material></visual>
    <visual><origin xyz="0 -0.46 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.02"/></geometry>
      <material name="hub"><color rgba="0.70 0.70 0.72 1"/></material></visual>
  </link>
</robot>
