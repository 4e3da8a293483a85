# What the demo's operator marks on the map 20 s into the mission (rescue_mapping/scripts/mark_areas.py; the layout
# of the station's annotation file, map frame, m): the east end of the south corridor, reported collapsed. The
# report shows how long each robot was inside before and after.
annotations:
  - type: blocked
    label: south corridor collapsed (east end)
    author: demo operator
    polygon: [[32.0, 4.6], [35.0, 4.6], [35.0, 7.6], [32.0, 7.6]]
