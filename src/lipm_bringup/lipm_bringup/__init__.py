"""lipm_bringup: the walk's node graph, started by its launch file or by walk_demo."""
