# The walk's footholds: those already used and those chosen but not yet landed.

std_msgs/Header header             # stamp: pattern-clock instant of this plan; frame_id: the walk frame (odom)
lipm_msgs/Footstep[] placed        # footholds already used, oldest first (bounded history)
lipm_msgs/Footstep[] planned       # footholds chosen but not yet landed, next first
