# The simulated cell: every device on the `sim` backend. Copy this file for a real cell and switch
# a device's backend to its adapter (xarm, ljx8000, realsense, openpi, openai, http) with its
# endpoint; the poses and calibration below are the lab cell's, in mm and degrees.
schema: frame-cell/1
cell_id: sim
scanner_to_table_mm: 250.0
devices:
  manipulator:
    backend: sim
    host: 192.168.1.201
    gripper: g2
    workspace: {x: [150, 650], y: [-400, 400], z: [40, 600]}
  measurement_arm:
    backend: sim
    host: 192.168.1.202
    workspace: {x: [150, 650], y: [-400, 400], z: [120, 650]}
  profiler: {backend: sim}
  wrist_camera: {backend: sim}
  top_camera: {backend: sim}
  vla: {backend: sim}
  vlm: {backend: sim}
  segmenter: {backend: none}
poses:
  home_manipulator: {x: 300, y: 0, z: 400}
  home_measurement: {x: 300, y: 0, z: 450}
  scan:
    start: {x: 400, y: -120, z: 400}
    end: {x: 400, y: 120, z: 400}
    sweep_axis: y
    sync_output: 0        # CO0, wired to the profiler's encoder input (README: A real cell)
  bins:
    pass: {x: 250, y: 300, z: 200}
    no_pass: {x: 250, y: -300, z: 200}
    review: {x: 200, y: 350, z: 200}
  look:
    cube:
      look_top: {x: 400, y: 0, z: 450}
      look_left: {x: 400, y: 150, z: 300, roll: 180, pitch: -35, yaw: 0}
      look_front: {x: 560, y: 0, z: 300, roll: 180, pitch: 35, yaw: 90}
calibration:
  wrist_hand_eye:
    matrix: [[1, 0, 0, 0], [0, 1, 0, 32.5], [0, 0, 1, 48.0], [0, 0, 0, 1]]
    residual_mm: 0.41
    method: tsai
  table_homography:
    matrix: [[0.25, 0, -160], [0, 0.25, -90], [0, 0, 1]]
    residual_px: 0.6
