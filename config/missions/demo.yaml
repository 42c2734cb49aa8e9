# The demo mission, flown by `rosrun pole_quad mission` (launch/sim.launch with
# mission:=true, or `make demo`). The vehicle starts in the RC pilot's hover about 2 m from the
# pole; times are seconds after external control is enabled; set-points are in the pole frame
# (REP-103: x towards the pole's far side, y left, z up = height above the ground) [m].
# The controller limits the approach speed (max_velocity_mps in pole_controller.yaml), so a
# step of the set-point is flown as a ramp.
frame_id: pole
settle_s: 3.0         # pilot's hover after the stack is ready, before enabling [s]
ready_timeout_s: 30.0 # the stack must track the pole by then [s]
end_s: 46.0           # hand back to the pilot [s after enable]
steps:
  - {t: 0.0, x: -1.2, y: 0.0, z: 1.0, label: servo_in}    # 2 m -> 1.2 m stand-off
  - {t: 16.0, x: -1.2, y: 0.3, z: 1.0, label: side_step}  # 0.3 m along y (left)
  - {t: 26.0, x: -1.2, y: 0.3, z: 1.4, label: climb}      # 0.4 m up the pole
  - {t: 36.0, x: -1.2, y: 0.3, z: 1.4, label: hold}
