# Degrees <-> servo pulse for each joint of the real arm (the serial and hil
# backends): pulse_us = center_us + direction * us_per_deg * (deg - center_deg).
# Angles are the controller's: theta1..theta3 as DH joint angles, then the
# gripper pitch (+30 travel, -60 grip) and the gripper (60 open, 0 closed).
# These defaults put each joint mid-travel at 1500 us, 10 us a degree (1 us =
# 0.1 deg); measure your own arm with `mearm calibrate` and edit a copy.
joints:
  base:          {center_deg: 90,  center_us: 1500, us_per_deg: 10, direction: 1}
  shoulder:      {center_deg: 90,  center_us: 1500, us_per_deg: 10, direction: 1}
  elbow:         {center_deg: -90, center_us: 1500, us_per_deg: 10, direction: 1}
  gripper_pitch: {center_deg: 0,   center_us: 1500, us_per_deg: 10, direction: 1}
  gripper:       {center_deg: 30,  center_us: 1500, us_per_deg: 10, direction: 1}
