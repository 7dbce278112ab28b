# scara-calib camera model: pinhole with Brown-Conrady distortion (OpenCV)
format: scara-camera/1
image_width_px: 640
image_height_px: 480
fx_px: 538.3459149958679
fy_px: 538.4802072582336
cx_px: 337.4084272848836
cy_px: 236.4121952540267
# k1, k2, p1, p2, k3
distortion: [-0.2683026372983396, 0.03721266535161352, 0.002365560695006129, -0.0013369155217190104, 0.05684619596636393]
rms_px: 0.518887951707293
images: 6
# tone curve of the photos: srgb | linear | gamma G
tone: gamma 1.3
