<?xml version="1.0"?>
<!-- A minimal 6-joint arm whose velocity limits are the paper's Table 1 (rad/s).
     URDF has no acceleration or jerk limits: take them from the problem file or
     from examples/joint_limits.yaml (option joint-limits of beztraj plan). -->
<robot name="paper_6dof">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="tool0"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="8"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="10"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="10"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="28" velocity="5"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="28" velocity="5"/>
  </joint>
  <joint name="joint6" type="continuous">
    <parent link="link5"/><child link="link6"/><axis xyz="1 0 0"/>
    <limit effort="28" velocity="5"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <parent link="link6"/><child link="tool0"/>
  </joint>
</robot>
