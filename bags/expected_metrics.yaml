%YAML:1.0
# Expected metrics of the regression bags (bags/README.md), checked by
# test/rostest/replay_regression.test after replay_flight (+ --retrack for images_100hz) and
# evaluate_flight --interval t0 t1 (seconds from the bag's first message). value: the
# replay's figure when the bag was recorded; tolerance: 3 standard deviations of that
# figure over three SIL hover flights at 100 Hz (seeds 1-3), as a fraction of the value
# (at least 10 %), 2 ms for the Vicon offset; the replay itself is bit-identical run to run.
bags:
  - { name: hover_30hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.00684307, tolerance: 0.00267 },
      { key: "table1.y", value: 0.0012758, tolerance: 0.00023 },
      { key: "table1.z", value: 0.00620829, tolerance: 0.000744 },
      { key: "table1.vx", value: 0.0346146, tolerance: 0.0194 },
      { key: "table1.vy", value: 0.0224624, tolerance: 0.00517 },
      { key: "table1.vz", value: 0.0278844, tolerance: 0.00418 },
      { key: "table1.roll", value: 0.0876232, tolerance: 0.00876 },
      { key: "table1.pitch", value: 0.222234, tolerance: 0.122 },
      { key: "consistency.horizontal_nees_mean", value: 2.81601, tolerance: 1.64 },
      { key: "table2.x", value: 0.0255219, tolerance: 0.016 },
      { key: "table2.y", value: 0.00712515, tolerance: 0.00627 },
      { key: "table2.z", value: 0.0127618, tolerance: 0.0175 },
      { key: "alignment.time_offset", value: 26.5939, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_60hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.0049951, tolerance: 0.00195 },
      { key: "table1.y", value: 0.000940584, tolerance: 0.000169 },
      { key: "table1.z", value: 0.00605609, tolerance: 0.000727 },
      { key: "table1.vx", value: 0.030478, tolerance: 0.017 },
      { key: "table1.vy", value: 0.0170104, tolerance: 0.00391 },
      { key: "table1.vz", value: 0.0292371, tolerance: 0.00438 },
      { key: "table1.roll", value: 0.0823913, tolerance: 0.00824 },
      { key: "table1.pitch", value: 0.21559, tolerance: 0.119 },
      { key: "consistency.horizontal_nees_mean", value: 2.4956, tolerance: 1.44 },
      { key: "table2.x", value: 0.0252484, tolerance: 0.0159 },
      { key: "table2.y", value: 0.00792692, tolerance: 0.00697 },
      { key: "table2.z", value: 0.0101436, tolerance: 0.0139 },
      { key: "alignment.time_offset", value: 20.4224, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_100hz, retrack: 0, t0: 15, t1: 28, metrics: [
      { key: "table1.x", value: 0.0055266, tolerance: 0.00215 },
      { key: "table1.y", value: 0.000902281, tolerance: 0.000162 },
      { key: "table1.z", value: 0.00612838, tolerance: 0.000735 },
      { key: "table1.vx", value: 0.0315695, tolerance: 0.0176 },
      { key: "table1.vy", value: 0.0180659, tolerance: 0.00416 },
      { key: "table1.vz", value: 0.027261, tolerance: 0.00409 },
      { key: "table1.roll", value: 0.0754868, tolerance: 0.00755 },
      { key: "table1.pitch", value: 0.196231, tolerance: 0.108 },
      { key: "consistency.horizontal_nees_mean", value: 2.6861, tolerance: 1.56 },
      { key: "table2.x", value: 0.0208405, tolerance: 0.0131 },
      { key: "table2.y", value: 0.00720269, tolerance: 0.00634 },
      { key: "table2.z", value: 0.00951975, tolerance: 0.013 },
      { key: "alignment.time_offset", value: 23.5396, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: demo_mission, retrack: 0, t0: 5, t1: 50, metrics: [
      { key: "table1.x", value: 0.00989643, tolerance: 0.00386 },
      { key: "table1.y", value: 0.00281251, tolerance: 0.000507 },
      { key: "table1.z", value: 0.00663097, tolerance: 0.000796 },
      { key: "table1.vx", value: 0.0360663, tolerance: 0.0202 },
      { key: "table1.vy", value: 0.0189157, tolerance: 0.00435 },
      { key: "table1.vz", value: 0.0290461, tolerance: 0.00436 },
      { key: "table1.roll", value: 0.105029, tolerance: 0.0105 },
      { key: "table1.pitch", value: 0.290434, tolerance: 0.16 },
      { key: "consistency.horizontal_nees_mean", value: 4.66752, tolerance: 2.7 },
      { key: "table2.x", value: 0.208658, tolerance: 0.131 },
      { key: "table2.y", value: 0.0580105, tolerance: 0.0511 },
      { key: "table2.z", value: 0.0607215, tolerance: 0.0832 },
      { key: "alignment.time_offset", value: 14.0261, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.002, tolerance: 0.02 } ] }
  - { name: lost_vision, retrack: 0, t0: 5, t1: 26, metrics: [
      { key: "table1.x", value: 0.00771559, tolerance: 0.00301 },
      { key: "table1.y", value: 0.00347848, tolerance: 0.000625 },
      { key: "table1.z", value: 0.00715224, tolerance: 0.000858 },
      { key: "table1.vx", value: 0.0334222, tolerance: 0.0187 },
      { key: "table1.vy", value: 0.0204496, tolerance: 0.0047 },
      { key: "table1.vz", value: 0.0293645, tolerance: 0.00441 },
      { key: "table1.roll", value: 0.137766, tolerance: 0.0138 },
      { key: "table1.pitch", value: 0.217728, tolerance: 0.12 },
      { key: "consistency.horizontal_nees_mean", value: 2.71973, tolerance: 1.57 },
      { key: "table2.x", value: 0.247641, tolerance: 0.156 },
      { key: "table2.y", value: 0.0196866, tolerance: 0.0173 },
      { key: "table2.z", value: 0.0104547, tolerance: 0.0143 },
      { key: "alignment.time_offset", value: 14.0289, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.0714286, tolerance: 0.02 } ] }
  - { name: images_100hz, retrack: 1, t0: 0.1, t1: 1.0, metrics: [
      { key: "table1.x", value: 0.00345676, tolerance: 0.0044 },
      { key: "table1.y", value: 0.000412491, tolerance: 0.00178 },
      { key: "table1.z", value: 0.0059337, tolerance: 0.00296 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
