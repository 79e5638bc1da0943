# Kajita et al., "A Realtime Pattern Generator for Biped Walking", section 4.3 (Figs. 11, 12):
# 19 steps of 0.8 s (0.7 s single + 0.1 s double support); forward for the first 3 steps,
# turning right from the 4th to the 11th step, then backward to the end; the stride moves
# between -0.25 and +0.25 m and the turn between 0 and 0.34 rad (here: turn right = negative)
# while walking. Stick values are fractions of the profile's scales (defaults 0.25 m and
# 0.34 rad), so stride_x 1.0 = 0.25 m per step and turn -1.0 = -0.34 rad per step.
#
# Timeline: walk pressed at 0.5 s; the generator shifts its weight and then steps every 0.8 s,
# each command applying to the next foothold not yet fixed, so the sticks lead the steps by
# about one step. A stop lands two more footholds (the capture step and the closing step, see
# the walk generator), so stop is pressed at 14.1 s, when 17 footholds are fixed: 19 steps in
# all. The scenario ends at 19.0 s, after the robot has come to rest. Enable (dead-man) is
# held throughout.
description: paper section 4.3 - forward 3 steps, turn right steps 4-11, backward to step 19
duration: 19.0
frames:
  - time: 0.0
    buttons: [enable]
    sticks: {stride_x: 0.0, turn: 0.0}
  - time: 0.5
    buttons: [enable, walk]
    note: start walking
  - time: 0.7
    buttons: [enable]
  - time: 1.5
    sticks: {stride_x: 1.0}
    note: full forward stride (0.25 m) for steps 1-3
  - time: 3.0
    sticks: {stride_x: 1.0, turn: 0.0}
  - time: 4.0
    sticks: {stride_x: 0.6, turn: -1.0}
    note: turning right (-0.34 rad per step) from step 4, stride shortened
  - time: 7.0
    sticks: {stride_x: 0.4, turn: -1.0}
  - time: 8.6
    sticks: {stride_x: 0.2, turn: -0.4}
    note: turn eased off towards step 11
  - time: 9.4
    sticks: {stride_x: 0.0, turn: 0.0}
  - time: 10.4
    sticks: {stride_x: -1.0}
    note: full backward stride (-0.25 m) from step 12
  - time: 13.4
    sticks: {stride_x: -1.0}
  - time: 14.1
    buttons: [enable, stop]
    sticks: {stride_x: 0.0}
    note: stop; with the capture and closing steps the walk has 19 steps, then comes to rest
  - time: 14.6
    buttons: [enable]
