# GPX rescue extension: a road blockade relative to the waypoint (RescueBlockade_t). Integer fields: -1 = absent.
string description          # BlockageDescription
int32 proximity             # m (BlockageProximity)
int32 bearing               # deg clockwise from true north, 0..359 (BlockageBearing)
