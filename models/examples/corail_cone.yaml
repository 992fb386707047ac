# The SNCF Corail coach of models/corail.yaml on pure coned wheels: every parameter, body and
# suspension element is that model's (same values, same sources, listed below); only the wheel
# profile differs, S1002 replaced by cone(0.010), a cone of constant conicity 0.010 (no flange,
# +-60 mm about the taping line), so that a textbook linear model of the vehicle applies
# (Wickens, "Fundamentals of Rail Vehicle Dynamics", Swets & Zeitlinger 2003, ch. 2 and 4).
# tests/tests/corail_independent_linear.rs compares the engine's linearisation of this model,
# mode by mode and in its linear critical speed, with such a model written out by hand.
#
# The conicity 0.010 is the equivalent conicity of the Corail's own S1002/54E1 1:20 pair quoted
# in docs/models.md ("the paper's own conicity (~ 0.010, its Table 2)"): Touati et al. 2018,
# Table 2 (validation/data/seed/table2_conicity.csv), tan gamma_e = 0.0095-0.0102 for lateral
# amplitudes of 1-3 mm.
#
# The vehicle (as models/corail.yaml): the Corail of Touati et al. 2018 (M. Touati,
# N. Lamdouar, A. Bouyahyaoui (2018), "Railway vehicle response under random irregularities on
# a tangent track -- nonlinear 3D multi-body modelling", IJMET 9(7):944-956, sections 3-4).
#
# Degrees of freedom (Touati et al. 2018, section 3.2): car body and both bogie frames in lateral, vertical,
# roll, pitch and yaw (3 x 5); four wheelsets in lateral, roll and yaw with the vertical
# following the track (4 x 3) = 27.
#
# Where the numbers come from (full citations in docs/sources.md):
# - wheelsets: the paper's Table 1 (mass, inertias, r0 = 0.445 m) -- docs/sources.md [Touati 2018];
# - the Y 32's frame mass and inertias, suspension rates, heights and spacings are not public
#   (docs/sources.md [Corail public data]): they are substituted by Manchester Benchmark
#   Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for rail vehicle simulation, Vehicle
#   System Dynamics 30(3-4):295-313, Table 1, from public transcriptions not checked against
#   the paper -- docs/sources.md [Iwnicki 1998]);
# - car body: MBV1 (32 t), consistent with the Corail's 42 t tare (42 t less two MBV1 bogies
#   leaves 29.5 t for the body; docs/sources.md [Iwnicki 1998]).
#
# Track and run: as models/corail.yaml (a synthetic German low-disturbance track, seed 1, band
# 3-70 m; 114 km/h). The stability analysis (`engine stability`) uses the ideal track. The
# post-processing section of models/corail.yaml (the paper's PSD peaks, measured on S1002
# wheels) is left out: it does not describe this wheel.
# Frames and signs: NOTATION.md (x forward, y left, z up).
name: corail_cone
description: >
  The SNCF Corail coach of models/corail.yaml (27 DOF, Y 32 bogies) on pure coned wheels of
  conicity 0.010 (no flange) on 54E1 rails 1:20 with Kalker's linear creep theory: the same
  vehicle in the form a textbook linear model applies to.
parameters:
  # ---- running
  V: 114 / 3.6             # m/s, the paper's measured run (section 3.3, constant 114 km/h)

  # ---- wheelsets (Touati et al. 2018, Table 1)
  m_w: 2000                # kg
  Iwx: 980                 # kg m^2, roll
  Iwy: 84                  # kg m^2, spin
  Iwz: 980                 # kg m^2, yaw
  r0: 0.445                # m, nominal rolling radius (also the axle height above rail)

  # ---- bogie frame (MBV1 substitute, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998])
  m_f: 2615                # kg
  Ifx: 1722                # kg m^2
  Ify: 1476                # kg m^2
  Ifz: 3067                # kg m^2
  h_f: 0.60                # m, frame CoG above rail

  # ---- car body (MBV1 substitute, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998])
  m_c: 32000               # kg
  Icx: 56800               # kg m^2
  Icy: 1.97e6              # kg m^2
  Icz: 1.97e6              # kg m^2
  h_c: 1.80                # m, car-body CoG above rail

  # ---- longitudinal and lateral geometry
  a: 19.0 / 2              # m, half bogie-centre distance: 19.00 m, Corail Vu 75-78
                           #   (docs/sources.md [Corail public data]) = MBV1
  c: 2.56 / 2              # m, half wheelbase: 2.56 m, Y 30/Y 32 family (unverified) = MBV1
  b1: 1.0                  # m, lateral semi-spacing of the primary suspension (MBV1)
  b2: 1.0                  # m, lateral semi-spacing of the secondary suspension (MBV1)
  h2: 0.8275               # m, secondary suspension height above rail (MBV1)
  h_stop: 0.65             # m, lateral bump-stop height above rail (MBV1)
  h_floor: 1.20            # m, floor height above rail for the comfort points: an assumption
                           #   (typical coach floor height; no Corail value found)

  # ---- primary suspension, per axlebox (MBV1; the doubtful c_x, c_y dampers left out, section 5)
  k1x: 31.391e6            # N/m
  k1y: 3.884e6             # N/m
  k1z: 1.220e6             # N/m
  c1z: 4e3                 # N s/m

  # ---- secondary suspension, per bogie side (MBV1)
  k2x: 160e3               # N/m
  k2y: 160e3               # N/m
  k2z: 430e3               # N/m
  c2y: 32e3                # N s/m
  c2z: 20e3                # N s/m
  k_arb: 940e3             # N m/rad, anti-roll bar; MBV1 does not say per bogie or per
                           #   vehicle: taken per bogie here (section 3 flag)
  stop_play: 0.025         # m, lateral bump-stop free play (MBV1)

  # ---- track and contact (Touati et al. 2018, section 2; EN 13715 wheelset, 1360 mm flange backs)
  gauge: 1.435             # m
  flange_back: 1.360       # m
  friction: 0.4            # wheel-rail friction for the Nadal limit (dry rail, docs/sources.md [Johnson 1985])
  run_in: 50               # m, irregularities faded in ahead of the leading wheelset (the
                           #   engine's default, docs/usage.md)
  section: 1750            # m, the measured section of Touati et al. 2018 (section 3.3)
  track_seed: 1            # random phases of the synthetic track (--set track_seed=7)

