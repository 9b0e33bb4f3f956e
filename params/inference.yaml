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
planner:
  ros__parameters:
    tau: 0.09
    start: [-1.5, 0.0, 0.0]
    goal: [1.5, 0.0, 0.0]
    time_limit: 1.0
