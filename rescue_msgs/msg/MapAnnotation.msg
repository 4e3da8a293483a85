# An operator's mark on the map (IncidentCommander's map editing, rescue_gui/EditMap tool): every robot's planner
# treats the area as marked, over what its own sensors say.
uint8 BLOCKED = 0           # impassable (rubble, a collapsed passage): lethal in the planners' costmaps
uint8 FREE = 1              # passable whatever the sensors say (e.g. a glass door the laser sees as a wall)
uint8 HAZARD = 2            # passable at a high cost (fire, gas, unstable floor): planners go round where they can
Header header               # frame of the polygon (map); stamp: when it was marked (the store's clock)
uint32 id                   # unique in the station's annotation store (0 in an EditMap ADD: the store assigns it)
uint8 type                  # BLOCKED, FREE or HAZARD
geometry_msgs/Polygon polygon  # m, in header.frame_id: at least 3 points, a simple polygon of non-zero area
string label                # free text, e.g. "stairwell collapsed"
string author               # who marked it
