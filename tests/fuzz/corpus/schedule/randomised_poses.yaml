# Test schedule with arrival poses spread over the whole rectangle (object-relative picks are
# needed): position offsets up to +-50 mm / +-30 mm, yaw +-0.8 rad.
version: 1
sequence: [dip, place, place, dip]
occupied: [0]
position_range: [0.05, 0.03]
yaw_range: [-0.8, 0.8]
