# Nominal camera model of the ThermalEye 3600AS at 160 x 120: pinhole from the datasheet's 50 x 37 deg field of view
# (fx = 80 / tan 25 deg, fy = 60 / tan 18.5 deg), no distortion. Replace it with the chessboard calibration of your
# camera (heated plate with insulating squares, SPEC 2.3.1; camera_calibration writes this format).
image_width: 160
image_height: 120
camera_name: thermaleye
camera_matrix:
  rows: 3
  cols: 3
  data: [171.561, 0, 79.5, 0, 179.321, 59.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [171.561, 0, 79.5, 0, 0, 179.321, 59.5, 0, 0, 0, 1, 0]
