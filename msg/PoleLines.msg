# The two tracked pole edges of one camera frame.
# header: the image's header unchanged (stamp = exposure time, frame_id = camera optical frame).
Header header
uint8 STATUS_LOST = 0          # no valid pair; the bootstrap is searching
uint8 STATUS_BOOTSTRAPPED = 1  # pair found by the Hough bootstrap this frame
uint8 STATUS_TRACKING = 2      # pair followed by the RANSAC tracker
uint8 status
PoleLine left                  # edge with the smaller beta
PoleLine right
float32 processing_time_s      # time spent on this frame by the tracker [s]
