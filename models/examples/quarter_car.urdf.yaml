# Side file of quarter_car.urdf: everything URDF cannot say (suspension, outputs, initial
# condition, simulation settings). The bodies come from the URDF file. Same model as
# quarter_car.yaml; parameter sources as there (MBV1, Iwnicki 1998 Table 1 via TTB-2D;
# docs/sources.md [Iwnicki 1998]). Frames and signs: NOTATION.md.
name: quarter_car
description: >
  Quarter of the Manchester Benchmark Vehicle 1 in bounce: car-body quarter on one secondary
  spring and damper, half a bogie frame on two primary axlebox springs and dampers.

parameters:
  k_secondary: 430e3        # N/m per side, MBV1 secondary vertical (TTB-2D 860 kN/m / 2)
  c_secondary: 20e3         # N s/m per side, MBV1 secondary vertical (TTB-2D 40 kN s/m / 2)
  k_primary: 1.22e6         # N/m per axlebox, MBV1 primary vertical (Iwnicki 1998 Table 1)
  c_primary: 4e3            # N s/m per axlebox, MBV1 primary vertical (TTB-2D 8 kN s/m / 2)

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
