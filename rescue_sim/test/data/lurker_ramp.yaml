# The Lurker drives 3 m east along the LSE arena's south side over a ramp up (12 cm over 0.8 m) and down again:
# the bag-replay test of the elevation mapper (rescue_test/tests/elevation_replay.test) is recorded from this at
# build time, without images.
name: lurker_ramp
seed: 5
duration: 17.0
map: lse_arena.yaml
heights:
  - {type: ramp, x: [1.2, 2.0], y: [0.2, 1.0], axis: x, rise: 0.12}
  - {type: ramp, x: [2.0, 2.8], y: [0.2, 1.0], axis: -x, rise: 0.12}
agents:
  - name: lurker1
    type: lurker
    start: [0.3, 0.6, 0.0]
    route: [[3.3, 0.6]]
    speed: 0.2
