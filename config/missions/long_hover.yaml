# The long flight (scripts/long_flight): servo in to the 1.2 m stand-off and hold
# for 30 minutes, to check that memory, rates and latency do not drift. Frame and times as in
# demo.yaml; end_s is overridden by long_flight's duration.
frame_id: pole
settle_s: 3.0
ready_timeout_s: 30.0
end_s: 1815.0
steps:
  - {t: 0.0, x: -1.2, y: 0.0, z: 1.0, label: servo_in}
  - {t: 15.0, x: -1.2, y: 0.0, z: 1.0, label: hold}
