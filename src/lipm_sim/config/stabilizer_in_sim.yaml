# Stabilizer parameters for walking in the simulator (lipm_sim.experiments.STABILIZER_IN_SIM):
# its defaults, with the ZMP feedback off (it excites a growing sway in simulation and fells
# the paper walk; make sim-eval prints that row). Feedback = body-inclination control.
stabilizer:
  ros__parameters:
    zmp_feedback_frequency: 0.0
