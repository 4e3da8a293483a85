# Sized like the thesis's smallest RFID-SLAM map (263 m^2): the corridor loop of the Willow Garage office, 264 m^2
# free. A Zerg and a Lurker drive the loop in opposite directions, a responder crosses it; all drop tags.
name: thesis_263
seed: 263
duration: 240.0
map: ../maps/willow_small.yaml
geo_origin: {latitude: 37.4806, longitude: -122.1818, altitude: 10.0}
station: [3.52, 12.13]
slippery:
  - {x: [6.0, 10.0], y: [0.2, 1.9], surface: wet_floor}
tags:
  - {uid: E00700000263A001, x: 3.52, y: 12.13}
  - {uid: E00700000263A002, x: 19.27, y: 12.13}
  - {uid: E00700000263A003, x: 3.52, y: 1.02}
agents:
  - name: zerg1
    type: zerg
    start: [11.03, 12.13, 0.0]
    route: [[19.27, 12.13], [19.27, 6.83], [18.02, 1.02], [11.03, 1.02], [3.52, 1.02], [2.73, 6.88], [3.52, 12.13],
            [11.03, 12.13]]
    tags: 15
    tag_drop_distance: 3.0
  - name: lurker1
    type: lurker
    start: [11.03, 1.02, 3.14159]
    route: [[3.52, 1.02], [2.73, 6.88], [3.52, 12.13], [11.03, 12.13], [19.27, 12.13], [19.27, 6.83], [18.02, 1.02]]
    speed: 0.25
    tags: 15
    tag_drop_distance: 3.0
  - name: responder1
    type: pedestrian
    start: [26.02, 9.83, 3.14159]
    route: [[19.27, 12.13], [11.03, 12.13], [3.52, 12.13], [2.73, 6.88], [3.52, 1.02], [11.03, 1.02], [18.02, 1.02],
            [29.02, 2.83]]
    step_frequency: 1.2
    tags: 10
    tag_drop_distance: 5.0
