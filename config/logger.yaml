# Logger node: what to record and where. The launcher passes bag_path.
/**/logger_node:  # this node in any namespace (-r __ns:=/bike2, motoabs run --namespace)
  ros__parameters:
    topics:                   # the graph's topics (motoabs_ros/nodes/topics.py), relative: they follow the node's namespace and remaps, and are recorded as resolved; add '*' to record any other topic too
      - bike/wheel_speeds
      - bike/imu
      - bike/brake/master_pressure
      - bike/brake/caliper_pressure
      - bike/ground_truth
      - abs/motor_command
      - abs/estimate
      - abs/controller
      - diagnostics
      - /clock                # global by ROS convention (a namespaced lockstep bike's is remapped to NS/clock)
      - bike/run_state
    progress_every: 5         # motor commands between two /logger/progress messages (the plant paces on it)
    flush_interval_s: 0.5     # a chunk closed and written out at least this often: what a killed logger can lose
