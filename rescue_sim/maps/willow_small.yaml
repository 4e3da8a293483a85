# A wing of the Willow Garage map
# 320 x 480 cells at 0.05 m: 16.0 x 24.0 m, 264 m^2 free. Made by scripts/make_maps.py.
image: willow_small.png
resolution: 0.050
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
