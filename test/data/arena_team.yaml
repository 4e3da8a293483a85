# The team of rescue_sim/test/data/arena.yaml as the station knows it: who is out and where each entered (m, rad).
agents:
  - {name: zerg1, type: zerg, start: [0.5, 0.6, 0.0]}
  - {name: responder1, type: pedestrian, start: [3.4, 1.0, 3.14159]}
