# Error model of the twin (src/sim/error_model.h), per profile. Every field
# is required. Units in the names. Servo order: base (theta1), shoulder
# (theta2), elbow (theta3), gripper_pitch (servo 4), gripper (servo 5).
# Each source sits at one level (models/mearm/ERRORS.md says why):
# - the arm: `arm` is the profile's own arm (its horns' offsets after
#   trimming, its links against the DH table, its camera calibration against
#   the true camera), fixed for every trial run on it. The `*_std` fields
#   beside it (joint_offset_std_deg, link_length_std_cm, camera) are how arms
#   built alike differ: `mearm montecarlo --arms K` draws K arms around `arm`.
# - the trial: lux (uniform), colour (normal, each object), drawn from the
#   trial's seed.
# - the route: the servo profile (resolution, deadband, backlash, met as each
#   approach leaves them), pixel noise (every pixel of every frame) and the
#   camera mount's sway (camera_shake_std_deg: each frame the true camera
#   turns by N(0, sigma) about its own x and y axes; the calibration stays).
# How `paper` was calibrated against the paper's hardware: models/mearm/ERRORS.md.
profiles:
  # The ideal twin: continuous servo commands, the DH table and camera exact.
  nominal:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0],
          camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: nominal
    joint_offset_std_deg: [0, 0, 0, 0, 0]
    link_length_std_cm: 0
    camera: {position_std_cm: 0, rotation_std_deg: 0, focal_std_pct: 0, principal_point_std_px: 0}
    pixel_noise_std: 0
    camera_shake_std_deg: [0, 0]
    lux: [750, 750]
    color: {hue_std_deg: 0, saturation_std: 0, value_std: 0}
  # The paper's hardware (RDS3135 + MG996R servos on an Uno, a Logitech C310,
  # a laser-cut arm), one arm: trimmed (its own offsets zero), its errors'
  # spread from route to route in its servos (servos.yaml `paper`) and, for
  # picks, in its camera mount's sway (fitted with the servos' bands); the
  # uncertainty beside for other arms built alike. ERRORS.md: each value's source.
  paper:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0],
          camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: paper
    joint_offset_std_deg: [0.3, 0.55, 0.55, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.25, rotation_std_deg: 0.25, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0.6]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
  # Each size from its source alone, no campaign consulted (README "Twin vs
  # paper": what the twin gives when nothing is set to match): the `sourced`
  # servo profile (writePosition's 0.1 deg, 3 us deadband; backlash assumed);
  # horns trimmed by eye to about half a degree; laser-cut links; a camera
  # fixed by hand and calibrated on a printed grid to about 2 mm and 0.2 deg;
  # a chessboard calibration's usual residuals; C310 noise; the paper's lux.
  sourced:
    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0],
          camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}
    servo_profile: sourced
    joint_offset_std_deg: [0.5, 0.5, 0.5, 1.0, 1.0]
    link_length_std_cm: 0.05
    camera: {position_std_cm: 0.2, rotation_std_deg: 0.2, focal_std_pct: 0.3, principal_point_std_px: 1}
    pixel_noise_std: 3
    camera_shake_std_deg: [0, 0]
    lux: [500, 1000]
    color: {hue_std_deg: 4, saturation_std: 0.05, value_std: 0.05}
