# Replay a capture recording: pressure estimation and fusion only (the bag provides images and poses).
# `tactile-field replay capture.mcap` and `ros2 launch tactile_field_ros replay.launch.py bag:=capture.mcap`.
gelsight:
  ros__parameters:
    source: topic
    estimator: classical
    calibration_file: gelsight_calibration.safetensors
tactile_fusion:
  ros__parameters:
    grid_size: 100
    density_file: object_density.npz
    max_pose_gap_s: 0.05
    field_every_n_frames: 25   # republish the latched field once a second of GelSight (viewers, late subscribers)
