# the paper's sensors: accelerations of the leading wheelset, the front bogie and the car
# body's middle compartment (section 3.3)
channels: [ws_ay, bogie_ay, bogie_az, floor_centre_ay, floor_centre_az]
lowpass_hz: 10           # the paper's low-pass before its PSDs (section 4)
peak_min_hz: 0.5         # the paper ignores the lowest, curve-induced peak; the 3-70 m band
                         #   starts at V/70 m = 0.45 Hz at 114 km/h
psd: {segment_s: 10, overlap: 0.5, window: hann, detrend: linear}   # Welch: 0.1 Hz resolution
plots:
  - {title: "Wheelset lateral acceleration (Touati et al. 2018, figures 28-29)", file: wheelset_lateral, channels: [ws_ay]}
  - {title: "Bogie lateral acceleration (Touati et al. 2018, figures 30-31)", file: bogie_lateral, channels: [bogie_ay]}
  - {title: "Car-body lateral acceleration (Touati et al. 2018, figures 31-32)", file: carbody_lateral, channels: [floor_centre_ay]}
  - {title: "Bogie vertical acceleration (Touati et al. 2018, section 4.2.1)", file: bogie_vertical, channels: [bogie_az]}
  - {title: "Car-body vertical acceleration (Touati et al. 2018, section 4.2.2)", file: carbody_vertical, channels: [floor_centre_az]}
time_plots:
  - {title: "Leading wheelset and bogie lateral displacement", file: lateral, channels: [front.ws1.y, front.frame.y, carbody.y]}
  - {title: "Leading wheelset lateral displacement relative to the track", file: ws_y_rel, channels: [front.contact1.y_rel]}
  - {title: "Leading wheelset wheel loads", file: ws_loads, channels: [front.contact1.left.N, front.contact1.right.N]}
comfort:                 # EN 12299 floor points: centre and above the bogie centres
  - {name: floor centre, y: floor_centre_ay, z: floor_centre_az}
  - {name: floor front, y: floor_front_ay, z: floor_front_az}
  - {name: floor rear, y: floor_rear_ay, z: floor_rear_az}
safety:
  speed: 1e300
  settings: {step_m: 1e-300}
  axles:
    - {name: front.ws1, y_left: front.contact1.left.Y, q_left: front.contact1.left.N, y_right: front.contact1.right.Y, q_right: front.contact1.right.N}
    - {name: front.ws2, y_left: front.contact2.left.Y, q_left: front.contact2.left.N, y_right: front.contact2.right.Y, q_right: front.contact2.right.N}
    - {name: rear.ws1, y_left: rear.contact1.left.Y, q_left: rear.contact1.left.N, y_right: rear.contact1.right.Y, q_right: rear.contact1.right.N}
    - {name: rear.ws2, y_left: rear.contact2.left.Y, q_left: rear.contact2.left.N, y_right: rear.contact2.right.Y, q_right: rear.contact2.right.N}
# the paper's PSD peaks (section 4, figures 28-32; docs/sources.md [Touati 2018])
references:
  - {label: wheelset lateral, channel: ws_ay, values: {"model (Touati et al. 2018)": 4.38, "measurement (Touati et al. 2018)": 4.93},
     source: "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7), section 4 (figures 28-32)"}
  - {label: bogie lateral, channel: bogie_ay, values: {"model (Touati et al. 2018)": 4.30, "measurement (Touati et al. 2018)": 4.67},
     source: "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7), section 4 (figures 28-32)"}
  - {label: bogie vertical, channel: bogie_az, values: {"model (Touati et al. 2018)": 4.30, "measurement (Touati et al. 2018)": 4.78},
     source: "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7), section 4 (figures 28-32)"}
  - {label: car-body vertical, channel: floor_centre_az, values: {"model (Touati et al. 2018)": 1.10, "measurement (Touati et al. 2018)": 1.26},
     source: "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7), section 4 (figures 28-32)"}
report_notes:
  - "Suspension, frame and car-body data are the documented Manchester Benchmark Vehicle 1
    substitutes (Iwnicki 1998, Table 1, as transcribed; docs/sources.md): no Y 32 data are
    public. Modes set by the suspension (bogie bounce near 7.5 Hz, car-body bounce near
    1.1 Hz, estimated from those values) follow from those substitutes, not from the Y 32."
  - "The track is synthetic (German low-disturbance spectrum, seed 1, 3-70 m), not the
    recording of Casablanca-Settat km 53+250 to 55+000 of Touati et al. 2018, which is not available: the
    excitation has the right kind of spectrum but not the measured one."
  - "Touati et al. 2018 do not say at which speed their model PSDs were computed (their Table 1 gives
    160 km/h, the measured run is at 114 km/h); this model runs at 114 km/h."
  - "Kalker's linear creep law without saturation, as in Touati et al. 2018; the contact geometry is
    the full nonlinear S1002/54E1 1:20 table (tread and flange), not a constant conicity."
  - "No yaw dampers (none documented for the 114/160 km/h Corail); the floor points for
    comfort are at an assumed 1.20 m above rail."
