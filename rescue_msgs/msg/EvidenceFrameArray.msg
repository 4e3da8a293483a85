# All evidence regions extracted from one synchronised colour/thermal image pair.
Header header               # stamp and frame_id of the colour camera image
EvidenceFrame[] frames
