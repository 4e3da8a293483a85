# Sized like the thesis's largest RFID-SLAM map (1240 m^2): the whole Willow Garage office, 1222 m^2 free.
# Two Zergs, a Lurker and two responders cover the south loop, the east corridor and the north-west wing.
name: thesis_1240
seed: 1240
duration: 420.0
map: ../maps/willow.yaml
geo_origin: {latitude: 37.4806, longitude: -122.1820, altitude: 10.0}
station: [19.52, 17.32]
slippery:
  - {x: [22.0, 26.0], y: [5.4, 7.1], surface: wet_floor}
magnetic:
  - {x: [45.0, 53.0], y: [20.0, 30.0], heading_bias: 0.35}
tags:
  - {uid: E00700001240A001, x: 19.52, y: 17.32}
  - {uid: E00700001240A002, x: 35.27, y: 17.32}
  - {uid: E00700001240A003, x: 19.52, y: 6.23}
  - {uid: E00700001240A004, x: 51.02, y: 12.03}
agents:
  - name: zerg1
    type: zerg
    start: [12.28, 17.32, 0.0]
    route: [[19.52, 17.32], [35.27, 17.32], [35.27, 12.03], [34.02, 6.23], [19.52, 6.23], [18.72, 12.08], [19.52, 17.32],
            [12.28, 17.32], [9.63, 28.52]]
    tags: 25
    tag_drop_distance: 5.0
  - name: zerg2
    type: zerg
    start: [27.02, 6.23, 0.0]
    route: [[34.02, 6.23], [35.27, 12.03], [35.27, 17.32], [42.02, 15.03], [45.02, 8.03], [51.02, 12.03], [50.98, 25.02],
            [45.73, 40.02]]
    tags: 25
    tag_drop_distance: 5.0
  - name: lurker1
    type: lurker
    start: [20.88, 19.43, -1.5708]
    route: [[19.52, 17.32], [19.52, 6.23], [27.02, 6.23], [34.02, 6.23], [35.27, 12.03], [35.27, 17.32], [19.52, 17.32]]
    speed: 0.25
    tags: 20
    tag_drop_distance: 5.0
  - name: responder1
    type: pedestrian
    start: [9.63, 28.52, -1.5708]
    route: [[12.28, 17.32], [19.52, 17.32], [35.27, 17.32], [42.02, 15.03], [51.02, 12.03], [50.98, 25.02], [45.73, 40.02],
            [30.43, 30.98]]
    step_frequency: 1.2
    tags: 12
    tag_drop_distance: 8.0
  - name: responder2
    type: pedestrian
    start: [45.73, 40.02, -1.5708]
    route: [[50.98, 25.02], [51.02, 12.03], [45.02, 8.03], [42.02, 15.03], [35.27, 17.32], [19.52, 17.32], [19.52, 6.23],
            [34.02, 6.23]]
    step_frequency: 1.2
    tags: 12
    tag_drop_distance: 8.0
