# Servo model of the `sim` backend (src/sim/servo_model.h), per profile.
# Units: degrees and seconds. Servo order: base (theta1), shoulder (theta2),
# elbow (theta3), gripper_pitch (servo 4), gripper (servo 5).
# Travel: the joint limits of arm.yaml; the gripper pitch and gripper travel
# of models/mearm/mearm.xml. Torque limits are in the MJCF (forcerange).
# A horn stops once within half its deadband of the target, and further
# short by |N(0, stop_std_deg)| drawn each time it starts to move (where a
# loaded servo stops varies from one motion to the next: gear friction, the
# motor's coast), from the trial's seed (stream 10 of its error seed).
profiles:
  # No errors: continuous commands, no deadband, no backlash.
  nominal:
    base:          {min_deg: 20,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    shoulder:      {min_deg: 30,  max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    elbow:         {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40,  max_speed_deg_s: 353, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    gripper:       {min_deg: 0,   max_deg: 90,  max_speed_deg_s: 353, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
  # An Uno with Arduino's Servo library: Servo.write sends whole degrees
  # (about 10 us per degree); hobby-servo deadband is typically 3-5 us (0.4 deg);
  # gear backlash about 0.5 deg (an assumption until measured). Speeds: MG996R
  # 0.17 s per 60 deg (353 deg/s); no RDS3135 datasheet was found: 0.15 s per
  # 60 deg (400 deg/s) is an assumption to replace with a measurement.
  arduino:
    base:          {min_deg: 20,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    shoulder:      {min_deg: 30,  max_deg: 150, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    elbow:         {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40,  max_speed_deg_s: 353, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper:       {min_deg: 0,   max_deg: 90,  max_speed_deg_s: 353, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
  # The paper's arm as fitted (issue 17; models/mearm/ERRORS.md): MATLAB's
  # Arduino support package sets servos with writePosition(s, 0..1), sent as
  # microseconds: about 0.1 deg steps (not Servo.write's whole degrees). The
  # deadband here is where a servo holding the arm really stops: the
  # datasheet's 3 us (0.3 deg) is at no load, and a servo carrying the arm's
  # weight through the linkage stops once its proportional torque no longer
  # beats gear friction and load, a band of degrees for the shoulder. Those
  # bands, the play and how far into its band each stops from one motion to
  # the next are the route-level sources that spread the paper's arm's
  # errors (one arm: its horns and camera are fixed), the bands and the
  # shoulder's play fitted with issue 17's claw and the camera's sway
  # (errors.yaml) by `mearm calibrate-errors --seeds 1-5 --max-evaluations
  # 60` (bench/calibration/paper/; the elbow's stop spread from the fit
  # before); the gripper's as `sourced`.
  paper:
    base:          {min_deg: 20,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.15, backlash_deg: 0.2, stop_std_deg: 0}
    shoulder:      {min_deg: 30,  max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 1.65, backlash_deg: 2, stop_std_deg: 0}
    elbow:         {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 1.5, backlash_deg: 0.5, stop_std_deg: 0.0625}
    gripper_pitch: {min_deg: -70, max_deg: 40,  max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper:       {min_deg: 0,   max_deg: 90,  max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
  # The paper's setup from its sources alone, no campaign consulted: the
  # 0.1 deg steps above, the datasheet's deadband of 3 us (0.3 deg, the
  # RDS3135's class; 3-5 us for the MG996R gripper servos), coreless RDS3135
  # gear play about 0.2 deg (an assumption until measured).
  sourced:
    base:          {min_deg: 20,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    shoulder:      {min_deg: 30,  max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    elbow:         {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40,  max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper:       {min_deg: 0,   max_deg: 90,  max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
