<?xml version="1.0"?>
<!--
  Quarter car (the same model as quarter_car.yaml) as URDF: the bodies and their free
  coordinates here, the suspension, outputs and settings in the side file
  quarter_car.urdf.yaml (convention: docs/dsl.md, section URDF).

  Masses: Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for rail
  vehicle simulation, Vehicle System Dynamics 30(3-4):295-313), as transcribed in
  DanielCanteroNTNU/TTB-2D TrainProp_Manchester_BenchMark.m (docs/sources.md [TTB-2D]): a
  quarter of the 32000 kg car body, half of the 2615 kg bogie frame. Heights: Iwnicki's Table 1
  via the public MATLAB transcription (docs/sources.md [Iwnicki 1998]; car-body CoG 1.80 m,
  bogie CoG 0.60 m above rail).
  The root link is the track frame (NOTATION.md: x forward, y left, z up); a prismatic joint
  along z frees each body's bounce.
-->
<robot name="quarter_car">
  <link name="track"/>

  <!-- car-body quarter: 32000 kg / 4 -->
  <link name="sprung">
    <inertial>
      <mass value="8000"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="sprung_bounce" type="prismatic">
    <origin xyz="0 0 1.80"/>
    <parent link="track"/>
    <child link="sprung"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- half bogie frame: 2615 kg / 2 -->
  <link name="unsprung">
    <inertial>
      <mass value="1307.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="unsprung_bounce" type="prismatic">
    <origin xyz="0 0 0.60"/>
    <parent link="track"/>
    <child link="unsprung"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
