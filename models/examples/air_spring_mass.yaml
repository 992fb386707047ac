# A quarter of a coach body on one air spring with a surge reservoir (Nishimura's model,
# docs/model-reference.md `air_spring`): the bag's preload carries the nominal load, and a
# payload above it settles on the spring's slow (reservoir-connected) stiffness
# K_a + K_b K_r / (K_b + K_r). Its vertical motion is the cubic
# m c s³ + m (K_b + K_r) s² + c (K_a + K_b) s + K_a (K_b + K_r) + K_b K_r = 0 (a bounce pair
# and the reservoir's relaxation), its lateral motion the shear spring alone: validation
# case air_spring.nishimura.
#
# Values: of the order of a coach air spring (M. Presthus, Derivation of air spring model
# parameters for train simulation, MSc thesis, Luleå University of Technology 2002;
# docs/sources.md [Presthus 2002]) chosen for the check, no particular product:
# 10 t per spring, K_a 50 kN/m, K_b 600 kN/m, K_r 300 kN/m, c 30 kN s/m, shear 150 kN/m.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: air_spring_mass
description: >
  10 t on an air spring with a surge reservoir (slow stiffness 250 kN/m, fast 650 kN/m) and
  1 t of payload above the preload.

parameters:
  m_nominal: 10000          # kg, the load the preload carries
  payload: 1000             # kg, above the preload
  K_a: 50e3                 # N/m, area stiffness
  K_b: 600e3                # N/m, bag volume stiffness
  K_r: 300e3                # N/m, reservoir volume stiffness
  c: 30e3                   # N s/m, orifice damping
  k_h: 150e3                # N/m, shear stiffness

bodies:
  - name: body
    mass: m_nominal + payload
    inertia: [1e4, 1e4, 1e4]
    position: [0, 0, 1.2]
    free: [y, z]

elements:
  - {name: air, type: air_spring, from: ground, to: {body: body, at: [0, 0, -0.2]},
     area_stiffness: K_a, bag_stiffness: K_b, reservoir_stiffness: K_r, orifice_damping: c,
     shear_stiffness: k_h, preload: [0, 0, m_nominal * 9.80665]}

outputs:
  - {body: body, quantity: displacement, direction: z}
  - {element: air, quantity: force, direction: z}
  - {element: air, channel: orifice_force}

initial:
  body.y: 0.01

simulation:
  duration: 5
  output_rate: 200
