# Regression hover (bags/README.md): servo in from the pilot's hover 2 m from the pole to the
# paper's 1.2 m stand-off at 1 m height and hold. Times: seconds after enable.
frame_id: pole
settle_s: 2.0
ready_timeout_s: 30.0
end_s: 24.0
steps:
  - {t: 0.0, x: -1.2, y: 0.0, z: 1.0, label: hover}
