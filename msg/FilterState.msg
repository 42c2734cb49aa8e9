# A Kalman filter's state with its full covariance, in the paper's frames
# (world W z-down, origin on the pole axis). The horizontal EKF publishes
# [x, y, vx, vy, roll, pitch]; the altitude KF [z, vz].
# header.stamp: time of the latest measurement fused; frame_id: the pole frame.
Header header
string[] names             # state element names, with units, e.g. "x_m"
float64[] state
float64[] covariance       # row-major n x n
uint32 updates             # measurements accepted so far
uint32 rejections          # measurements rejected so far (all reasons)
