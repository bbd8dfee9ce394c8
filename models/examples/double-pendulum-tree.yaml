sulky: 1
name: double-pendulum-tree
description: >
  A double pendulum of two uniform rods as a kinematic tree, driven by a motor torque at the
  upper pivot and tied from the lower rod's tip to a wall point by an elastic cord with a free
  length and a damper along it. The angles th1 and th2 are both measured from the downward
  vertical: the lower hinge turns by th2 - th1 relative to the upper rod, and a joint's
  coordinate may be any such expression.
parameters:
  m1: 1 [kg]
  m2: 0.7 [kg]
  l1: 1 [m]
  l2: 0.8 [m]
  g: 9.80665 [m/s^2]
  k: 25 [N/m]
  L0: 0.9 [m]
  c: 0.4 [N*s/m]
  wall_x: 1.2 [m]
  wall_y: -0.5 [m]
  T0: 2 [N*m]
  w: 1.5 [rad/s]
coordinates:
  th1: {unit: rad, initial: 1, rate: 0}
  th2: {unit: rad, initial: 0.5, rate: 0}
inputs:
  tau: T0*sin(w*t)
bodies:
  upper:
    joint: {type: hinge, coordinate: th1}
    mass: m1
    inertia: m1*l1^2/12
    com: [0, -l1/2]
  lower:
    parent: upper
    joint: {type: hinge, at: [0, -l1], coordinate: th2 - th1}
    mass: m2
    inertia: m2*l2^2/12
    com: [0, -l2/2]
    points: {tip: [0, -l2]}
components:
  - {type: gravity, g: g}
  - {type: torque, name: motor, body: upper, value: tau}
  - {type: spring, name: cord, between: [lower.tip, {x: wall_x, y: wall_y}], stiffness: k, length: L0}
  - {type: damper, name: drag, between: [lower.tip, {x: wall_x, y: wall_y}], coefficient: c}
