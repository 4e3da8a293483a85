# The team of generic_robot.test as the station knows it: one generic robot, listed as a robot (the station tells
# robots from responders only), entering at the map's origin.
agents:
  - {name: robot1, type: zerg, start: [0.0, 0.0, 0.0]}
