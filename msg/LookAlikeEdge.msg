# A second edge beside a tracked pole edge that looks like it (same gradient sign, parallel,
# comparably strong), seen in one camera frame: published by pole_tracker on each frame it is
# found (vision/look_alike_edge_monitor.h). The tracker does not take it; this says it is there.
# header: the image's header unchanged (stamp = exposure time).
Header header
uint8 EDGE_LEFT = 0
uint8 EDGE_RIGHT = 1
uint8 edge                 # which tracked edge it is beside (outwards, away from the pole)
float32 offset_px          # its distance outwards from that edge [px]
float32 strength_ratio     # its gradient response against the edge's own [-]
uint16 rows_agreeing       # sampled rows on which it was found at that offset
uint16 rows_measured       # sampled rows on which the edge was measured
