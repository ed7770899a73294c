"""Tyre identification from braking tests (the paper's sections 3.1 and 4, eq. 8): points from
the sensors, the genetic algorithm and a least-squares fit beside it. Pure: no rclpy."""
