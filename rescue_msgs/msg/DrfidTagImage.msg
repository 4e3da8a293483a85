# Decoded DRFID-SLAM memory of one tag.
Header header
string uid                  # tag that stores this image
uint32 counter              # the tag's own counter (increments on each managed write)
DrfidEntry[] entries
