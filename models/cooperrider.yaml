# The Cooperrider car as modelled by the open-source DYTSI code: a car body on two bogies
# with two wheelsets each, on tangent track at 40 m/s -- DYTSI's transient case, with DYTSI's
# own contact look-up table, so that this engine and DYTSI can be compared on the same vehicle.
#
# Sources (every number below names one):
# - [X]  DYTSI input validation/data/dytsi/cooperrider_transient_40ms.xml (DYTSI's
#        inputTransient-Cooperrider.xml; docs/sources.md [DYTSI]): geometry,
#        suspension rates, speed, duration, starting values;
# - [M]  DYTSI src/Models/CooperriderOrthogonalModel.cpp (commit 8c3d600): masses, inertias,
#        attachment points of the springs and dampers, mu, G;
# - [W]  DYTSI src/GeneralModel/WheelSetComponent.cpp: the wheelset's degrees of freedom and
#        its contact model (tabulated normal force with Hertzian correction, creep law);
# - [T]  DYTSI's contact table validation/data/dytsi/RSGEO_1o40.dat (data file unchanged,
#        LGPL-3.0; its reader and the column meanings: engine/src/contact/dytsi.rs).
# DYTSI (D. Bigoni, DTU) is LGPL-3.0; only numbers are taken from it, no code.
#
# Degrees of freedom, as DYTSI's CooperriderOrthogonalModel has them: car body and both bogie
# frames in lateral, vertical, roll, pitch and yaw (DYTSI's Y, Z, PHI, CHI, PSI); wheelsets in
# lateral, vertical, roll, pitch and yaw (Y, Z, PHI, BETA, PSI) with elastic normal contact
# (DYTSI's wheelset Z and PHI are free and the normal force is Hertzian, [W]) = 35. A
# wheelset's pitch is its spin perturbation, the angle it turns beyond the nominal spin
# V / r_tab0: the longitudinal creep forces drive it, and its rate enters the longitudinal
# creepages, as DYTSI's first-order BETA equation (I_y dBETA/dt = creep torque, [W]); the
# primary suspension sits on the axle boxes and does not see it.
# What differs from DYTSI and why:
# - Gravity 9.81 m/s^2 for every body ([M]); DYTSI's wheelset source defines g = 9.82 ([W]),
#   0.1 % of a wheelset's weight.
# - The gyroscopic moments of the spinning wheelset: DYTSI writes the roll moment with
#   (I_y - I_z) Omega dPSI/dt; the engine uses I_y Omega dPSI/dt (Resal frame, NOTATION.md).
#   The validation case dytsi.cooperrider_transient_40ms compares the two codes' transients.
# - The normal direction: DYTSI turns the tabulated contact angle by the wheelset's roll
#   (delta +- phi); the engine uses the tabulated angle (roll is ~1e-4 rad here).
# - The table is interpolated by monotone cubic Hermite (PCHIP) on its 10 um grid; DYTSI uses
#   GSL cubic splines ("cspline", [X]) on the same grid.
# - Frames and signs: NOTATION.md (x forward, y left, z up), as DYTSI's.
name: cooperrider
description: >
  The Cooperrider car as modelled by DYTSI (car body, two bogie frames, four wheelsets; 35 DOF)
  with DYTSI's RSGEO contact table 1o40 and its tabulated contact mechanics, the
  Shen-Hedrick-Elkins saturation at mu = 0.15, 40 m/s on tangent track for 10 s from DYTSI's
  starting values (leading wheelset 0.1 mm, third wheelset 8 mm to the left).

