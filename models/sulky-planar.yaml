sulky: 1
name: sulky-planar
description: >
  A side view of a racing sulky as built, in a frame moving with the horse's steady speed. The
  axle rolls along the track (x, the surge relative to the horse) on its wheels, which bounce
  on their tyres (y); the frame, with its two shafts, pitches about the axle (theta); the
  shafts run from the axle up to the horse's harness at their real angle, where tugs
  (horizontal) and the back band (vertical) hold them to the harness point, which the horse's
  gait lifts and drops; the seat rides on a spring-damper on the frame behind the axle (zs,
  along the frame's up axis) and carries the driver. From the thesis: the body mass (52.5 lb),
  the rotating disk's inertia and radius taken as the wheels' (2.966 lb*ft^2, 14 in), the
  arms' spring and damper (4200 lbf/ft, 1200 lbf*s/ft each, two shafts) as the harness
  attachment, and the horse's excitation (0.409 ft at 23.72 rad/s). Not in the thesis, and
  assumed here as typical of a racing sulky: the wheels' mass, the tyres' stiffness and
  damping, the frame's inertia and centre of mass, the shafts' length and angle, the seat's
  position, mass, spring and damper, and the driver's mass and height above the seat.
parameters:
  m_frame: 52.5 [lb]          # thesis: the body (frame and shafts)
  I_wheels: 2.966 [lb*ft^2]   # thesis: the rotating disk, taken as the wheels
  R_wheel: 14 [in]            # thesis: the disk's radius
  k_arm: 4200 [lbf/ft]        # thesis: an arm's spring
  c_arm: 1200 [lbf*s/ft]      # thesis: an arm's damper
  X: 0.409 [ft]               # thesis: the horse's excitation amplitude
  w: 23.72 [rad/s]            # thesis: its frequency (3.776 Hz)
  m_wheels: 6 [kg]            # assumed: two wheels and the axle
  kt: 150000 [N/m]            # assumed: both tyres
  ct: 150 [N*s/m]             # assumed: both tyres
  I_frame: 9.6 [kg*m^2]       # assumed: shafts and frame about their centre of mass
  frame_x: 0.6 [m]            # assumed: the frame's centre of mass, ahead of the axle
  frame_y: 0.1 [m]
  Ls: 2.2 [m]                 # assumed: the shafts' length, axle to harness
  beta: 0.21                  # assumed: the shafts' angle above horizontal (12 degrees)
  seat_x: -0.15 [m]           # assumed: the seat's mount, behind and above the axle
  seat_y: 0.45 [m]
  m_seat: 3 [kg]              # assumed
  k_seat: 20000 [N/m]         # assumed: the seat's spring
  c_seat: 800 [N*s/m]         # assumed: its damper
  m_driver: 70 [kg]           # assumed
  driver_h: 0.35 [m]          # assumed: the driver's centre of mass above the seat
  g: 9.80665 [m/s^2]
  k_h: 2*k_arm                # two shafts
  c_h: 2*c_arm
  harness_x: Ls*cos(beta)
  harness_y: Ls*sin(beta)
coordinates:
  x: {unit: m, initial: 0, rate: 0}
  y: {unit: m, initial: 0, rate: 0}
  theta: {unit: rad, initial: 0, rate: 0}
  zs: {unit: m, initial: 0, rate: 0}
inputs:
  lift: -X*sin(w*t)
bodies:
  carriage:                   # the axle's travel along the track (massless: the axle has the mass)
    joint: {type: slider, coordinate: x}
    mass: 0
  axle:
    parent: carriage
    joint: {type: slider, axis: [0, 1], coordinate: y}
    mass: m_wheels
  frame:
    parent: axle
    joint: {type: hinge, coordinate: theta}
    mass: m_frame
    inertia: I_frame
    com: [frame_x, frame_y]
    points: {harness: [harness_x, harness_y]}
  seat:
    parent: frame
    joint: {type: slider, at: [seat_x, seat_y], axis: [0, 1], coordinate: zs}
    mass: m_seat
    points: {driver: [0, driver_h]}
components:
  - {type: wheel, name: wheels, coordinate: x, radius: R_wheel, inertia: I_wheels}
  - {type: spring, name: tyres, between: [axle.origin, 0], along: [0, 1], stiffness: kt}
  - {type: damper, name: tyre-damping, between: [axle.origin, 0], along: [0, 1], coefficient: ct}
  - {type: spring, name: tugs, between: [frame.harness, {x: harness_x, y: harness_y + lift}], along: [1, 0], stiffness: k_h}
  - {type: damper, name: tug-damping, between: [frame.harness, {x: harness_x, y: harness_y + lift}], along: [1, 0], coefficient: c_h}
  - {type: spring, name: backband, between: [frame.harness, {x: harness_x, y: harness_y + lift}], along: [0, 1], stiffness: k_h}
  - {type: damper, name: backband-damping, between: [frame.harness, {x: harness_x, y: harness_y + lift}], along: [0, 1], coefficient: c_h}
  - {type: spring, name: seat-spring, between: [zs, 0], stiffness: k_seat}
  - {type: damper, name: seat-damper, between: [zs, 0], coefficient: c_seat}
  - {type: mass, name: driver, at: seat.driver, value: m_driver}
  - {type: gravity, g: g}
simulate:
  t-end: 5 [s]
