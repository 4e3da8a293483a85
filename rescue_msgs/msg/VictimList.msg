# Every victim the registry knows, in id order (latched).
Header header               # frame_id: map
VictimReport[] victims
