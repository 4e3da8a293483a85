# GPX rescue extension: a fire relative to the waypoint (RescueFire_t). Integer fields: -1 = absent.
string description
int32 proximity             # m (FireProximity)
int32 bearing               # deg clockwise from true north, 0..359 (FireBearing)
