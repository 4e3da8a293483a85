// How the rescue stack divides an RFID tag's user memory between the programs that write it. One 256-byte tag
// (2048 bit, the thesis's ISO 15693 tags; 4-byte blocks) holds two sections, each with its own magic, version and
// CRC, so that either can be corrupt, blank or foreign without harming the other:
//
//   bytes   0..179  DRFID-SLAM image (rescue_slam/drfid.h, magic "RD"): 16-byte header + 6 entries of 27 bytes
//   bytes 180..255  exploration pose memory (rescue_explore/pose_memory.h, magic "RP"): 8-byte header + 34 cells
//
// Each writer reads and writes only its own section (offsets are multiples of the block size), so a DRFID agent and
// an explorer on the same robot, or two robots one after the other, never overwrite each other's data. ROS-free.
#pragma once

namespace rescue_common {

constexpr int kTagMemoryBytes = 256;
constexpr int kTagBlockBytes = 4;
constexpr int kDrfidSectionOffset = 0;
constexpr int kDrfidSectionBytes = 180;
constexpr int kPoseMemorySectionOffset = kDrfidSectionOffset + kDrfidSectionBytes;
constexpr int kPoseMemorySectionBytes = kTagMemoryBytes - kPoseMemorySectionOffset;

static_assert(kDrfidSectionBytes % kTagBlockBytes == 0 && kPoseMemorySectionOffset % kTagBlockBytes == 0,
              "tag sections start on block boundaries");

}  // namespace rescue_common
