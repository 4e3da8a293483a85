# The Lurker drives 2.8 m east along the LSE arena's south side and stops: the bag-replay test of its visual
# odometry (rescue_test/tests/visual_odometry_replay.test) is recorded from this at build time, side camera included.
name: lurker_run
seed: 11
duration: 18.0
map: lse_arena.yaml
agents:
  - name: lurker1
    type: lurker
    start: [0.5, 0.6, 0.0]
    route: [[3.3, 0.6]]
    speed: 0.2
