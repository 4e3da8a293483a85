# A Zerg stands in a Willow Garage corridor (1 m wide, along x) facing a victim 2.5 m ahead and, beyond it, a
# printed face on the wall: victim_sim.test checks that the station's registry lists the victim and not the poster.
name: victim_corridor
seed: 3
duration: 300.0
map: ../../../rescue_sim/maps/willow_small.yaml
victims:
  - {id: 1, x: 13.6, y: 11.95, temperature: 35.5, lying: true}
fakes:
  - {type: face, x: 16.2, y: 12.4}
agents:
  - name: zerg1
    type: zerg
    mode: explore     # no explorer runs: it stands still
    start: [11.03, 12.0, 0.0]
