# Quarter car: a quarter of a railway car body on one secondary spring, over half a bogie
# frame on its two primary axlebox springs, on a rigid track. 2 degrees of freedom.
#
# Parameters: Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for
# rail vehicle simulation, Vehicle System Dynamics 30(3-4):295-313), as transcribed in
# DanielCanteroNTNU/TTB-2D TrainProp_Manchester_BenchMark.m (docs/sources.md [TTB-2D],
# [Iwnicki 1998]).
# Frames and signs: NOTATION.md (track frame x forward, y left, z up; SI units).
name: quarter_car
description: >
  Quarter of the Manchester Benchmark Vehicle 1 in bounce: car-body quarter on one secondary
  spring and damper, half a bogie frame on two primary axlebox springs and dampers.

parameters:
  m_carbody: 32000          # kg, MBV1 car body (Iwnicki 1998 via TTB-2D)
  m_frame: 2615             # kg, MBV1 bogie frame (Iwnicki 1998 via TTB-2D)
  k_secondary: 430e3        # N/m per side, MBV1 secondary vertical (TTB-2D 860 kN/m / 2)
  c_secondary: 20e3         # N s/m per side, MBV1 secondary vertical (TTB-2D 40 kN s/m / 2)
  k_primary: 1.22e6         # N/m per axlebox, MBV1 primary vertical (Iwnicki 1998 Table 1)
  c_primary: 4e3            # N s/m per axlebox, MBV1 primary vertical (TTB-2D 8 kN s/m / 2)
  # A quarter car takes a quarter of the car body on one secondary spring (2 bogies x 2
  # sides), and half a bogie frame on the two axleboxes of one side.
  m_sprung: m_carbody / 4
  m_unsprung: m_frame / 2

bodies:
  - name: sprung            # car-body quarter
    mass: m_sprung
    position: [0, 0, 1.80]  # m, MBV1 car-body CoG height above rail (Iwnicki 1998)
    free: [z]
  - name: unsprung          # half bogie frame
    mass: m_unsprung
    position: [0, 0, 0.60]  # m, MBV1 bogie CoG height
    free: [z]

elements:
  - name: secondary
    type: spring_damper
    from: unsprung
    to: sprung
    stiffness: [0, 0, k_secondary]
    damping: [0, 0, c_secondary]
  - name: primary           # the two axleboxes of one side in parallel
    type: spring_damper
    from: ground
    to: unsprung
    stiffness: [0, 0, 2 * k_primary]
    damping: [0, 0, 2 * c_primary]

outputs:
  - {body: sprung, quantity: displacement, direction: z}
  - {body: unsprung, quantity: displacement, direction: z}
  - {body: sprung, quantity: acceleration, direction: z}
  - {element: secondary, quantity: force, direction: z}

# Free vibration after a 10 mm lift of the car body from its static equilibrium.
initial:
  sprung.z: 0.01

simulation:
  duration: 5
  output_rate: 200
  integrator: bdf
  rtol: 1e-8
  atol: 1e-10
