"""The simulated lab: MuJoCo scenes of the RV-2A and the tabletop props, demonstrators, environments."""
