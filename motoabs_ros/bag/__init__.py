"""rosbag2-compatible MCAP bags: writing raw CDR as received, and reading them back."""
