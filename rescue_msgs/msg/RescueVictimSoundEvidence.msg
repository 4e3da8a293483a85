# GPX rescue extension: a victim was heard within this radius of the waypoint (RescueVictimSoundEvidence_t).
int32 radius                # m (VictimEvidenceRadius)
