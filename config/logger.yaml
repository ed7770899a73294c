# Logger node: what to record and where. The launcher passes bag_path.
logger_node:
  ros__parameters:
    topics:                   # the graph's topics (motoabs_ros/nodes/topics.py); add '*' to record any other topic too
      - /bike/wheel_speeds
      - /bike/imu
      - /bike/brake/master_pressure
      - /bike/brake/caliper_pressure
      - /bike/ground_truth
      - /abs/motor_command
      - /abs/estimate
      - /abs/controller
      - /diagnostics
      - /clock
      - /bike/run_state
    progress_every: 5         # motor commands between two /logger/progress messages (the plant paces on it)
    flush_interval_s: 0.5     # a chunk closed and written out at least this often: what a killed logger can lose
