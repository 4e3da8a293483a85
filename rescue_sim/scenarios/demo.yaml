# The default mission of `make demo`: three robots and two responders search the Willow Garage office (a real laser
# map, 1222 m^2 free). Tags are pre-placed at the corridor junctions and dropped by the agents on the way; victims and
# fake evidence sit along the routes. Coordinates in m in the map frame (origin at the lower-left corner).
name: demo_willow
seed: 42
duration: 240.0
map: ../maps/willow.yaml
geo_origin: {latitude: 37.4806, longitude: -122.1820, altitude: 10.0}   # roughly where the office stands
station: [20.0, 17.3]   # command post (radio base station)

heights:
  - {type: ramp, x: [14.0, 16.0], y: [16.4, 18.3], axis: x, rise: 0.15}
  - {type: box, x: [16.0, 17.0], y: [16.4, 18.3], rise: 0.15}
  - {type: ramp, x: [17.0, 18.0], y: [16.4, 18.3], axis: -x, rise: 0.15}
  - {type: step_field, x: [23.0, 25.0], y: [16.6, 18.0], block_size: 0.2, max_height: 0.12, seed: 5}
  - {type: stairs, x: [29.5, 31.5], y: [16.4, 18.3], axis: x, rise: 0.34, step_height: 0.17}
  - {type: box, x: [31.5, 32.5], y: [16.4, 18.3], rise: 0.34}
  - {type: stairs, x: [32.5, 34.5], y: [16.4, 18.3], axis: -x, rise: 0.34, step_height: 0.17}

slippery:
  - {x: [22.0, 26.0], y: [5.4, 7.1], surface: wet_floor}
  - {x: [40.0, 44.0], y: [13.5, 16.5], surface: loose_debris}   # debris on tiles
magnetic:
  - {x: [25.0, 29.0], y: [16.0, 18.6], heading_bias: 0.3}       # steel beams of a collapsed ceiling

radio: {tx_power_dbm: 20, path_loss_at_1m_db: 40, path_loss_exponent: 2.2, wall_attenuation_db: 12,
        sensitivity_dbm: -85, max_range: 60}

tags:
  - {uid: E00700000000A001, x: 19.52, y: 17.32}
  - {uid: E00700000000A002, x: 27.02, y: 17.32}
  - {uid: E00700000000A003, x: 35.27, y: 17.32}
  - {uid: E00700000000A004, x: 27.02, y: 6.23}
  - {uid: E00700000000A005, x: 19.52, y: 6.23}
  - {uid: E00700000000A006, x: 42.02, y: 15.03}

victims:
  - {id: 1, x: 44.5, y: 16.2, temperature: 36.0}
  - {id: 2, x: 30.0, y: 5.4, temperature: 34.5, face: false}
  - {id: 3, x: 10.2, y: 24.0, temperature: 35.5, motion: false}
fakes:
  - {type: heat, x: 36.2, y: 13.5, temperature: 60.0}    # a radiator
  - {type: face, x: 27.0, y: 18.4}                       # a poster
  - {type: motion, x: 20.3, y: 9.0}                      # a curtain in the draught

agents:
  # The Zergs explore by themselves (rescue_explore/LocalExplorer drives them through their MCU's cmd_vel and
  # releases their tags, one per metre and in narrow passages).
  - name: zerg1
    type: zerg
    mode: explore
    start: [12.28, 17.32, 0.0]
    speed: 0.3
    tags: 50
  - name: zerg2
    type: zerg
    mode: explore
    start: [14.03, 6.13, 0.0]
    speed: 0.3
    tags: 50
  - name: lurker1
    type: lurker
    mode: explore          # its explorer drives the tracks through lurker_cmd (demo.launch lurker_explore)
    start: [9.63, 28.52, -1.5708]
    speed: 0.25
    tags: 40
  - name: responder1
    type: pedestrian
    start: [18.72, 12.08, 1.5708]
    route: [[19.52, 17.32], [27.02, 17.32], [35.27, 17.32], [42.02, 15.03], [51.02, 12.03], [50.98, 25.02],
            [45.73, 40.02], [50.98, 25.02], [51.02, 12.03]]
    step_frequency: 1.4
    step_length: 0.7
    tags: 6
    tag_drop_distance: 12.0
  - name: responder2
    type: pedestrian
    start: [27.02, 6.23, 3.14159]
    route: [[19.52, 6.23], [18.72, 12.08], [19.52, 17.32], [12.28, 17.32], [9.63, 28.52], [12.28, 17.32],
            [19.52, 17.32], [27.02, 17.32], [35.27, 17.32], [35.27, 12.03], [34.02, 6.23], [27.02, 6.23]]
    step_frequency: 1.4
    step_length: 0.7
    tags: 6
    tag_drop_distance: 12.0
