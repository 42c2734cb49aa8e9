# Attitude and thrust set-point for the flight controller's attitude loop.
# header.stamp: stamp of the sensor data the command was computed from (not the send time),
# so that the bridge can measure the end-to-end latency.
Header header
float64 roll               # desired roll, body about W x, paper's convention [rad]
float64 pitch              # desired pitch [rad]
float64 yaw_rate           # desired yaw rate [rad/s]
float64 thrust             # collective thrust, normalised 0 (idle) .. 1 (full)
bool valid                 # false hands control back to the RC pilot
