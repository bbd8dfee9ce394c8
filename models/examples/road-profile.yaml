sulky: 1
name: road-profile
description: >
  A quarter-car rolling freely over a measured road: the road's height is a table of the
  distance along it (data/road/bump.csv: a 5 cm cosine bump 2 m long, 20 m down the road,
  sampled every 0.25 m), read as a function of the car's own position x (`of: x`). The tyre
  spring stretches by zw - road(x), so the bump lifts the wheel and also pushes back on the
  car's rolling (the slope of the road times the tyre force): x is a degree of freedom, not a
  prescribed speed. Quarter-car values after the usual textbook set (250 kg body share, 35 kg
  wheel, 16 kN/m suspension, 160 kN/m tyre).
parameters:
  M: 250 [kg]
  mw: 35 [kg]
  ks: 16000 [N/m]
  cs: 1000 [N*s/m]
  kt: 160000 [N/m]
  V: 10 [m/s]
coordinates:
  x: {unit: m, initial: 0, rate: V}
  zb: {unit: m}
  zw: {unit: m}
inputs:
  road: {table: ../../data/road/bump.csv, of: x, argument: distance, column: height, unit: m}
components:
  - {type: mass, name: car, coordinate: x, value: M + mw}
  - {type: mass, name: body, coordinate: zb, value: M}
  - {type: mass, name: wheel, coordinate: zw, value: mw}
  - {type: spring, name: suspension, between: [zb, zw], stiffness: ks}
  - {type: damper, name: shock, between: [zb, zw], coefficient: cs}
  - {type: spring, name: tyre, between: [zw, road], stiffness: kt}
simulate:
  t-end: 4
  method: dopri5
  rtol: 1e-9
  atol: 1e-12
