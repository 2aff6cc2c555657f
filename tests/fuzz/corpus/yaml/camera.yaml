width_px: 640
height_px: 480
fx_px: 760.5
fy_px: 760.5
cx_px: 320
cy_px: 240
distortion: [0.01, -0.002, 0, 0, 0]
position_cm: [-0.5, 44, 52]
rotation_B_C:
  - [1, 0, 0]
  - [0, -1, 0]
  - [0, 0, -1]
