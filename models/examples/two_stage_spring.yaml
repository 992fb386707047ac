# A mass on a two-stage vertical spring with a tabulated damper, both given as tables: the
# spring's force–deflection curve is soft (k1) for the first 40 mm of compression and stiff
# (k2) beyond, as the two-stage coil springs of loaded freight bogies are (S. Iwnicki (ed.),
# Handbook of Railway Vehicle Dynamics, CRC Press 2006, ch. 4; docs/sources.md
# [Iwnicki 2006]); the damper's force–velocity curve is linear (c0) up to 0.1 m/s and
# blows off to a fifth of that slope beyond. Under its weight the mass settles in the second
# stage, at 40 mm + (m g − 40 mm · k1) / k2, and oscillates about it with
# ω = √(k2 / m) and ζ = c0 / (2 √(k2 m)): validation case tabulated.two_stage_spring.
#
# Values chosen for the check (no particular vehicle). Table rows are [deflection m,
# tension force N] and [deflection rate m/s, tension force N]: compression is a negative
# deflection and a negative (pushing) force. Frames and signs: NOTATION.md.
name: two_stage_spring
description: >
  1500 kg on a two-stage spring (200 kN/m for 40 mm, then 800 kN/m) and a blow-off damper
  (20 kN s/m up to 0.1 m/s): it settles in the second stage.

parameters:
  m: 1500                   # kg
  k1: 200e3                 # N/m, first stage
  k2: 800e3                 # N/m, second stage
  d1: 0.04                  # m, compression at the change of stage
  c0: 20e3                  # N s/m, damper slope up to the blow-off
  v_b: 0.1                  # m/s, blow-off velocity

bodies:
  - name: mass
    mass: m
    inertia: [10, 10, 10]
    free: [z]

elements:
  - name: spring
    type: tabulated
    from: ground
    to: mass
    direction: z
    force_deflection: [[-0.1, -k1 * d1 - k2 * (0.1 - d1)], [-d1, -k1 * d1], [d1, k1 * d1]]
    force_velocity: [[-1, -c0 * v_b - 0.2 * c0 * (1 - v_b)], [-v_b, -c0 * v_b], [v_b, c0 * v_b],
                     [1, c0 * v_b + 0.2 * c0 * (1 - v_b)]]

outputs:
  - {body: mass, quantity: displacement, direction: z}
  - {element: spring, quantity: force, direction: z}

initial:
  mass.z: 0.02

simulation:
  duration: 2
  output_rate: 500
