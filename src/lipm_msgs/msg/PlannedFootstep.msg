# One foothold of a footstep plan (lipm_msgs/FootstepPlan), in the plan's frame.

uint8 LEFT=1
uint8 RIGHT=2

uint8 side         # LEFT or RIGHT: the foot that lands here; sides alternate along a plan
geometry_msgs/Pose pose  # [m, quaternion] sole frame: x, y of the ankle's ground point and the foot's heading (z, roll and pitch follow the walk's ground plane)
float64 duration   # [s] step period ending with this foot's touch-down: double_support_time, then this foot's swing; 0 = the walk's single_support_time + double_support_time