parameters:
  # ---- running [X]
  V: 40.0                  # m/s, <Speed>
  # ---- geometry [X]
  r0: 0.425                # m, nominal wheel radius: the axle height (heights below)
  h1: 0.0762               # m, bogie-frame CoG above the axle
  h2: 1.5584               # m, car-body CoG above the bogie-frame CoG
  a: 0.75                  # m, half contact distance (primary lateral springs at +-a)
  l1: 0.30                 # m, lateral offsets of the suspension points ([M]: a+l1, a+l1+l2, ...)
  l2: 0.30
  l3: 0.30
  v1: 0.6488               # m, vertical offsets of the spring points ([M])
  v2: 0.30
  v4: 0.3096
  u1: 7.5                  # m, half bogie-centre distance
  u2: 1.074                # m, half wheelbase
  x1: 0.349                # m, longitudinal offset of the primary longitudinal springs' frame point ([M])
  s1: 0.62                 # m, lateral offset of the primary vertical and longitudinal springs
  s2: 0.6584               # m, height of the secondary lateral springs above the frame CoG
  s3: 0.68                 # m, lateral offset of the secondary vertical springs
  s4: 0.759                # m, longitudinal offset of the yaw springs' car-body point
  # ---- primary suspension, per axlebox [X] (D3 = D4 = D5 = 0: no primary dampers)
  k1: 1823000.0            # N/m, lateral
  k2: 3646000.0            # N/m, longitudinal
  k3: 3646000.0            # N/m, vertical
  # ---- secondary suspension, per bogie side [X]
  k4: 182300.0             # N/m, lateral
  D2: 29200.0              # N s/m, lateral damper
  k5: 333300.0             # N/m, vertical
  D1: 20000.0              # N s/m, vertical damper
  k6: 903350.0             # N/m, longitudinal "yaw" spring
  D6: 166669.0             # N s/m, longitudinal "yaw" damper
  # ---- masses and inertias [M] (DYTSI: car body "TODO: retrieve real measures")
  m_c: 44388.0             # kg
  Icx: 2.80e5              # kg m^2
  Icy: 5.0e5
  Icz: 5.0e5
  m_f: 2918.9              # kg
  If: 6780.0               # kg m^2, Ix = Iy = Iz of the frame
  m_w: 1022.0              # kg
  Iwx: 678.0               # kg m^2, roll
  Iwy: 80.0                # kg m^2, spin
  Iwz: 678.0               # kg m^2, yaw
  # ---- contact [M], [T]
  r_tab0: 0.4248829        # m, rolling radius of the table at y = 0 [T]: DYTSI's Omega_0 = V/r0
                           #   takes r0 from the table ([W]), so the centred wheelset has no
                           #   longitudinal creepage
  mu: 0.15                 # friction coefficient [M]
  G_dytsi: 2.1e11 / (2 * (1 - 0.27))   # Pa, DYTSI's shear modulus [M], 1.438e11 Pa. Its formula
                           #   has 1 - nu where E/(2(1 + nu)) = 8.27e10 Pa is the usual value
                           #   (docs/sources.md [DYTSI]). Used DELIBERATELY so
                           #   that the creep forces are DYTSI's: with the tabulated C11..C23
                           #   they scale with G, so this model's creep coefficients are 1.74x
                           #   those of a steel contact with the same ellipse.
  nu: 0.27                 # Poisson's ratio implied by DYTSI's formula [M] (the Hertz constant
                           #   and Kalker's coefficients come from the table, not from nu)

gravity: 9.81              # m/s^2 [M] (const double g = 9.81)
speed: V

