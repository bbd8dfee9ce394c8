sulky: 1
name: quarter-car-link
description: >
  A quarter-car whose wheel is carried on a pivoting suspension arm instead of sliding on a
  vertical spring. The chassis heaves (zs) on a vertical slider; the arm, a uniform bar, turns
  about its pivot on the chassis (phi, counter-clockwise, 0 horizontal) and carries the wheel at
  its end; the coil-over runs from a point on the chassis to a seat on the arm, so its length,
  and the arm's lever on it, change with phi. The tyre is a vertical spring under the wheel
  centre over the road r(t). Masses and rates are those of quarter-car.yaml; the geometry is a
  typical trailing arm, and the coil's free length is chosen so that the arm rests level
  (moments about the pivot at rest: ks*(L0 - top_y)*seat_x = (ms + ma)*g*la - ma*g*la/2).
parameters:
  ms: 300 [kg]
  mu: 40 [kg]
  ma: 8 [kg]
  la: 0.45 [m]
  ks: 35000 [N/m]
  L0: 0.478 [m]
  cs: 1800 [N*s/m]
  kt: 180000 [N/m]
  top_x: 0.30 [m]
  top_y: 0.35 [m]
  seat_x: 0.30 [m]
  g: 9.80665 [m/s^2]
  h: 0.02 [m]
  v: 10 [m/s]
  L: 5 [m]
coordinates:
  zs: {unit: m, initial: 0, rate: 0}
  phi: {unit: rad, initial: 0, rate: 0}
inputs:
  r: h*sin(2*pi*v*t/L)
bodies:
  chassis:
    joint: {type: slider, axis: [0, 1], coordinate: zs}
    mass: ms
    points: {top: [top_x, top_y]}
  arm:
    parent: chassis
    joint: {type: hinge, coordinate: phi}
    mass: ma
    inertia: ma*la^2/12
    com: [la/2, 0]
    points: {seat: [seat_x, 0], hub: [la, 0]}
components:
  - {type: mass, name: wheel, at: arm.hub, value: mu}
  - {type: spring, name: coil, between: [chassis.top, arm.seat], stiffness: ks, length: L0}
  - {type: damper, name: shock, between: [chassis.top, arm.seat], coefficient: cs}
  - {type: spring, name: tyre, between: [arm.hub, {x: la, y: r}], along: [0, 1], stiffness: kt}
  - {type: gravity, g: g}
