# The inference graph on the built-in synthetic world (no hardware): `tactile-field run params/synthetic_inference.yaml`.
camera:
  ros__parameters:
    source: synthetic
    synthetic_kind: plant
    synthetic_seed: 3
    width: 640
    height: 480
    rate_hz: 2.0
    max_frames: 0   # a steady stream: under ROS a predictor still loading torch would miss a short one
field_predictor:
  ros__parameters:
    grid_size: 64
planner:
  ros__parameters:
    tau: 0.09
    time_limit: 1.0
