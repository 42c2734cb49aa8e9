%YAML:1.0
# Expected metrics of the regression bags (bags/README.md), checked by
# test/rostest/replay_regression.test after replay_flight (+ --retrack for images_100hz) and
# evaluate_flight --interval t0 t1 (seconds from the bag's first message). value: the
# replay's figure when the bag was recorded; tolerance: 3 standard deviations of that
# figure over three SIL hover flights at 100 Hz (seeds 1-3), as a fraction of the value
# (at least 10 %), 2 ms for the Vicon offset; the replay itself is bit-identical run to run.
bags:
  - { name: hover_30hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.018163, tolerance: 0.00708 },
      { key: "table1.y", value: 0.00167593, tolerance: 0.000302 },
      { key: "table1.z", value: 0.0070279, tolerance: 0.000843 },
      { key: "table1.vx", value: 0.0728097, tolerance: 0.0408 },
      { key: "table1.vy", value: 0.0270911, tolerance: 0.00623 },
      { key: "table1.vz", value: 0.0366479, tolerance: 0.0055 },
      { key: "table1.roll", value: 0.0911885, tolerance: 0.00912 },
      { key: "table1.pitch", value: 0.522101, tolerance: 0.287 },
      { key: "consistency.horizontal_nees_mean", value: 12.9592, tolerance: 7.52 },
      { key: "table2.x", value: 0.0666161, tolerance: 0.042 },
      { key: "table2.y", value: 0.00917456, tolerance: 0.00807 },
      { key: "table2.z", value: 0.00889478, tolerance: 0.0122 },
      { key: "alignment.time_offset", value: 15.9226, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_60hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.0101484, tolerance: 0.00396 },
      { key: "table1.y", value: 0.00121697, tolerance: 0.000219 },
      { key: "table1.z", value: 0.00685858, tolerance: 0.000823 },
      { key: "table1.vx", value: 0.0480384, tolerance: 0.0269 },
      { key: "table1.vy", value: 0.0197101, tolerance: 0.00453 },
      { key: "table1.vz", value: 0.0362989, tolerance: 0.00544 },
      { key: "table1.roll", value: 0.236235, tolerance: 0.0236 },
      { key: "table1.pitch", value: 0.378547, tolerance: 0.208 },
      { key: "consistency.horizontal_nees_mean", value: 12.1635, tolerance: 7.05 },
      { key: "table2.x", value: 0.0401735, tolerance: 0.0253 },
      { key: "table2.y", value: 0.00785575, tolerance: 0.00691 },
      { key: "table2.z", value: 0.00910502, tolerance: 0.0125 },
      { key: "alignment.time_offset", value: 14.421, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_100hz, retrack: 0, t0: 15, t1: 28, metrics: [
      { key: "table1.x", value: 0.00658566, tolerance: 0.00257 },
      { key: "table1.y", value: 0.00115723, tolerance: 0.000208 },
      { key: "table1.z", value: 0.00638467, tolerance: 0.000766 },
      { key: "table1.vx", value: 0.0341894, tolerance: 0.0191 },
      { key: "table1.vy", value: 0.0155533, tolerance: 0.00358 },
      { key: "table1.vz", value: 0.0333458, tolerance: 0.005 },
      { key: "table1.roll", value: 0.0821443, tolerance: 0.00821 },
      { key: "table1.pitch", value: 0.26828, tolerance: 0.148 },
      { key: "consistency.horizontal_nees_mean", value: 7.08314, tolerance: 4.11 },
      { key: "table2.x", value: 0.0286198, tolerance: 0.018 },
      { key: "table2.y", value: 0.00691108, tolerance: 0.00608 },
      { key: "table2.z", value: 0.0109937, tolerance: 0.0151 },
      { key: "alignment.time_offset", value: 11.5651, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: demo_mission, retrack: 0, t0: 5, t1: 50, metrics: [
      { key: "table1.x", value: 0.0164004, tolerance: 0.0064 },
      { key: "table1.y", value: 0.00338762, tolerance: 0.00061 },
      { key: "table1.z", value: 0.00710909, tolerance: 0.000853 },
      { key: "table1.vx", value: 0.0562756, tolerance: 0.0315 },
      { key: "table1.vy", value: 0.0192598, tolerance: 0.00443 },
      { key: "table1.vz", value: 0.0354432, tolerance: 0.00532 },
      { key: "table1.roll", value: 0.184777, tolerance: 0.0185 },
      { key: "table1.pitch", value: 0.813148, tolerance: 0.447 },
      { key: "consistency.horizontal_nees_mean", value: 35.3876, tolerance: 20.5 },
      { key: "table2.x", value: 0.198491, tolerance: 0.125 },
      { key: "table2.y", value: 0.0590437, tolerance: 0.052 },
      { key: "table2.z", value: 0.0522233, tolerance: 0.0715 },
      { key: "alignment.time_offset", value: 13.5923, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.00490415, tolerance: 0.02 } ] }
  - { name: lost_vision, retrack: 0, t0: 5, t1: 26, metrics: [
      { key: "table1.x", value: 0.0231305, tolerance: 0.00902 },
      { key: "table1.y", value: 0.0106884, tolerance: 0.00192 },
      { key: "table1.z", value: 0.00794002, tolerance: 0.000953 },
      { key: "table1.vx", value: 0.085732, tolerance: 0.048 },
      { key: "table1.vy", value: 0.0311871, tolerance: 0.00717 },
      { key: "table1.vz", value: 0.0356541, tolerance: 0.00535 },
      { key: "table1.roll", value: 0.237338, tolerance: 0.0237 },
      { key: "table1.pitch", value: 0.410909, tolerance: 0.226 },
      { key: "consistency.horizontal_nees_mean", value: 18.6551, tolerance: 10.8 },
      { key: "table2.x", value: 0.555968, tolerance: 0.35 },
      { key: "table2.y", value: 0.0145849, tolerance: 0.0128 },
      { key: "table2.z", value: 0.00972855, tolerance: 0.0133 },
      { key: "alignment.time_offset", value: 13.661, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.0714626, tolerance: 0.02 } ] }
  - { name: images_100hz, retrack: 1, t0: 0.1, t1: 1.0, metrics: [
      { key: "table1.x", value: 0.00235679, tolerance: 0.003 },
      { key: "table1.y", value: 0.000694419, tolerance: 0.003 },
      { key: "table1.z", value: 0.00745834, tolerance: 0.00373 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
