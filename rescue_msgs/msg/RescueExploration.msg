# GPX rescue extension: area explored around the waypoint (RescueExploration_t).
int32 explored_radius       # m (ExploredRadius)
