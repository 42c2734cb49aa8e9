# Regression lost-vision episode (bags/README.md): hover at 1.2 m; the recording script
# blanks the camera for 1.5 s at about 12 s after enable (sil_simulator fault blank_camera).
frame_id: pole
settle_s: 2.0
ready_timeout_s: 30.0
end_s: 22.0
steps:
  - {t: 0.0, x: -1.2, y: 0.0, z: 1.0, label: hover}
