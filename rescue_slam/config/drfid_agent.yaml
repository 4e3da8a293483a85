# Parameters of the drfid_agent nodelet (rescue_slam/DrfidAgent).
tag_memory_bytes: 256    # user memory per tag (2048 bit, thesis); 8 entries of 27 bytes after the 16-byte header
give_up_after: 3.0        # s after its read before an edge whose tag could not be written is given up
