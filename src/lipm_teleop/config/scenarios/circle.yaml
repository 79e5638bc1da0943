# Kajita et al., section 3.3, Fig. 8: walking along a circle. The walking frame turns by
# pi/10 rad every step, so the robot is back at its start after 20 steps; here 22 footholds of
# 0.8 s while walking with a constant 0.15 m stride, turning left (counter-clockwise, turn > 0),
# then the stop's capture and closing steps: 24 steps in all.
# Stick values are fractions of the profile's scales: stride_x 0.6 * 0.25 m = 0.15 m and
# turn 0.924 * 0.34 rad = 0.314 rad = pi/10 (with the shipped scale_turn of 0.34 rad).
description: Fig. 8 - circle, constant 0.15 m stride, pi/10 rad turn per step, 24 steps
duration: 22.0
frames:
  - time: 0.0
    buttons: [enable]
  - time: 0.2
    sticks: {stride_x: 0.0, turn: 0.0}
  - time: 0.4
    sticks: {stride_x: 0.6, turn: 0.924}
    note: the circle's stride and turn, held while walking
  - time: 0.5
    buttons: [enable, walk]
  - time: 0.7
    buttons: [enable]
  - time: 17.6
    sticks: {stride_x: 0.6, turn: 0.924}
  - time: 17.8
    sticks: {stride_x: 0.0, turn: 0.0}
  - time: 18.1
    buttons: [enable, stop]
    note: stop after 22 footholds (0.5 s + 22 x 0.8 s); capture and closing steps follow
  - time: 18.6
    buttons: [enable]
