# Camera calibration (the format every camera source reads): the simulator's
# downward camera. For a real camera, put its calibration here (OpenCV's
# calibrateCamera gives fx, fy, cx, cy and the plumb-bob distortion) and its
# mounting on the UAV.
width_px: 640
height_px: 480
fx_px: 500.0
fy_px: 500.0
cx_px: 319.5
cy_px: 239.5
distortion: [0.0, 0.0, 0.0, 0.0, 0.0]   # k1, k2, p1, p2, k3
# The camera's pose in the UAV body frame, row-major 4 x 4: camera x (image
# right) = body y (starboard), camera y (image down) = -body x (aft), camera
# z (optical axis) = body z (down), 0.1 m below the body origin.
T_uav_camera: [0.0, -1.0, 0.0, 0.0,
               1.0,  0.0, 0.0, 0.0,
               0.0,  0.0, 1.0, 0.1,
               0.0,  0.0, 0.0, 1.0]
