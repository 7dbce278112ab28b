# The printed scale of the real photos (README.md): 0.7 mm per px, paper model.
# scara-calib plane calibration: undistorted image px -> robot base frame mm
format: scara-calibration/1
model: paper
# [x_mm*w, y_mm*w, w] = px_to_mm * [x_px, y_px, 1], row-major
px_to_mm:
  - [0, 0.7, 0]
  - [0.7, 0, 75]
  - [0, 0, 1]
# paper model: x_mm = m*y_px + n, y_mm = k*x_px + l
m: 0.7
n: 0
k: 0.7
l: 75
points: 4
rms_mm: 0
max_mm: 0
loo_rms_mm: 0
loo_max_mm: 0
