# A short scenario in the 4 x 3 m LSE arena: one agent of each type, a pre-placed tag, a victim, a fake heat source,
# a slippery and a magnetic zone, and a ramp. Used by the determinism test and the topic-rate rostest.
name: arena
seed: 7
duration: 20.0
map: lse_arena.yaml
heights:
  - {type: ramp, x: [2.0, 2.8], y: [0.2, 1.0], axis: x, rise: 0.10}
slippery:
  - {x: [1.0, 1.8], y: [0.2, 1.0], surface: wet_floor}
magnetic:
  - {x: [0.2, 1.2], y: [2.0, 2.8], heading_bias: 0.35}
tags:
  - {uid: E0070000000000A1, x: 1.5, y: 0.6}
victims:
  - {id: 1, x: 3.6, y: 2.4, temperature: 36.0}
fakes:
  - {type: heat, x: 3.6, y: 0.4, temperature: 55.0}
agents:
  - name: zerg1
    type: zerg
    start: [0.5, 0.6, 0.0]
    route: [[3.4, 0.6], [3.4, 1.1], [1.0, 1.1]]
    speed: 0.3
    tags: 3
    tag_drop_distance: 2.0
  - name: lurker1
    type: lurker
    start: [0.5, 2.4, 0.0]
    route: [[1.5, 2.5], [1.5, 2.0]]
    speed: 0.2
    tags: 1                  # dropped only on request (deploy_tag service)
  - name: responder1
    type: pedestrian
    start: [3.4, 1.0, 3.14159]
    route: [[1.0, 1.0], [1.0, 0.45], [3.4, 0.45]]
    tags: 2
    tag_drop_distance: 1.5
