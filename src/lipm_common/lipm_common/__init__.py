"""What the lipm packages share: the feet and support phases, the step command, parameter
specifications with their ROS binding and README tables, the node main, diagnostics, tick
statistics, plain CDR and package paths. The pure modules import no ROS package."""
