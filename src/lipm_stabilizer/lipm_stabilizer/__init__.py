"""lipm_stabilizer: body-inclination and ZMP feedback, whole-body IK and feed-forward torques."""
