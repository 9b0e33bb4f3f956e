# Capture setup on a robot workstation: D435 camera, GelSight Mini, OptiTrack relay, tactile fusion.
# Read by `ros2 launch tactile_field_ros capture.launch.py` and by `tactile-field replay --params`.
camera:
  ros__parameters:
    source: device
    device_index: 0
    width: 640
    height: 480
    rate_hz: 30.0
gelsight:
  ros__parameters:
    source: device
    device_index: 1
    estimator: classical
    calibration_file: gelsight_calibration.safetensors
    rezero_frames: 10
mocap_relay:
  ros__parameters:
    data_port: 1511
    use_multicast: true
    multicast_address: 239.255.42.99
    bodies: ["1:camera", "2:gelsight", "3:object"]
    frame_id: world
tactile_fusion:
  ros__parameters:
    grid_size: 100
    density_file: object_density.npz
    max_pose_gap_s: 0.05
    field_every_n_frames: 25   # republish the latched field once a second of GelSight (viewers, late subscribers)
    use_object_pose: true
