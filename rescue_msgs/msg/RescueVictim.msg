# GPX rescue extension: a victim relative to the waypoint (RescueVictim_t). Integer fields: -1 = absent.
string description          # VictimDescription
int32 survival_time         # min (VictimSurvivalTime)
int32 rescue_time           # min (VictimRescueTime)
int32 proximity             # m (VictimProximity)
int32 bearing               # deg clockwise from true north, 0..359 (VictimBearing)
int32 depth                 # m, burial depth (VictimDepth)
