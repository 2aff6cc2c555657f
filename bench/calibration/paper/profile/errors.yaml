profiles:
  nominal:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0], camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: nominal
    joint_offset_std_deg: [0, 0, 0, 0, 0]
    link_length_std_cm: 0
    camera: {position_std_cm: 0, rotation_std_deg: 0, focal_std_pct: 0, principal_point_std_px: 0}
    pixel_noise_std: 0
    camera_shake_std_deg: [0, 0]
    lux: [750, 750]
    color: {hue_std_deg: 0, saturation_std: 0, value_std: 0}
  paper:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0], camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: paper
    joint_offset_std_deg: [0.3, 0.55, 0.55, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.25, rotation_std_deg: 0.25, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0.6]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
  sourced:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0], camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: sourced
    joint_offset_std_deg: [0.5, 0.5, 0.5, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.2, rotation_std_deg: 0.2, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
