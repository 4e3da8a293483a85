# A large outdoor-like area (300 x 200 m of city blocks with rubble) with long loop-free routes: no agent comes back
# to where it was, so only tags shared between agents can close loops. Robots carry the Sick S300 (30 m) laser.
name: outdoor_city
seed: 2026
duration: 900.0
map: ../maps/city_blocks.yaml
geo_origin: {latitude: 53.0793, longitude: 8.8017, altitude: 5.0}   # Bremen, where the thesis tested the GPX protocol
station: [5.05, 5.05]
radio: {wall_attenuation_db: 15, max_range: 150}
camera: {enabled: false}
agents:
  - name: zerg1
    type: zerg
    start: [5.05, 5.05, 0.0]
    route: [[150.25, 5.25], [295.05, 5.05], [295.05, 195.05]]
    speed: 0.5
    lasers: [{model: sick_s300}]
    tags: 40
    tag_drop_distance: 10.0
  - name: zerg2
    type: zerg
    start: [5.05, 195.05, 0.0]
    route: [[150.05, 195.05], [202.05, 118.05], [194.05, 37.05]]
    speed: 0.5
    lasers: [{model: sick_s300}]
    tags: 40
    tag_drop_distance: 10.0
  - name: responder1
    type: pedestrian
    start: [5.05, 100.05, 0.0]
    route: [[120.05, 124.05], [202.05, 118.05], [295.05, 195.05]]
    step_frequency: 1.6
    tags: 30
    tag_drop_distance: 15.0
  - name: responder2
    type: pedestrian
    start: [91.05, 2.05, 1.5708]
    route: [[120.05, 124.05], [150.05, 195.05], [5.05, 195.05]]
    step_frequency: 1.6
    tags: 30
    tag_drop_distance: 15.0
