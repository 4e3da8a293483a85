# What the demo's responders report from their wearables (rescue_command/wearable_feed): sent when the responder has
# walked `after` s (or, with near: [x, y, r], comes within r m of (x, y) by its own dead-reckoned estimate); placed
# where the responder's estimate stands then, the object proximity m away at bearing degrees clockwise from north
# (map +y). The times are when the scenario's routes pass the victims (measured on a demo run's ground truth: the
# responder is then about 1 m from it).
responder1:
  - {after: 35, kind: victim, description: "conscious, legs trapped under a desk", proximity: 1, bearing: 0,
     survival_time: 240}    # victim 1 at (44.5, 16.2)
  - {after: 45, kind: blockade, description: "door to the east offices jammed", proximity: 1, bearing: 90}
  - {after: 60, kind: explored, radius: 5}
responder2:
  - {after: 63, kind: sound, radius: 5}   # victim 3 at (10.2, 24.0), knocking heard 4 m away
  - {after: 90, kind: fire, description: "smoke from the kitchen", proximity: 4, bearing: 180}
  - {after: 152, kind: victim, description: "unconscious, breathing", proximity: 1, bearing: 180}   # victim 2 at (30.0, 5.4)
