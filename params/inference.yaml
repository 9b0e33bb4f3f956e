# Inference: camera -> field_predictor (shipped tiny checkpoint) -> planner.
camera:
  ros__parameters:
    source: device
    rate_hz: 5.0
field_predictor:
  ros__parameters:
    device: cpu
    grid_size: 100
    every_n_images: 5
    # A live camera sees the object on its table; the network expects it on white (as it was trained).
    # To segment it, give the object's box (object frame, metres) and publish the camera's pose in the
    # object frame on camera/pose_in_object (e.g. from mocap); auto uses the D435's aligned depth
    # (camera/aligned_depth_to_color/image_raw) when it arrives in sync, else GrabCut on colour alone.
    # segmentation: auto
    # object_bbox_min: [-0.12, -0.12, 0.0]
    # object_bbox_max: [0.12, 0.12, 0.30]
planner:
  ros__parameters:
    tau: 0.09
    start: [-1.5, 0.0, 0.0]
    goal: [1.5, 0.0, 0.0]
    time_limit: 1.0
