sulky: 1
name: bouncing-mass
description: >
  A mass dropped onto a floor that pushes back only while it is compressed: a one-sided
  spring, V = 1/2*k*min(x, 0)^2. In the air the mass falls freely; in contact it rides a
  half-period of the spring's oscillation about its sagged rest point -m*g/k and leaves the
  floor at the speed it arrived with. The instants of touch-down and lift-off are the switches
  of min(x, 0); the integrators end a step on each (see docs/models.md, "One-sided contact").
  The closed form (time of flight sqrt(2*h/g), contact time (2*pi - 2*atan2(v/omega, m*g/k))/omega)
  is checked in tests/suite/switches.rs.
parameters:
  m: 1 [kg]
  k: 10000 [N/m]
  g: 9.81 [m/s^2]
  h: 1 [m]
coordinates:
  x:
    unit: m
    initial: h
components:
  - {type: mass, name: ball, coordinate: x, value: m}
  - {type: spring, name: floor, between: [x, 0], potential: "1/2*k*min(stretch, 0)^2"}
  - {type: gravity, g: g}
simulate:
  t-end: 5
  method: dopri5
  rtol: 1e-10
  atol: 1e-12
