# A GPX 1.1 waypoint with the rescue extension (thesis appendix 10.1; corrected schema in protocol/xsd).
Header header               # stamp: the waypoint's <time>
float64 latitude            # deg, WGS84
float64 longitude           # deg, WGS84
float64 elevation           # m above the WGS84 ellipsoid, NaN if absent
string name                 # <name> of the waypoint, e.g. "civFound"
RescueAgent[] agent         # 0 or 1 element
RescueFire[] fires
RescueBlockade[] blockades
RescueVictimSoundEvidence[] sound_evidence
RescueVictim[] victims
RescueRfid[] rfids
RescueExploration[] exploration   # 0 or 1 element
