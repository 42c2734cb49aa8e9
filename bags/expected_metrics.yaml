%YAML:1.0
# Expected metrics of the regression bags (bags/README.md), checked by
# test/rostest/replay_regression.test after replay_flight (+ --retrack for images_100hz) and
# evaluate_flight --interval t0 t1 (seconds from the bag's first message). value: the
# replay's figure when the bag was recorded; tolerance: 3 standard deviations of that
# figure over three SIL hover flights at 100 Hz (seeds 1-3), as a fraction of the value
# (at least 10 %), 2 ms for the Vicon offset; the replay itself is bit-identical run to run.
bags:
  - { name: hover_30hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.00838972, tolerance: 0.00327 },
      { key: "table1.y", value: 0.00157813, tolerance: 0.000284 },
      { key: "table1.z", value: 0.00612265, tolerance: 0.000734 },
      { key: "table1.vx", value: 0.0381275, tolerance: 0.0214 },
      { key: "table1.vy", value: 0.0247684, tolerance: 0.0057 },
      { key: "table1.vz", value: 0.0285984, tolerance: 0.00429 },
      { key: "table1.roll", value: 0.092979, tolerance: 0.0093 },
      { key: "table1.pitch", value: 0.22569, tolerance: 0.124 },
      { key: "consistency.horizontal_nees_mean", value: 3.23168, tolerance: 1.88 },
      { key: "table2.x", value: 0.0224333, tolerance: 0.0141 },
      { key: "table2.y", value: 0.0085859, tolerance: 0.00755 },
      { key: "table2.z", value: 0.0115542, tolerance: 0.0158 },
      { key: "alignment.time_offset", value: 25.9308, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_60hz, retrack: 0, t0: 15, t1: 27, metrics: [
      { key: "table1.x", value: 0.00684427, tolerance: 0.00267 },
      { key: "table1.y", value: 0.00111594, tolerance: 0.000201 },
      { key: "table1.z", value: 0.00646803, tolerance: 0.000776 },
      { key: "table1.vx", value: 0.0339837, tolerance: 0.019 },
      { key: "table1.vy", value: 0.0185913, tolerance: 0.00427 },
      { key: "table1.vz", value: 0.0282883, tolerance: 0.00424 },
      { key: "table1.roll", value: 0.0843809, tolerance: 0.00844 },
      { key: "table1.pitch", value: 0.22177, tolerance: 0.122 },
      { key: "consistency.horizontal_nees_mean", value: 2.74963, tolerance: 1.59 },
      { key: "table2.x", value: 0.027191, tolerance: 0.0171 },
      { key: "table2.y", value: 0.00604966, tolerance: 0.00532 },
      { key: "table2.z", value: 0.0068336, tolerance: 0.00938 },
      { key: "alignment.time_offset", value: 23.9759, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: hover_100hz, retrack: 0, t0: 15, t1: 28, metrics: [
      { key: "table1.x", value: 0.00526576, tolerance: 0.00205 },
      { key: "table1.y", value: 0.00086502, tolerance: 0.000155 },
      { key: "table1.z", value: 0.00637092, tolerance: 0.000764 },
      { key: "table1.vx", value: 0.0292201, tolerance: 0.0163 },
      { key: "table1.vy", value: 0.0185193, tolerance: 0.00426 },
      { key: "table1.vz", value: 0.0273579, tolerance: 0.0041 },
      { key: "table1.roll", value: 0.0749546, tolerance: 0.0075 },
      { key: "table1.pitch", value: 0.189125, tolerance: 0.104 },
      { key: "consistency.horizontal_nees_mean", value: 2.57803, tolerance: 1.5 },
      { key: "table2.x", value: 0.0179708, tolerance: 0.0113 },
      { key: "table2.y", value: 0.00615577, tolerance: 0.00542 },
      { key: "table2.z", value: 0.0109504, tolerance: 0.015 },
      { key: "alignment.time_offset", value: 23.487, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
  - { name: demo_mission, retrack: 0, t0: 5, t1: 50, metrics: [
      { key: "table1.x", value: 0.0108884, tolerance: 0.00425 },
      { key: "table1.y", value: 0.00348502, tolerance: 0.000628 },
      { key: "table1.z", value: 0.00634796, tolerance: 0.000762 },
      { key: "table1.vx", value: 0.0404409, tolerance: 0.0226 },
      { key: "table1.vy", value: 0.0202763, tolerance: 0.00466 },
      { key: "table1.vz", value: 0.0275346, tolerance: 0.00413 },
      { key: "table1.roll", value: 0.126592, tolerance: 0.0127 },
      { key: "table1.pitch", value: 0.366786, tolerance: 0.202 },
      { key: "consistency.horizontal_nees_mean", value: 5.70003, tolerance: 3.3 },
      { key: "table2.x", value: 0.21164, tolerance: 0.133 },
      { key: "table2.y", value: 0.0565155, tolerance: 0.0498 },
      { key: "table2.z", value: 0.0614742, tolerance: 0.0842 },
      { key: "alignment.time_offset", value: 13.6579, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.00311111, tolerance: 0.02 } ] }
  - { name: lost_vision, retrack: 0, t0: 5, t1: 26, metrics: [
      { key: "table1.x", value: 0.00788702, tolerance: 0.00308 },
      { key: "table1.y", value: 0.00214816, tolerance: 0.000386 },
      { key: "table1.z", value: 0.00649179, tolerance: 0.000779 },
      { key: "table1.vx", value: 0.0357296, tolerance: 0.02 },
      { key: "table1.vy", value: 0.0209961, tolerance: 0.00483 },
      { key: "table1.vz", value: 0.026776, tolerance: 0.00402 },
      { key: "table1.roll", value: 0.101578, tolerance: 0.0102 },
      { key: "table1.pitch", value: 0.224029, tolerance: 0.123 },
      { key: "consistency.horizontal_nees_mean", value: 2.66555, tolerance: 1.54 },
      { key: "table2.x", value: 0.264056, tolerance: 0.166 },
      { key: "table2.y", value: 0.0126134, tolerance: 0.0111 },
      { key: "table2.z", value: 0.0100954, tolerance: 0.0138 },
      { key: "alignment.time_offset", value: 13.6807, tolerance: 2 },
      { key: "tracker.lost_fraction", value: 0.0714286, tolerance: 0.02 } ] }
  - { name: images_100hz, retrack: 1, t0: 0.1, t1: 1.0, metrics: [
      { key: "table1.x", value: 0.00559276, tolerance: 0.00712 },
      { key: "table1.y", value: 0.00074241, tolerance: 0.00321 },
      { key: "table1.z", value: 0.0052436, tolerance: 0.00262 },
      { key: "tracker.lost_fraction", value: 0, tolerance: 0.02 } ] }
