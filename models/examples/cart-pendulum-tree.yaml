sulky: 1
name: cart-pendulum-tree
description: >
  The cart-pendulum as a kinematic tree of two bodies: the cart slides along the ground's x
  axis, tied to the ground by a spring k and pushed by F(t); a uniform rod of mass m and length
  l hangs from a hinge on the cart, at angle theta from the downward vertical. sulky composes
  the rod's position and rotation from the joints, so no energy is written by hand (compare
  cart-pendulum.yaml, where the bob's kinetic energy is written under `lagrangian:`).
parameters:
  M: 2 [kg]
  m: 0.5 [kg]
  l: 0.8 [m]
  k: 40 [N/m]
  g: 9.80665 [m/s^2]
  F0: 3 [N]
  w: 2.5 [rad/s]
coordinates:
  x: {unit: m, initial: 0, rate: 0}
  theta: {unit: rad, initial: 0.4, rate: 0}
inputs:
  F: F0*sin(w*t)
bodies:
  cart:
    joint: {type: slider, coordinate: x}      # along the ground's x axis
    mass: M
  rod:
    parent: cart
    joint: {type: hinge, coordinate: theta}   # about the cart's origin
    mass: m
    inertia: m*l^2/12                         # a uniform rod about its centre
    com: [0, -l/2]                            # hangs down at theta = 0
    points: {tip: [0, -l]}
components:
  - {type: spring, name: tether, between: [cart.origin, 0], stiffness: k}
  - {type: force, name: push, at: cart.origin, value: [F, 0]}
  - {type: gravity, g: g}                     # pulls along [0, -1]: y up
