header: {seq: 0, stamp: {secs: 0, nsecs: 0}, frame_id: ''}
joint_names: [lwr_a1_joint, lwr_a2_joint, lwr_e1_joint, lwr_a3_joint, lwr_a4_joint, lwr_a5_joint, lwr_a6_joint]
points:
- positions: [0, 0.5, 0, -1.0, 0, 0.6, 0]
  velocities: [0, 0, 0, 0, 0, 0, 0]
  time_from_start: {secs: 1, nsecs: 0}
