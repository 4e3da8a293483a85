# Contents of (a block range of) an RFID tag's user memory.
Header header               # stamp: time of the read or write
string uid                  # tag UID, upper-case hex
uint16 capacity_bytes       # total user memory of the tag, bytes (2048 bit = 256 bytes on the thesis's tags)
uint16 block_size           # bytes per memory block (ISO 15693: typically 4 or 8)
uint16 offset               # byte offset of data[0] in the tag memory (a multiple of block_size)
uint8[] data                # raw bytes
