# Sized like the thesis's middle RFID-SLAM map (589 m^2): the middle of the Willow Garage office, 585 m^2 free.
# Two Zergs and a responder; routes overlap on the corridors, so their tags connect the paths.
name: thesis_589
seed: 589
duration: 300.0
map: ../maps/willow_medium.yaml
geo_origin: {latitude: 37.4807, longitude: -122.1819, altitude: 10.0}
station: [7.53, 8.12]
slippery:
  - {x: [26.0, 32.0], y: [4.0, 7.5], surface: paper_sheets}
magnetic:
  - {x: [13.0, 17.0], y: [7.0, 9.3], heading_bias: 0.3}
tags:
  - {uid: E00700000589A001, x: 7.53, y: 8.12}
  - {uid: E00700000589A002, x: 23.27, y: 8.12}
  - {uid: E00700000589A003, x: 30.02, y: 5.83}
agents:
  - name: zerg1
    type: zerg
    start: [7.53, 8.12, 0.0]
    route: [[15.03, 8.12], [23.27, 8.12], [30.02, 5.83], [39.02, 2.83], [38.98, 15.83], [30.02, 5.83], [23.27, 2.83]]
    tags: 20
    tag_drop_distance: 4.0
  - name: zerg2
    type: zerg
    start: [8.88, 10.23, -1.5708]
    route: [[6.73, 2.88], [23.27, 2.83], [23.27, 8.12], [15.03, 8.12], [18.43, 21.77], [7.53, 8.12]]
    tags: 20
    tag_drop_distance: 4.0
  - name: responder1
    type: pedestrian
    start: [38.98, 15.83, 3.14159]
    route: [[30.02, 5.83], [23.27, 8.12], [15.03, 8.12], [7.53, 8.12], [6.73, 2.88], [23.27, 2.83], [39.02, 2.83]]
    step_frequency: 1.2
    tags: 10
    tag_drop_distance: 6.0
