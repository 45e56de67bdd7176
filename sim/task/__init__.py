"""The tasks on the robot: physical scoring of pouring, coffee and jam, and replaying a
trajectory in its environment."""
