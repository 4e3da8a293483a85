# Middle part of the Willow Garage map (x 12..52 m, y 9.25..35.25 m)
# 800 x 520 cells at 0.05 m: 40.0 x 26.0 m, 588 m^2 free. Made by scripts/make_maps.py.
image: willow_medium.png
resolution: 0.050
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
