%YAML:1.0
# Expected metrics of the regression bags (bags/README.md), checked by
# test/rostest/replay_regression.test after replay_flight (+ --retrack for images_100hz) and
# evaluate_flight --interval t0 t1 (seconds from the bag's first message). value: the
# replay's figure when the bag was recorded; tolerance: 3 standard deviations of that
# figure over three SIL hover flights at 100 Hz (seeds 1-3), as a fraction of the value
# (at least 10 %), 2 ms for the Vicon offset; the replay itself is bit-identical run to run.
bags:
  - { name: hover_30hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.00497457, tolerance: 0.00194 },
      { key: "table1.y", value: 0.000928642, tolerance: 0.000167 },
      { key: "table1.z", value: 0.00620818, tolerance: 0.000744 },
      { key: "table1.vx", value: 0.0316884, tolerance: 0.0178 },
      { key: "table1.vy", value: 0.0203339, tolerance: 0.00468 },
      { key: "table1.vz", value: 0.0278838, tolerance: 0.00418 },
      { key: "table1.roll", value: 0.0876039, tolerance: 0.00876 },
      { key: "table1.pitch", value: 0.222263, tolerance: 0.122 },
      { key: "consistency.horizontal_nees_mean", value: 3.04754, tolerance: 1.77 },
      { key: "table2.x", value: 0.0262618, tolerance: 0.0165 },
      { key: "table2.y", value: 0.00714167, tolerance: 0.00628 },
      { key: "table2.z", value: 0.0127618, tolerance: 0.0175 },
      { key: "alignment.time_offset", value: 26.5878, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_60hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.00374805, tolerance: 0.00146 },
      { key: "table1.y", value: 0.000814302, tolerance: 0.000146 },
      { key: "table1.z", value: 0.00605605, tolerance: 0.000727 },
      { key: "table1.vx", value: 0.0277036, tolerance: 0.0155 },
      { key: "table1.vy", value: 0.0161545, tolerance: 0.00371 },
      { key: "table1.vz", value: 0.0292364, tolerance: 0.00438 },
      { key: "table1.roll", value: 0.0823685, tolerance: 0.00824 },
      { key: "table1.pitch", value: 0.215549, tolerance: 0.119 },
      { key: "consistency.horizontal_nees_mean", value: 2.812, tolerance: 1.62 },
      { key: "table2.x", value: 0.0257766, tolerance: 0.0162 },
      { key: "table2.y", value: 0.00793809, tolerance: 0.00698 },
      { key: "table2.z", value: 0.0101437, tolerance: 0.0139 },
      { key: "alignment.time_offset", value: 20.4108, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_100hz, retrack: 0, t0: 15, t1: 28, metrics: [
      { key: "table1.x", value: 0.00415554, tolerance: 0.00162 },
      { key: "table1.y", value: 0.000747527, tolerance: 0.000134 },
      { key: "table1.z", value: 0.00612836, tolerance: 0.000735 },
      { key: "table1.vx", value: 0.0286142, tolerance: 0.016 },
      { key: "table1.vy", value: 0.0167582, tolerance: 0.00386 },
      { key: "table1.vz", value: 0.0272606, tolerance: 0.00409 },
      { key: "table1.roll", value: 0.0754902, tolerance: 0.00755 },
      { key: "table1.pitch", value: 0.196242, tolerance: 0.108 },
      { key: "consistency.horizontal_nees_mean", value: 2.95557, tolerance: 1.72 },
      { key: "table2.x", value: 0.0211662, tolerance: 0.0133 },
      { key: "table2.y", value: 0.00721369, tolerance: 0.00635 },
      { key: "table2.z", value: 0.00951977, tolerance: 0.013 },
      { key: "alignment.time_offset", value: 23.5362, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: demo_mission, retrack: 0, t0: 5, t1: 50, metrics: [
      { key: "table1.x", value: 0.00958383, tolerance: 0.00374 },
      { key: "table1.y", value: 0.0027602, tolerance: 0.000498 },
      { key: "table1.z", value: 0.00663097, tolerance: 0.000796 },
      { key: "table1.vx", value: 0.0353339, tolerance: 0.0198 },
      { key: "table1.vy", value: 0.0178325, tolerance: 0.0041 },
      { key: "table1.vz", value: 0.0290451, tolerance: 0.00436 },
      { key: "table1.roll", value: 0.104838, tolerance: 0.0105 },
      { key: "table1.pitch", value: 0.289416, tolerance: 0.159 },
      { key: "consistency.horizontal_nees_mean", value: 6.34661, tolerance: 3.67 },
      { key: "table2.x", value: 0.20858, tolerance: 0.131 },
      { key: "table2.y", value: 0.0580585, tolerance: 0.0511 },
      { key: "table2.z", value: 0.0607225, tolerance: 0.0832 },
      { key: "alignment.time_offset", value: 13.993, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.002, tolerance: 0.02 } ] }
  - { name: lost_vision, retrack: 0, t0: 5, t1: 26, metrics: [
      { key: "table1.x", value: 0.00595198, tolerance: 0.00232 },
      { key: "table1.y", value: 0.00287487, tolerance: 0.000517 },
      { key: "table1.z", value: 0.00715223, tolerance: 0.000858 },
      { key: "table1.vx", value: 0.0300505, tolerance: 0.0168 },
      { key: "table1.vy", value: 0.0190536, tolerance: 0.00438 },
      { key: "table1.vz", value: 0.0293641, tolerance: 0.00441 },
      { key: "table1.roll", value: 0.137731, tolerance: 0.0138 },
      { key: "table1.pitch", value: 0.217554, tolerance: 0.12 },
      { key: "consistency.horizontal_nees_mean", value: 3.11067, tolerance: 1.8 },
      { key: "table2.x", value: 0.247995, tolerance: 0.156 },
      { key: "table2.y", value: 0.0197269, tolerance: 0.0173 },
      { key: "table2.z", value: 0.0104547, tolerance: 0.0143 },
      { key: "alignment.time_offset", value: 14.0192, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.0714286, tolerance: 0.02 } ] }
  - { name: images_100hz, retrack: 1, t0: 0.1, t1: 1.0, metrics: [
      { key: "table1.x", value: 0.00210576, tolerance: 0.00268 },
      { key: "table1.y", value: 0.000420958, tolerance: 0.00182 },
      { key: "table1.z", value: 0.0059335, tolerance: 0.00296 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
