# Footholds for walk_generator to walk, next first; it comes to rest on the last two.
# A plan replaces the rest of the one in progress; an empty plan stops the walk at the next
# possible foothold.

std_msgs/Header header                 # frame_id: the walk frame (walk_generator's frame_id, odom)
lipm_msgs/PlannedFootstep[] footsteps  # next first
