# Error model of the twin (src/sim/error_model.h), per profile. Every field
# is required; standard deviations are of normal draws, made once per trial
# from the trial's own seed (pixel noise: every pixel of every frame).
# Units in the names. Servo order: base (theta1), shoulder (theta2),
# elbow (theta3), gripper_pitch (servo 4), gripper (servo 5).
# How `paper` was calibrated against the paper's hardware: models/mearm/ERRORS.md.
profiles:
  # The ideal twin: continuous servo commands, the DH table and camera exact.
  nominal:
    servo_profile: nominal
    joint_offset_std_deg: [0, 0, 0, 0, 0]
    link_length_std_cm: 0
    camera: {position_std_cm: 0, rotation_std_deg: 0, focal_std_pct: 0, principal_point_std_px: 0}
    pixel_noise_std: 0
    camera_shake_std_deg: [0, 0]
    lux: [750, 750]
    color: {hue_std_deg: 0, saturation_std: 0, value_std: 0}
  # The paper's hardware (RDS3135 + MG996R servos on an Uno, a Logitech C310,
  # a laser-cut arm): see ERRORS.md for each value's source.
  paper:
    servo_profile: paper
    joint_offset_std_deg: [0.3, 0.55, 0.55, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.25, rotation_std_deg: 0.25, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
  # Each size from its source alone, no campaign consulted (README "Twin vs
  # paper": what the twin gives when nothing is set to match): the paper's
  # servo profile (writePosition's 0.1 deg, 3 us deadband; backlash assumed);
  # horns trimmed by eye to about half a degree; laser-cut links; a camera
  # fixed by hand and calibrated on a printed grid to about 2 mm and 0.2 deg;
  # a chessboard calibration's usual residuals; C310 noise; the paper's lux.
  sourced:
    servo_profile: paper
    joint_offset_std_deg: [0.5, 0.5, 0.5, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.2, rotation_std_deg: 0.2, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