speed: V

templates:
  # A Y 32 bogie: frame and two wheelsets, primary suspension per axlebox, wheel-rail contact
  # per wheelset, secondary suspension, anti-roll bar and lateral bump stop to the car body.
  # `x` is the bogie centre's longitudinal position.
  bogie:
    parameters:
      x: 0
    bodies:
      - name: frame
        mass: m_f
        inertia: [Ifx, Ify, Ifz]
        position: [x, 0, h_f]
        free: [y, z, roll, pitch, yaw]
      - name: ws1                 # leading wheelset of the bogie
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x + c, 0, r0]
        free: [y, roll, yaw]
        prescribed: {z: track}
        spin: rolling
      - name: ws2                 # trailing wheelset
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x - c, 0, r0]
        free: [y, roll, yaw]
        prescribed: {z: track}
        spin: rolling
    elements:
      # primary suspension: one three-axis spring-damper per axlebox
      - {name: primary_1l, type: spring_damper, from: {body: ws1, at: [0, b1, 0]},
         to: {body: frame, at: [c, b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_1r, type: spring_damper, from: {body: ws1, at: [0, -b1, 0]},
         to: {body: frame, at: [c, -b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_2l, type: spring_damper, from: {body: ws2, at: [0, b1, 0]},
         to: {body: frame, at: [-c, b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_2r, type: spring_damper, from: {body: ws2, at: [0, -b1, 0]},
         to: {body: frame, at: [-c, -b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      # secondary suspension: flexicoil spring and lateral and vertical dampers per side
      - {name: secondary_l, type: spring_damper,
         from: {body: frame, at: [0, b2, h2 - h_f]},
         to: {body: carbody, at: [x, b2, h2 - h_c]},
         stiffness: [k2x, k2y, k2z], damping: [0, c2y, c2z]}
      - {name: secondary_r, type: spring_damper,
         from: {body: frame, at: [0, -b2, h2 - h_f]},
         to: {body: carbody, at: [x, -b2, h2 - h_c]},
         stiffness: [k2x, k2y, k2z], damping: [0, c2y, c2z]}
      - {name: anti_roll, type: torsion, from: frame, to: carbody, axis: roll, stiffness: k_arb}
      # lateral bump stop: 25 mm free play, then MBV1's force table (compression beyond the
      # play [m], force [N]: 600 N at 30 mm ... 230 kN at 65 mm)
      - {name: lateral_stop, type: bump_stop, direction: y, clearance: stop_play,
         from: {body: frame, at: [0, 0, h_stop - h_f]},
         to: {body: carbody, at: [x, 0, h_stop - h_c]},
         table: [[0.005, 600], [0.010, 1760], [0.015, 3730], [0.020, 6870], [0.025, 11580],
                 [0.030, 17170], [0.035, 29200], [0.040, 230000]]}
      # wheel-rail contact: pure cones of conicity lambda (the one change from models/corail.yaml;
      # Touati et al. 2018, section 2, for the rest) on 54E1 inclined 1:20, Kalker linear creep,
      # wheelset vertical following the track with the loads from its vertical equilibrium; a
      # cone has no flange, so no derailment quotient is checked
      - {name: contact1, type: wheel_rail, wheelset: ws1, wheel: cone(0.010), rail: 54E1,
         inclination: "1:20", gauge: gauge, flange_back: flange_back, radius: r0,
         creep: kalker_linear, friction: friction, normal: track, derailment: none}
      - {name: contact2, type: wheel_rail, wheelset: ws2, wheel: cone(0.010), rail: 54E1,
         inclination: "1:20", gauge: gauge, flange_back: flange_back, radius: r0,
         creep: kalker_linear, friction: friction, normal: track, derailment: none}

bodies:
  - name: carbody
    mass: m_c
    inertia: [Icx, Icy, Icz]
    position: [0, 0, h_c]
    free: [y, z, roll, pitch, yaw]

instances:
  - {name: front, template: bogie, parameters: {x: a}}
  - {name: rear, template: bogie, parameters: {x: -a}}

# The paper's sensors (section 3.3): the leading wheelset (left axlebox), the bogie, and the
# compartment in the middle of the car body; plus the floor points above the bogie centres
# (EN 12299 measuring positions) and the wheel forces for running safety.
outputs:
  - {name: ws_ay, body: front.ws1, quantity: acceleration, direction: y, at: [0, b1, 0]}
  - {name: bogie_ay, body: front.frame, quantity: acceleration, direction: y}
  - {name: bogie_az, body: front.frame, quantity: acceleration, direction: z}
  - {name: floor_centre_ay, body: carbody, quantity: acceleration, direction: y, at: [0, 0, h_floor - h_c]}
  - {name: floor_centre_az, body: carbody, quantity: acceleration, direction: z, at: [0, 0, h_floor - h_c]}
  - {name: floor_front_ay, body: carbody, quantity: acceleration, direction: y, at: [a, 0, h_floor - h_c]}
  - {name: floor_front_az, body: carbody, quantity: acceleration, direction: z, at: [a, 0, h_floor - h_c]}
  - {name: floor_rear_ay, body: carbody, quantity: acceleration, direction: y, at: [-a, 0, h_floor - h_c]}
  - {name: floor_rear_az, body: carbody, quantity: acceleration, direction: z, at: [-a, 0, h_floor - h_c]}
  - {body: front.ws1, quantity: displacement, direction: y}
  - {body: front.frame, quantity: displacement, direction: y}
  - {body: carbody, quantity: displacement, direction: y}
  - {body: carbody, quantity: displacement, direction: z}
  - {element: front.contact1, channel: y_rel}
  - {element: front.contact1, channel: left.Y}
  - {element: front.contact1, channel: left.N}
  - {element: front.contact1, channel: right.Y}
  - {element: front.contact1, channel: right.N}
  - {element: front.contact2, channel: left.Y}
  - {element: front.contact2, channel: left.N}
  - {element: front.contact2, channel: right.Y}
  - {element: front.contact2, channel: right.N}
  - {element: rear.contact1, channel: left.Y}
  - {element: rear.contact1, channel: left.N}
  - {element: rear.contact1, channel: right.Y}
  - {element: rear.contact1, channel: right.N}
  - {element: rear.contact2, channel: left.Y}
  - {element: rear.contact2, channel: left.N}
  - {element: rear.contact2, channel: right.Y}
  - {element: rear.contact2, channel: right.N}

track:
  spectrum: german-low     # ORE B176 / DB low-disturbance spectrum (track::spectra); synthetic
  seed: track_seed
  # m: the run-in, the paper's 1750 m under every wheelset, the car's length (twice), and the
  # record's 20 m end taper
  length: run_in + section + 4 * (a + c) + 20 + 1
  dx: 0.25                 # m, EN 13848-1 sampling step
  band: [3, 70]            # m, the paper's filter band (section 3.1)
  start: a + c + 0.5       # m: the rear wheelset starts on the record
  run_in: run_in           # the vehicle starts on the ideal track; analyses begin after it

simulation:
  # s: until the rear wheelset has run the paper's 1750 m after the run-in (57.5 s); the
  # analyses leave out the first (2 (a + c) + run_in) / V = 2.3 s
  duration: (run_in + 2 * (a + c) + section) / V
  output_rate: 200
  # DOPRI5 (explicit) at rtol 1e-4: its analyses as close to a BDF rtol-1e-7 reference as
  # BDF's at rtol 1e-5 (PSD band power within 0.9 % in each of 19 runs, W_z 0.02 %, N_MV
  # 0.2 %; README, performance), ~160x faster than real time against BDF's ~80x. The model is
  # only mildly stiff (spectral radius ~1.1e3 1/s: the wheelset roll modes on the contact
  # stiffness, 170-180 Hz), so the explicit steps (~26 700) are few; BDF, whose steps these
  # modes limit at any tolerance, needs ~80 000. Stiffer variants of this model (flange
  # running, stiffer contact) may be faster with --integrator bdf --rtol 1e-5 --atol 1e-6.
  # Faster, less accurate: --integrator gen-alpha --rtol 1e-3 --atol 1e-4, ~230x, PSD band
  # power usually within 3 %, in about 1 run in 10 up to 9 %.
  integrator: dopri5
  rtol: 1e-4
  atol: 1e-5               # 10 µm, 10 µrad (the accuracy of the analyses above is measured)
