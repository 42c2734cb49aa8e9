# One pole edge in the image, in the (alpha, beta) form of DESIGN.md:
# the image line u(v) = beta + tan(alpha) * (v - v0).
float64 alpha            # angle of the line from the image vertical [rad]
float64 beta             # column at the principal-point row v0 [px]
float64[4] covariance    # row-major 2x2 covariance of (alpha, beta) [rad^2, rad*px; rad*px, px^2]
uint16 inliers           # RANSAC inliers supporting the line
float32 inlier_ratio     # inliers / samples [0..1]
