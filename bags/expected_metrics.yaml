%YAML:1.0
# Expected metrics of the regression bags (bags/README.md), checked by
# test/rostest/replay_regression.test after replay_flight (+ --retrack for images_100hz) and
# evaluate_flight --interval t0 t1 (seconds from the bag's first message). value: the
# replay's figure when the bag was recorded; tolerance: 3 standard deviations of that
# figure over three SIL hover flights at 100 Hz (seeds 1-3), as a fraction of the value
# (at least 10 %), 2 ms for the Vicon offset; the replay itself is bit-identical run to run.
# Values re-computed by replaying the same bags when config/horizontal_ekf.yaml's
# attitude_random_walk went from 0.001 to 0.05 (NEES 7-35 -> 3.9-13); the NEES tolerances
# kept their fraction of the value, the others their absolute size.
bags:
  - { name: hover_30hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.0180689, tolerance: 0.00708 },
      { key: "table1.y", value: 0.00165613, tolerance: 0.000302 },
      { key: "table1.z", value: 0.00704431, tolerance: 0.000843 },
      { key: "table1.vx", value: 0.0718763, tolerance: 0.0408 },
      { key: "table1.vy", value: 0.0269682, tolerance: 0.00623 },
      { key: "table1.vz", value: 0.0366437, tolerance: 0.0055 },
      { key: "table1.roll", value: 0.087433, tolerance: 0.00912 },
      { key: "table1.pitch", value: 0.452916, tolerance: 0.287 },
      { key: "consistency.horizontal_nees_mean", value: 7.58523, tolerance: 4.4 },
      { key: "table2.x", value: 0.0666161, tolerance: 0.042 },
      { key: "table2.y", value: 0.00917132, tolerance: 0.00807 },
      { key: "table2.z", value: 0.00886954, tolerance: 0.0122 },
      { key: "alignment.time_offset", value: 13.1201, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_60hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.0100764, tolerance: 0.00396 },
      { key: "table1.y", value: 0.00118198, tolerance: 0.000219 },
      { key: "table1.z", value: 0.00687487, tolerance: 0.000823 },
      { key: "table1.vx", value: 0.0477933, tolerance: 0.0269 },
      { key: "table1.vy", value: 0.0189077, tolerance: 0.00453 },
      { key: "table1.vz", value: 0.0364287, tolerance: 0.00544 },
      { key: "table1.roll", value: 0.0999094, tolerance: 0.0236 },
      { key: "table1.pitch", value: 0.363883, tolerance: 0.208 },
      { key: "consistency.horizontal_nees_mean", value: 5.17952, tolerance: 3 },
      { key: "table2.x", value: 0.040149, tolerance: 0.0253 },
      { key: "table2.y", value: 0.00786168, tolerance: 0.00691 },
      { key: "table2.z", value: 0.0091105, tolerance: 0.0125 },
      { key: "alignment.time_offset", value: 16.9729, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_100hz, retrack: 0, t0: 15, t1: 28, metrics: [
      { key: "table1.x", value: 0.00657572, tolerance: 0.00257 },
      { key: "table1.y", value: 0.00115894, tolerance: 0.000208 },
      { key: "table1.z", value: 0.00638516, tolerance: 0.000766 },
      { key: "table1.vx", value: 0.0341652, tolerance: 0.0191 },
      { key: "table1.vy", value: 0.0155698, tolerance: 0.00358 },
      { key: "table1.vz", value: 0.0333482, tolerance: 0.005 },
      { key: "table1.roll", value: 0.0776387, tolerance: 0.00821 },
      { key: "table1.pitch", value: 0.262732, tolerance: 0.148 },
      { key: "consistency.horizontal_nees_mean", value: 3.87778, tolerance: 2.25 },
      { key: "table2.x", value: 0.0286271, tolerance: 0.018 },
      { key: "table2.y", value: 0.00691106, tolerance: 0.00608 },
      { key: "table2.z", value: 0.0109931, tolerance: 0.0151 },
      { key: "alignment.time_offset", value: 11.7046, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: demo_mission, retrack: 0, t0: 5, t1: 50, metrics: [
      { key: "table1.x", value: 0.016372, tolerance: 0.0064 },
      { key: "table1.y", value: 0.00338261, tolerance: 0.00061 },
      { key: "table1.z", value: 0.00710745, tolerance: 0.000853 },
      { key: "table1.vx", value: 0.056193, tolerance: 0.0315 },
      { key: "table1.vy", value: 0.0192352, tolerance: 0.00443 },
      { key: "table1.vz", value: 0.0354425, tolerance: 0.00532 },
      { key: "table1.roll", value: 0.181069, tolerance: 0.0185 },
      { key: "table1.pitch", value: 0.810423, tolerance: 0.447 },
      { key: "consistency.horizontal_nees_mean", value: 13.1783, tolerance: 7.63 },
      { key: "table2.x", value: 0.198483, tolerance: 0.125 },
      { key: "table2.y", value: 0.0590443, tolerance: 0.052 },
      { key: "table2.z", value: 0.0522232, tolerance: 0.0715 },
      { key: "alignment.time_offset", value: 13.5833, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.00490415, tolerance: 0.02 } ] }
  - { name: lost_vision, retrack: 0, t0: 5, t1: 26, metrics: [
      { key: "table1.x", value: 0.0231178, tolerance: 0.00902 },
      { key: "table1.y", value: 0.0122156, tolerance: 0.00192 },
      { key: "table1.z", value: 0.00794079, tolerance: 0.000953 },
      { key: "table1.vx", value: 0.0857281, tolerance: 0.048 },
      { key: "table1.vy", value: 0.0335976, tolerance: 0.00717 },
      { key: "table1.vz", value: 0.0356566, tolerance: 0.00535 },
      { key: "table1.roll", value: 0.259408, tolerance: 0.0237 },
      { key: "table1.pitch", value: 0.409954, tolerance: 0.226 },
      { key: "consistency.horizontal_nees_mean", value: 12.099, tolerance: 7 },
      { key: "table2.x", value: 0.555949, tolerance: 0.35 },
      { key: "table2.y", value: 0.0147222, tolerance: 0.0128 },
      { key: "table2.z", value: 0.00972912, tolerance: 0.0133 },
      { key: "alignment.time_offset", value: 13.7192, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.0714626, tolerance: 0.02 } ] }
  - { name: images_100hz, retrack: 1, t0: 0.1, t1: 1.0, metrics: [
      { key: "table1.x", value: 0.00237729, tolerance: 0.003 },
      { key: "table1.y", value: 0.000705299, tolerance: 0.003 },
      { key: "table1.z", value: 0.00746502, tolerance: 0.00373 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
