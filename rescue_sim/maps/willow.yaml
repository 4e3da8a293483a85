# Willow Garage office, real laser map (navigation_tutorials, BSD)
# 1165 x 945 cells at 0.05 m: 58.2 x 47.2 m, 1229 m^2 free. Made by scripts/make_maps.py.
image: willow.png
resolution: 0.050
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
