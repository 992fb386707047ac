# Vertical-plane car: car-body bounce and pitch on two bogies (bounce and pitch each), with
# primary and secondary vertical suspension; the four wheelsets follow a perfect track.
# 6 degrees of freedom.
#
# Parameters: Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for
# rail vehicle simulation, Vehicle System Dynamics 30(3-4):295-313), as transcribed in
# DanielCanteroNTNU/TTB-2D TrainProp_Manchester_BenchMark.m (vertical subset, per element =
# the file's 2-D value / 2; docs/sources.md [TTB-2D]) and the heights and lateral spacings of
# the public MATLAB transcription of Table 1 (docs/sources.md [MBV1 MATLAB transcription]).
# Frames and signs: NOTATION.md.
name: vertical_car
description: >
  Manchester Benchmark Vehicle 1 in the vertical plane: car body (bounce, pitch) on two bogies
  (bounce, pitch), primary and secondary vertical springs and dampers, rigid track.

parameters:
  m_carbody: 32000        # kg, MBV1 car body
  Iyy_carbody: 1.97e6     # kg m^2, MBV1 car-body pitch inertia
  Ixx_carbody: 56800      # kg m^2, MBV1 car-body roll inertia (roll is not free here)
  Izz_carbody: 1.97e6     # kg m^2, MBV1 car-body yaw inertia (yaw is not free here)
  m_frame: 2615           # kg, MBV1 bogie frame
  Iyy_frame: 1476         # kg m^2, MBV1 bogie-frame pitch inertia
  Ixx_frame: 1722         # kg m^2, MBV1 bogie-frame roll inertia
  Izz_frame: 3067         # kg m^2, MBV1 bogie-frame yaw inertia
  m_wheelset: 1813        # kg, MBV1 wheelset
  a: 9.5                  # m, MBV1 bogie-centre semi-spacing (19.0 m pivot distance)
  c: 1.28                 # m, MBV1 half wheelbase (2.56 m)
  b_primary: 1.0          # m, MBV1 lateral semi-spacing of the primary suspension
  b_secondary: 1.0        # m, MBV1 lateral semi-spacing of the secondary suspension
  h_carbody: 1.80         # m, MBV1 car-body CoG above rail
  h_secondary: 0.8275     # m, MBV1 secondary suspension height above rail
  h_frame: 0.60           # m, MBV1 bogie-frame CoG above rail
  r0: 0.46                # m, MBV1 wheel radius (wheelset centre height)
  k_primary: 1.22e6       # N/m per axlebox, MBV1 primary vertical
  c_primary: 4e3          # N s/m per axlebox, MBV1 primary vertical
  k_secondary: 430e3      # N/m per side, MBV1 secondary vertical
  c_secondary: 20e3       # N s/m per side, MBV1 secondary vertical

templates:
  # A bogie frame on two wheelsets; `x` is the longitudinal position of the bogie centre.
  bogie:
    parameters:
      x: 0
    bodies:
      - name: frame
        mass: m_frame
        inertia: [Ixx_frame, Iyy_frame, Izz_frame]
        position: [x, 0, h_frame]
        free: [z, pitch]
      - name: ws1           # leading wheelset of the bogie; fixed: perfect track
        mass: m_wheelset
        position: [x + c, 0, r0]
      - name: ws2
        mass: m_wheelset
        position: [x - c, 0, r0]
    elements:
      # primary suspension: one spring-damper per axlebox, from wheelset to frame
      - {name: primary_1l, type: spring_damper, from: {body: ws1, at: [0, b_primary, 0]},
         to: {body: frame, at: [c, b_primary, r0 - h_frame]},
         stiffness: [0, 0, k_primary], damping: [0, 0, c_primary]}
      - {name: primary_1r, type: spring_damper, from: {body: ws1, at: [0, -b_primary, 0]},
         to: {body: frame, at: [c, -b_primary, r0 - h_frame]},
         stiffness: [0, 0, k_primary], damping: [0, 0, c_primary]}
      - {name: primary_2l, type: spring_damper, from: {body: ws2, at: [0, b_primary, 0]},
         to: {body: frame, at: [-c, b_primary, r0 - h_frame]},
         stiffness: [0, 0, k_primary], damping: [0, 0, c_primary]}
      - {name: primary_2r, type: spring_damper, from: {body: ws2, at: [0, -b_primary, 0]},
         to: {body: frame, at: [-c, -b_primary, r0 - h_frame]},
         stiffness: [0, 0, k_primary], damping: [0, 0, c_primary]}
      # secondary suspension: one spring-damper per side, from frame to car body
      - {name: secondary_l, type: spring_damper,
         from: {body: frame, at: [0, b_secondary, h_secondary - h_frame]},
         to: {body: carbody, at: [x, b_secondary, h_secondary - h_carbody]},
         stiffness: [0, 0, k_secondary], damping: [0, 0, c_secondary]}
      - {name: secondary_r, type: spring_damper,
         from: {body: frame, at: [0, -b_secondary, h_secondary - h_frame]},
         to: {body: carbody, at: [x, -b_secondary, h_secondary - h_carbody]},
         stiffness: [0, 0, k_secondary], damping: [0, 0, c_secondary]}

bodies:
  - name: carbody
    mass: m_carbody
    inertia: [Ixx_carbody, Iyy_carbody, Izz_carbody]
    position: [0, 0, h_carbody]
    free: [z, pitch]

instances:
  - {name: front, template: bogie, parameters: {x: a}}
  - {name: rear, template: bogie, parameters: {x: -a}}

outputs:
  - {body: carbody, quantity: displacement, direction: z}
  - {body: carbody, quantity: displacement, direction: pitch}
  - {body: front.frame, quantity: displacement, direction: z}
  - {body: rear.frame, quantity: displacement, direction: z}
  - {name: floor_centre_az, body: carbody, quantity: acceleration, direction: z, at: [0, 0, -0.8]}
  - {name: floor_front_az, body: carbody, quantity: acceleration, direction: z, at: [a, 0, -0.8]}
  - {element: front.secondary_l, quantity: force, direction: z}

# A 10 mm bounce and 1 mrad pitch offset of the car body from its static equilibrium.
initial:
  carbody.z: 0.01
  carbody.pitch: 0.001

simulation:
  duration: 10
  output_rate: 200
  integrator: bdf
  rtol: 1e-6
  atol: 1e-9
