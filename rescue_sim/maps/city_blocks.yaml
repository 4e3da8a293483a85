# Synthetic city blocks with rubble (seed 11)
# 3000 x 2000 cells at 0.10 m: 300.0 x 200.0 m, 29053 m^2 free. Made by scripts/make_maps.py.
image: city_blocks.png
resolution: 0.100
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
