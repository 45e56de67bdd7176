"""The simulated lab: MuJoCo scenes of the RV-2A and the props, demonstrators, environments."""
from sim import envs  # noqa: E402,F401  (registers the ToolHandling gymnasium environments)
