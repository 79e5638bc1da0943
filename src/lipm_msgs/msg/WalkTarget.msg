# One 200 Hz sample of the walking pattern, in header.frame_id (the walk frame, odom).
# header.stamp is the instant the sample describes on the pattern clock (start + k / rate).

uint8 SUPPORT_DOUBLE=0
uint8 SUPPORT_LEFT=1
uint8 SUPPORT_RIGHT=2

std_msgs/Header header
uint32 step_index                     # steps completed since start
uint8 support                         # SUPPORT_* of this instant
float64 phase                         # [0..1] fraction of the current support phase elapsed
geometry_msgs/Point com               # [m] centre of mass, on the constraint plane z = k_x x + k_y y + z_c (eq. 3)
geometry_msgs/Vector3 com_velocity    # [m/s] CoM velocity
geometry_msgs/Vector3 com_acceleration  # [m/s^2] CoM acceleration; horizontally (g / z_c)(com - zmp) (3D-LIPM)
geometry_msgs/Point zmp               # [m] reference ZMP on the ground plane z = k_x x + k_y y
geometry_msgs/Pose left_foot          # [m, quaternion] left sole frame (while swinging: its current target)
geometry_msgs/Pose right_foot         # [m, quaternion] right sole frame (while swinging: its current target)
geometry_msgs/Quaternion base_orientation   # desired body orientation: faces the walking direction mid-support (paper 4.3)
lipm_msgs/Footstep next_footstep      # where the swing foot is going (in double support: the next step)