templates:
  # A bogie: frame and two wheelsets, DYTSI's primary suspension and contact. `x` is the bogie
  # centre, `dir` +1 for the leading bogie and -1 for the trailing one (the yaw springs'
  # car-body points lie at x + dir s4, [M]).
  bogie:
    parameters:
      x: 0
      dir: 1
    bodies:
      - name: frame
        mass: m_f
        inertia: [If, If, If]
        position: [x, 0, r0 + h1]
        free: [y, z, roll, pitch, yaw]
      - name: ws1                 # leading wheelset of the bogie
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x + u2, 0, r0]
        free: [y, z, roll, pitch, yaw]
        spin: V / r_tab0
      - name: ws2                 # trailing wheelset
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x - u2, 0, r0]
        free: [y, z, roll, pitch, yaw]
        spin: V / r_tab0
    elements:
      # primary suspension per axlebox [M]: lateral spring k1 between the wheelset at +-a and
      # the frame at (+-u2, +-(a + l1), -h1); vertical spring k3 at +-s1, frame point v1 above
      # the frame CoG; longitudinal spring k2 at +-s1, frame point at (x1, +-s1, -h1)
      - {name: lat_1l, type: spring_damper, from: {body: ws1, at: [0, a, 0]},
         to: {body: frame, at: [u2, a + l1, -h1]}, stiffness: [0, k1, 0]}
      - {name: lat_1r, type: spring_damper, from: {body: ws1, at: [0, -a, 0]},
         to: {body: frame, at: [u2, -(a + l1), -h1]}, stiffness: [0, k1, 0]}
      - {name: vert_1l, type: spring_damper, from: {body: ws1, at: [0, s1, 0]},
         to: {body: frame, at: [u2, s1, v1]}, stiffness: [0, 0, k3]}
      - {name: vert_1r, type: spring_damper, from: {body: ws1, at: [0, -s1, 0]},
         to: {body: frame, at: [u2, -s1, v1]}, stiffness: [0, 0, k3]}
      - {name: long_1l, type: spring_damper, from: {body: ws1, at: [0, s1, 0]},
         to: {body: frame, at: [x1, s1, -h1]}, stiffness: [k2, 0, 0]}
      - {name: long_1r, type: spring_damper, from: {body: ws1, at: [0, -s1, 0]},
         to: {body: frame, at: [x1, -s1, -h1]}, stiffness: [k2, 0, 0]}
      - {name: lat_2l, type: spring_damper, from: {body: ws2, at: [0, a, 0]},
         to: {body: frame, at: [-u2, a + l1, -h1]}, stiffness: [0, k1, 0]}
      - {name: lat_2r, type: spring_damper, from: {body: ws2, at: [0, -a, 0]},
         to: {body: frame, at: [-u2, -(a + l1), -h1]}, stiffness: [0, k1, 0]}
      - {name: vert_2l, type: spring_damper, from: {body: ws2, at: [0, s1, 0]},
         to: {body: frame, at: [-u2, s1, v1]}, stiffness: [0, 0, k3]}
      - {name: vert_2r, type: spring_damper, from: {body: ws2, at: [0, -s1, 0]},
         to: {body: frame, at: [-u2, -s1, v1]}, stiffness: [0, 0, k3]}
      - {name: long_2l, type: spring_damper, from: {body: ws2, at: [0, s1, 0]},
         to: {body: frame, at: [-x1, s1, -h1]}, stiffness: [k2, 0, 0]}
      - {name: long_2r, type: spring_damper, from: {body: ws2, at: [0, -s1, 0]},
         to: {body: frame, at: [-x1, -s1, -h1]}, stiffness: [k2, 0, 0]}
      # secondary suspension per side [M]: lateral spring k4 and damper D2 between the frame at
      # (0, +-(a + l1 + l2), s2) and the car body at (x, +-(a + l1 + l2 + l3), -(h2 - s2));
      # vertical spring k5 and damper D1 at +-s3 (frame point v1 + v2 above its CoG, car-body
      # point v4 below its CoG); longitudinal yaw spring k6 and damper D6 at +-(a + l1 + l2 +
      # l3/2) at the frame's CoG height
      - {name: sec_lat_l, type: spring_damper, from: {body: frame, at: [0, a + l1 + l2, s2]},
         to: {body: carbody, at: [x, a + l1 + l2 + l3, -(h2 - s2)]},
         stiffness: [0, k4, 0], damping: [0, D2, 0]}
      - {name: sec_lat_r, type: spring_damper, from: {body: frame, at: [0, -(a + l1 + l2), s2]},
         to: {body: carbody, at: [x, -(a + l1 + l2 + l3), -(h2 - s2)]},
         stiffness: [0, k4, 0], damping: [0, D2, 0]}
      - {name: sec_vert_l, type: spring_damper, from: {body: frame, at: [0, s3, v1 + v2]},
         to: {body: carbody, at: [x, s3, -v4]}, stiffness: [0, 0, k5], damping: [0, 0, D1]}
      - {name: sec_vert_r, type: spring_damper, from: {body: frame, at: [0, -s3, v1 + v2]},
         to: {body: carbody, at: [x, -s3, -v4]}, stiffness: [0, 0, k5], damping: [0, 0, D1]}
      - {name: yaw_l, type: spring_damper, from: {body: frame, at: [0, a + l1 + l2 + l3 / 2, 0]},
         to: {body: carbody, at: [x + dir * s4, a + l1 + l2 + l3 / 2, -h2]},
         stiffness: [k6, 0, 0], damping: [D6, 0, 0]}
      - {name: yaw_r, type: spring_damper, from: {body: frame, at: [0, -(a + l1 + l2 + l3 / 2), 0]},
         to: {body: carbody, at: [x + dir * s4, -(a + l1 + l2 + l3 / 2), -h2]},
         stiffness: [k6, 0, 0], damping: [D6, 0, 0]}
      # wheel-rail contact with DYTSI's table [T] and contact model [W]: normal force
      # N0 (1 + dq/q0)^(3/2) around the tabulated state, ellipse and C11, C22, C23 from the
      # table, creep forces -G a b C11 xi_x, -G a b (C22 xi_y + sqrt(ab) C23 spin) saturated by
      # the cubic of Shen, Hedrick & Elkins (DYTSI's SHE), no spin moment; G and mu as DYTSI.
      # No Y/Q stop (DYTSI has none); the run stops when |y| leaves the table (DYTSI's
      # derailment test |Y| > 0.017 m).
      - {name: contact1, type: wheel_rail, wheelset: ws1,
         contact_table: ../validation/data/dytsi/RSGEO_1o40.dat,
         creep: shen_hedrick_elkins, friction: mu, normal: elastic,
         shear: G_dytsi, poisson: nu, derailment: none}
      - {name: contact2, type: wheel_rail, wheelset: ws2,
         contact_table: ../validation/data/dytsi/RSGEO_1o40.dat,
         creep: shen_hedrick_elkins, friction: mu, normal: elastic,
         shear: G_dytsi, poisson: nu, derailment: none}

