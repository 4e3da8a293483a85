# North-west part of the Willow Garage map
# 640 x 600 cells at 0.05 m: 32.0 x 30.0 m, 581 m^2 free. Made by scripts/make_maps.py.
image: willow_medium.png
resolution: 0.050
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
