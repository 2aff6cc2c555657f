profiles:
  nominal:
    base: {min_deg: 20, max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    shoulder: {min_deg: 30, max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    elbow: {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40, max_speed_deg_s: 353, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
    gripper: {min_deg: 0, max_deg: 90, max_speed_deg_s: 353, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}
  arduino:
    base: {min_deg: 20, max_deg: 160, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    shoulder: {min_deg: 30, max_deg: 150, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    elbow: {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40, max_speed_deg_s: 353, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper: {min_deg: 0, max_deg: 90, max_speed_deg_s: 353, resolution_deg: 1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
  paper:
    base: {min_deg: 20, max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.15, backlash_deg: 0.2, stop_std_deg: 0}
    shoulder: {min_deg: 30, max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 1.65, backlash_deg: 2, stop_std_deg: 0}
    elbow: {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 1.5, backlash_deg: 0.5, stop_std_deg: 0.0625}
    gripper_pitch: {min_deg: -70, max_deg: 40, max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper: {min_deg: 0, max_deg: 90, max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
  sourced:
    base: {min_deg: 20, max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    shoulder: {min_deg: 30, max_deg: 150, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    elbow: {min_deg: -160, max_deg: -20, max_speed_deg_s: 400, resolution_deg: 0.1, deadband_deg: 0.3, backlash_deg: 0.2, stop_std_deg: 0}
    gripper_pitch: {min_deg: -70, max_deg: 40, max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
    gripper: {min_deg: 0, max_deg: 90, max_speed_deg_s: 353, resolution_deg: 0.1, deadband_deg: 0.4, backlash_deg: 0.5, stop_std_deg: 0}
