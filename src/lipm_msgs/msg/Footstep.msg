# One foothold of the walk, in the frame of the message that carries it (the walk frame, odom).

uint8 LEFT=1
uint8 RIGHT=2

uint32 index                       # step number since start (0 = first step taken)
uint8 side                         # LEFT or RIGHT: the foot that stands here
geometry_msgs/Pose pose            # [m, quaternion] sole frame on the ground: position = ankle projection on the ground plane, yaw = foot heading
builtin_interfaces/Time touchdown  # planned (or actual, once placed) landing time on the pattern clock
