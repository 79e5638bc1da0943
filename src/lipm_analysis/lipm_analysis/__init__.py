"""lipm_analysis: recordings of a walk, read and written, checked, summarised and drawn."""
