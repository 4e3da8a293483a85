// The RFID reader (Tagsys Medio S002 class, ISO 15693 at 13.56 MHz), both sides of its serial line, ROS-free.
// ISO 15693-3 requests and responses (inventory, read and write multiple blocks) with their CRC-16 (poly 0x8408
// reflected, init 0xFFFF, complemented; sent LSB first). The thesis gives no serial format for the reader, so the
// host <-> reader framing is ours (rescue_drivers/doc/rfid_protocol.md): STX, LEN, a command or status byte, data,
// CRC-16/ISO15693 over LEN..data (LSB first). A stream parser finds frames, checks the CRC and resynchronises on
// the next STX after garbage or a corrupt frame.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rescue_drivers {
namespace iso15693 {

uint16_t crc16(const uint8_t* data, size_t n);
inline uint16_t crc16(const std::vector<uint8_t>& d) { return crc16(d.data(), d.size()); }
// True if the last two bytes are the CRC (LSB first) of the rest, as on the air.
bool checkRfCrc(const std::vector<uint8_t>& frame);

using Uid = std::array<uint8_t, 8>;    // as transmitted: LSB first (the printed UID "E007..." is reversed)
std::string uidToHex(const Uid& uid);  // "E0078098 3E796083" style, most significant byte first, no spaces
bool uidFromHex(const std::string& hex, Uid* out);

constexpr uint8_t kStx = 0x02;
constexpr int kBlockSize = 4;  // bytes per block (Tagsys Ario: 64 blocks of 4 bytes = 2048 bit)
constexpr int kMaxBlocksPerCommand = 32;

// Host -> reader commands, reader -> host status.
enum Command : uint8_t { INVENTORY = 0x01, READ_BLOCKS = 0x23, WRITE_BLOCKS = 0x24, GET_INFO = 0x2B };
enum Status : uint8_t { OK = 0x00, NO_TAG = 0x01, RF_ERROR = 0x02, TAG_ERROR = 0x03, BAD_REQUEST = 0x04 };

std::vector<uint8_t> frame(uint8_t code, const std::vector<uint8_t>& data);

struct Frame {
  uint8_t code = 0;  // command (host -> reader) or status (reader -> host)
  std::vector<uint8_t> data;
};

struct ParserStats {
  unsigned long frames = 0, bad_crc = 0, bytes_dropped = 0;
};

class StreamParser {
 public:
  void feed(const uint8_t* data, size_t n);
  bool next(Frame* out);
  const ParserStats& stats() const { return stats_; }
  void clear() { buffer_.clear(); }

 private:
  std::vector<uint8_t> buffer_;
  ParserStats stats_;
};

// Requests (frames to send) and their replies.
std::vector<uint8_t> inventoryRequest();
std::vector<uint8_t> readBlocksRequest(const Uid& uid, int first_block, int count);
std::vector<uint8_t> writeBlocksRequest(const Uid& uid, int first_block, const std::vector<uint8_t>& data);
// Inventory reply: status OK, then count, then per tag DSFID and UID (8 bytes).
bool parseInventory(const Frame& f, std::vector<Uid>* uids, std::string* error);
bool parseReadBlocks(const Frame& f, int count, std::vector<uint8_t>* data, std::string* error);
bool parseWriteBlocks(const Frame& f, std::string* error);

// ISO 15693-3 air requests the reader sends to a tag, with the RF CRC (what the real capture shows).
std::vector<uint8_t> airInventory();

// The reader's side (emulator): the tags in the antenna field and their memory.
class ReaderDevice {
 public:
  std::map<Uid, std::vector<uint8_t>> field;  // tags in reach: UID -> memory (kBlockSize * blocks)
  int blocks_per_tag = 64;
  // The reply frame to one command frame.
  std::vector<uint8_t> handle(const Frame& command);
};

}  // namespace iso15693
}  // namespace rescue_drivers
