# What to do with the steps that are not yet fixed (paper 4.2: the input-device server's output).
# A command takes effect on the next foothold that is not yet fixed; the newest message wins.

std_msgs/Header header
bool walk            # true: walk / keep walking. false: finish the current step and come to rest in double support
float64 stride_x     # [m]   forward displacement of the walking frame per step, in the walking frame (paper: -0.25 .. +0.25)
float64 stride_y     # [m]   lateral displacement of the walking frame per step, in the walking frame (+ = left)
float64 turn         # [rad] rotation of the walking frame per step, counter-clockwise positive (paper 3.3)
