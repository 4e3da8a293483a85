# One Zerg explores the corridor loop of the Willow Garage office (thesis_263's map, 264 m^2 free) by itself: no
# route, driven by its explorer (rescue_explore) through cmd_vel, releasing its own tags. Used by explore_sim.test.
name: explore_loop
seed: 11
duration: 400.0   # s: explore_sim scores the first 90 s; explore_goto needs the rest
map: ../../maps/willow_small.yaml
agents:
  - name: zerg1
    type: zerg
    mode: explore
    start: [11.03, 12.13, 0.0]
    tags: 20
