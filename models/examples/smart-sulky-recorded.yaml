sulky: 1
name: smart-sulky-recorded
description: >
  The Smart Sulky's reduced rotating-disk model (models/smart-sulky.yaml) driven by the arm's
  recorded acceleration instead of a fitted sine: the z column of the accelerometer recording
  (in g, with gravity, sampled unevenly at 90-102 Hz) integrated twice in the frequency domain
  between 1.5 and 20 Hz, then interpolated by the cubic spline.
units: si
parameters:
  I: 2.966 [lb*ft^2]
  m: 52.5 [lb]
  R: 14 [in]
  k: 55 [lbf/ft]
  c: 0 [lbf*s/ft]
coordinates:
  theta: {unit: rad, initial: 0, rate: 0}
  x2: {unit: m, initial: 0, rate: 0}
inputs:
  x1: {table: ../../data/recordings/left-arm.csv, column: z, scale: g, band: 1.5..20}
  F: 0 [lbf]
components:
  - {type: inertia, name: disk, coordinate: theta, value: I}
  - {type: mass, name: body, coordinate: x2, value: m}
  - {type: spring, name: arm, between: [R*theta, x1], stiffness: k}
  - {type: damper, name: shock, between: [R*theta, x1], coefficient: c}
  - {type: force, name: actuator, at: R*theta, value: F}
simulate:
  t-end: 10 [s]       # the thesis's window: the beat of the horse's 23.72 rad/s against the disk's 28.5 rad/s
