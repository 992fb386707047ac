# The gyroscopic couple of a spinning wheelset: a wheelset (the MBV1 wheelset's mass and
# inertias) spinning at Omega = 100 rad/s about its axle, yawed at a constant rate r
# (prescribed yaw r t) and free in roll against a roll spring k_roll with a damper to the
# ground: 1 degree of freedom. Its angular momentum I_y Omega along the axle turns with the yaw;
# the moment that turns it (Resal's theorem) is I_y Omega r about the roll axis, which the roll
# spring takes in the steady state: phi = I_y Omega r / k_roll (NOTATION.md, spinning bodies).
# The validation case kinematics.gyroscopic.resal compares the steady roll with that.
#
# Parameters: the wheelset of Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Vehicle
# System Dynamics 30(3-4):295-313, Table 1; docs/sources.md [Iwnicki 1998]); spin, yaw rate,
# roll spring and damper chosen.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: gyroscope
description: >
  A wheelset (1813 kg, I_y = 112 kg m^2) spinning at 100 rad/s and yawed at 0.1 rad/s, free in
  roll against a 1 MN m/rad roll spring: the gyroscopic couple I_y Omega r.

parameters:
  m_w: 1813                 # kg, MBV1 wheelset
  Iwx: 1120                 # kg m^2, MBV1 wheelset roll inertia
  Iwy: 112                  # kg m^2, MBV1 wheelset spin inertia
  Iwz: 1120                 # kg m^2, MBV1 wheelset yaw inertia
  Omega: 100                # rad/s, spin (about 160 km/h on 0.46 m wheels)
  r_yaw: 0.1                # rad/s, prescribed yaw rate
  k_roll: 1e6               # N m/rad, roll spring to the ground
  c_roll: 3e4               # N m s/rad, roll damper (damping ratio about 0.45)

bodies:
  - name: ws
    mass: m_w
    inertia: [Iwx, Iwy, Iwz]
    position: [0, 0, 0.46]
    free: [roll]
    prescribed: {yaw: r_yaw * t}
    spin: Omega

elements:
  - {name: roll_spring, type: torsion, from: ground, to: ws, axis: roll, stiffness: k_roll,
     damping: c_roll}

outputs:
  - {body: ws, quantity: displacement, direction: roll}
  - {body: ws, quantity: displacement, direction: yaw}

simulation:
  duration: 3
  output_rate: 100
  integrator: bdf
  rtol: 1e-9
  atol: 1e-12
