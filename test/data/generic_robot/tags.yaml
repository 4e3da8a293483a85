# Scripted tag reads for the excerpt of the MIT CSAIL log (s after its first scan): the log has no RFID reader, so
# a tag "lies" where the robot was at the first read. E0070000000CA002 is read again at 61.2 s, where the log's
# SLAM-evaluation relations put the robot 0.25 m from where it was at 16.4 s (relation 16.4 -> 61.2 s of
# mit-csail-0-75s.relations): a real revisit, within the reader's reach. The others are read once.
tags:
  - {uid: E0070000000CA001, reads: [5.0]}
  - {uid: E0070000000CA002, reads: [16.4, 61.2]}
  - {uid: E0070000000CA003, reads: [30.0]}
  - {uid: E0070000000CA004, reads: [45.0]}
