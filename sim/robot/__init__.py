"""The Mitsubishi RV-2A: its kinematics, the held-tool grasps, joint trajectories from tool
trajectories, joint speeds, and execution in MuJoCo."""
