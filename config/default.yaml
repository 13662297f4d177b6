# unilips defaults. Keys map 1:1 to the fields of the parameter structs in src/unilips/*/;
# units in the comments. `unilips simulate --config FILE` reads the `simulate:` section; any
# command-line option given as well wins.

simulate:
  scene: urban            # urban (KITTI-like street grid) | highway (long range, fast traffic)
  frames: 100             # LiDAR sweeps at 10 Hz
  seed: 1                 # same seed, byte-identical output
  lidar: hdl64            # hdl64 (64 beams, -24.9..+2 deg, 120 m) | longrange (128 beams, 250 m)
  loop: false             # urban: drive around one block back to the start
  ego_speed_m_s: 0        # 0 = scene default (urban 9 m/s, highway 25 m/s)
  ego_max_lateral_accel_m_s2: 3.0  # the ego slows for curves (0 = constant speed through them)
  traffic_density: 1.0    # scales the number of moving actors
  block_m: 80             # urban street-grid pitch, m
  camera: true            # render image_02 with its ground truth
  camera_lag_s: 0.01      # camera exposure after the LiDAR faces forward, s
  calib_error_deg: 0.15   # true camera rotation minus the written calibration, deg (our choice:
                          # enough to make labels bleed across borders as on real rigs)
  calib_error_m: 0.01     # ... translation, m
  segmenter_strength: 0.62 # simulated 2D segmenter errors; 0.62 gives ~60 % pixel mIoU on the
                          # rendered urban frames, near the paper's f_seg (0 = perfect)
  imu:
    rate_hz: 100
    accel_noise_m_s2: 0.03     # white noise per sample, 1 sigma
    gyro_noise_rad_s: 0.002
    accel_bias_m_s2: 0.02      # initial bias, 1 sigma per axis
    gyro_bias_rad_s: 0.0005
    accel_bias_walk: 0.002     # m/s^2 per sqrt(s)
    gyro_bias_walk: 0.0001     # rad/s per sqrt(s)
