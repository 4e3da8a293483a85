# The corridor loop of the Willow Garage map (x 16..52 m, y 5.25..19.25 m)
# 720 x 280 cells at 0.05 m: 36.0 x 14.0 m, 265 m^2 free. Made by scripts/make_maps.py.
image: willow_small.png
resolution: 0.050
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
