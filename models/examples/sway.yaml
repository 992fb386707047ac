# Car-body sway: the Manchester Benchmark Vehicle 1 car body on its secondary suspension over
# bogie frames held still (the ground here), lateral, vertical and roll free: 3 degrees of
# freedom. Its lower and upper sway modes couple lateral displacement and roll; the springs
# carry the car body 0.9725 m below its centre of gravity, so its weight lowers the roll
# stiffness by m g h (the geometric stiffness of exact rotations, NOTATION.md). The
# validation case kinematics.sway.mbv1 compares the two sway frequencies with the
# two-degree-of-freedom sway model written out by hand (Wickens 2003; Garg & Dukkipati 1984).
#
# Parameters: Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for
# rail vehicle simulation, Vehicle System Dynamics 30(3-4):295-313, Table 1; docs/sources.md
# [Iwnicki 1998]), as in models/manchester_vehicle1.yaml; no dampers.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: sway
description: >
  The MBV1 car body (32 t) on its secondary suspension (160 kN/m lateral, 430 kN/m vertical per
  side, 1 m from the centre line, 0.8275 m above rail) over fixed bogies: lower and upper sway.

parameters:
  m_c: 32000                # kg, MBV1 car body
  Icx: 56800                # kg m^2, MBV1 car-body roll inertia
  h_c: 1.80                 # m, MBV1 car-body CoG above rail
  h2: 0.8275                # m, MBV1 secondary suspension height above rail
  a: 19.0 / 2               # m, MBV1 half bogie-centre distance
  b2: 1.0                   # m, MBV1 lateral semi-spacing of the secondary suspension
  k2y: 160e3                # N/m per side, MBV1 secondary lateral
  k2z: 430e3                # N/m per side, MBV1 secondary vertical

templates:
  # the secondary suspension of one bogie: a spring per side from the (fixed) bogie to the
  # car body; `x` is the bogie centre
  secondary:
    parameters:
      x: 0
    elements:
      - {name: left, type: spring_damper, from: ground,
         to: {body: carbody, at: [x, b2, h2 - h_c]}, stiffness: [0, k2y, k2z]}
      - {name: right, type: spring_damper, from: ground,
         to: {body: carbody, at: [x, -b2, h2 - h_c]}, stiffness: [0, k2y, k2z]}

bodies:
  - name: carbody
    mass: m_c
    inertia: [Icx, 1.97e6, 1.97e6]
    position: [0, 0, h_c]
    free: [y, z, roll]

instances:
  - {name: front, template: secondary, parameters: {x: a}}
  - {name: rear, template: secondary, parameters: {x: -a}}

outputs:
  - {body: carbody, quantity: displacement, direction: y}
  - {body: carbody, quantity: displacement, direction: roll}

initial:
  carbody.y: 0.01

simulation:
  duration: 10
  output_rate: 100
  integrator: bdf
  rtol: 1e-8
  atol: 1e-11
