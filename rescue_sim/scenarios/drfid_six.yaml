# DRFID-SLAM evaluation (thesis 4.5.3, Fig. 4.14): six responders enter at the same door and walk six different
# routes through the middle of the Willow Garage office, over ten pre-placed tags; bench/drfid_orders replays
# their walks one after the other in all 720 orders, the tags' memory carrying the graph from walker to walker.
name: drfid_six
seed: 6
duration: 200.0
map: ../maps/willow_medium.yaml
geo_origin: {latitude: 37.4807, longitude: -122.1819, altitude: 10.0}
station: [7.53, 8.12]
tags:
  - {uid: E0070000000D0001, x: 7.53, y: 8.12}
  - {uid: E0070000000D0002, x: 11.30, y: 8.12}
  - {uid: E0070000000D0003, x: 15.03, y: 8.12}
  - {uid: E0070000000D0004, x: 19.20, y: 8.12}
  - {uid: E0070000000D0005, x: 23.27, y: 8.12}
  - {uid: E0070000000D0006, x: 30.02, y: 5.83}
  - {uid: E0070000000D0007, x: 39.02, y: 2.83}
  - {uid: E0070000000D0008, x: 38.98, y: 15.83}
  - {uid: E0070000000D0009, x: 23.27, y: 2.83}
  - {uid: E0070000000D000B, x: 6.73, y: 2.88}
agents:
  - {name: walker1, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[15.03, 8.12], [23.27, 8.12], [30.02, 5.83], [39.02, 2.83]]}
  - {name: walker2, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[6.73, 2.88], [23.27, 2.83], [23.27, 8.12], [15.03, 8.12]]}
  - {name: walker3, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[15.03, 8.12], [23.27, 8.12], [23.27, 2.83], [6.73, 2.88]]}
  - {name: walker4, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[15.03, 8.12], [23.27, 8.12], [30.02, 5.83], [38.98, 15.83]]}
  - {name: walker5, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[6.73, 2.88], [23.27, 2.83], [30.02, 5.83], [39.02, 2.83]]}
  - {name: walker6, type: pedestrian, start: [7.53, 8.6, 0.0], route: [[15.03, 8.12], [19.20, 8.12], [23.27, 2.83], [30.02, 5.83], [23.27, 8.12]]}
