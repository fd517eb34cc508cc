# MoveIt joint_limits.yaml for the paper's 6-DOF case (Table 1): rad/s, rad/s^2, rad/s^3.
#   beztraj plan examples/paper_6dof_start_goal.toml --joint-limits examples/joint_limits.yaml
default_velocity_scaling_factor: 1.0
default_acceleration_scaling_factor: 1.0
joint_limits:
  joint1:
    has_velocity_limits: true
    max_velocity: 8
    has_acceleration_limits: true
    max_acceleration: 10
    has_jerk_limits: true
    max_jerk: 30
  joint2:
    has_velocity_limits: true
    max_velocity: 10
    has_acceleration_limits: true
    max_acceleration: 12
    has_jerk_limits: true
    max_jerk: 40
  joint3:
    has_velocity_limits: true
    max_velocity: 10
    has_acceleration_limits: true
    max_acceleration: 12
    has_jerk_limits: true
    max_jerk: 40
  joint4:
    has_velocity_limits: true
    max_velocity: 5
    has_acceleration_limits: true
    max_acceleration: 8
    has_jerk_limits: true
    max_jerk: 20
  joint5:
    has_velocity_limits: true
    max_velocity: 5
    has_acceleration_limits: true
    max_acceleration: 8
    has_jerk_limits: true
    max_jerk: 20
  joint6:
    has_velocity_limits: true
    max_velocity: 5
    has_acceleration_limits: true
    max_acceleration: 8
    has_jerk_limits: true
    max_jerk: 20