bodies:
  - name: carbody
    mass: m_c
    inertia: [Icx, Icy, Icz]
    position: [0, 0, r0 + h1 + h2]
    free: [y, z, roll, pitch, yaw]

instances:
  - {name: front, template: bogie, parameters: {x: u1, dir: 1}}
  - {name: rear, template: bogie, parameters: {x: -u1, dir: -1}}

# DYTSI's starting values [X]: every coordinate is given, all zero except the leading
# wheelset of the leading bogie (LLWheelSetValues Y = 0.0001 m) and the leading wheelset of the
# trailing bogie (TLWheelSetValues Y = 0.008 m). Here they are offsets from the static
# equilibrium (DYTSI starts from its statically loaded springs); listing every coordinate holds
# all of them, so that nothing else settles to the two offsets (the engine lets coordinates
# that are not listed settle statically) and the run starts where DYTSI's does.
initial:
  carbody.y: 0
  carbody.z: 0
  carbody.roll: 0
  carbody.pitch: 0
  carbody.yaw: 0
  front.frame.y: 0
  front.frame.z: 0
  front.frame.roll: 0
  front.frame.pitch: 0
  front.frame.yaw: 0
  front.ws1.y: 0.0001
  front.ws1.z: 0
  front.ws1.roll: 0
  front.ws1.pitch: 0
  front.ws1.yaw: 0
  front.ws2.y: 0
  front.ws2.z: 0
  front.ws2.roll: 0
  front.ws2.pitch: 0
  front.ws2.yaw: 0
  rear.frame.y: 0
  rear.frame.z: 0
  rear.frame.roll: 0
  rear.frame.pitch: 0
  rear.frame.yaw: 0
  rear.ws1.y: 0.008
  rear.ws1.z: 0
  rear.ws1.roll: 0
  rear.ws1.pitch: 0
  rear.ws1.yaw: 0
  rear.ws2.y: 0
  rear.ws2.z: 0
  rear.ws2.roll: 0
  rear.ws2.pitch: 0
  rear.ws2.yaw: 0

simulation:
  duration: 10             # s, <TSpan> 0 ... 10 [X]
  output_rate: 100         # Hz, <StoreFrequency> 0.01 s [X]
  integrator: bdf          # [X] <Solver Name="bdf">
  rtol: 1e-6               # [X] <RelPrecision>
  atol: 1e-8               # [X] <AbsPrecision>

outputs:
  - {body: front.ws1, quantity: displacement, direction: y}
  - {body: front.ws2, quantity: displacement, direction: y}
  - {body: rear.ws1, quantity: displacement, direction: y}
  - {body: rear.ws2, quantity: displacement, direction: y}
  - {body: front.frame, quantity: displacement, direction: y}
  - {body: rear.frame, quantity: displacement, direction: y}
  - {body: carbody, quantity: displacement, direction: y}
  - {body: front.ws1, quantity: displacement, direction: yaw}
  - {body: front.ws2, quantity: displacement, direction: yaw}
  - {body: rear.ws1, quantity: displacement, direction: yaw}
  - {body: rear.ws2, quantity: displacement, direction: yaw}
  - {body: front.frame, quantity: displacement, direction: yaw}
  - {body: rear.frame, quantity: displacement, direction: yaw}
  - {body: carbody, quantity: displacement, direction: yaw}
  - {element: front.contact1, channel: left.N}
  - {element: front.contact1, channel: right.N}
  - {element: rear.contact1, channel: left.N}
  - {element: rear.contact1, channel: right.N}
  - {element: rear.contact1, channel: left.Fy}
  - {element: rear.contact1, channel: left.gamma}
