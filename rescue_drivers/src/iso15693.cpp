#include "rescue_drivers/iso15693.h"

#include <algorithm>
#include <cstdio>

namespace rescue_drivers {
namespace iso15693 {

uint16_t crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1) ? (crc >> 1) ^ 0x8408 : crc >> 1;
  }
  return static_cast<uint16_t>(~crc);
}

bool checkRfCrc(const std::vector<uint8_t>& f) {
  if (f.size() < 3) return false;
  const uint16_t c = crc16(f.data(), f.size() - 2);
  return f[f.size() - 2] == (c & 0xFF) && f[f.size() - 1] == (c >> 8);
}

std::string uidToHex(const Uid& uid) {
  std::string s;
  char b[3];
  for (int i = 7; i >= 0; --i) {
    std::snprintf(b, sizeof b, "%02X", uid[i]);
    s += b;
  }
  return s;
}

bool uidFromHex(const std::string& hex, Uid* out) {
  if (hex.size() != 16) return false;
  Uid u;
  for (int i = 0; i < 8; ++i) {
    unsigned v;
    if (std::sscanf(hex.substr(2 * i, 2).c_str(), "%2x", &v) != 1) return false;
    u[7 - i] = static_cast<uint8_t>(v);
  }
  *out = u;
  return true;
}

std::vector<uint8_t> frame(uint8_t code, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> f;
  f.reserve(data.size() + 5);
  f.push_back(kStx);
  f.push_back(static_cast<uint8_t>(data.size() + 1));  // code + data
  f.push_back(code);
  f.insert(f.end(), data.begin(), data.end());
  const uint16_t c = crc16(f.data() + 1, f.size() - 1);
  f.push_back(c & 0xFF);
  f.push_back(c >> 8);
  return f;
}

void StreamParser::feed(const uint8_t* data, size_t n) {
  buffer_.insert(buffer_.end(), data, data + n);
  if (buffer_.size() > 65536) {
    stats_.bytes_dropped += buffer_.size() - 1024;
    buffer_.erase(buffer_.begin(), buffer_.end() - 1024);
  }
}

bool StreamParser::next(Frame* out) {
  for (;;) {
    auto stx = std::find(buffer_.begin(), buffer_.end(), kStx);
    stats_.bytes_dropped += stx - buffer_.begin();
    buffer_.erase(buffer_.begin(), stx);
    if (buffer_.size() < 2) return false;
    const size_t len = buffer_[1];
    if (len == 0) {  // cannot be a frame: at least the code byte
      buffer_.erase(buffer_.begin());
      ++stats_.bytes_dropped;
      continue;
    }
    const size_t total = 2 + len + 2;
    if (buffer_.size() < total) return false;
    const uint16_t c = crc16(buffer_.data() + 1, 1 + len);
    if (buffer_[2 + len] != (c & 0xFF) || buffer_[3 + len] != (c >> 8)) {
      // Not a frame after all (or a damaged one): look for the next STX after this one.
      ++stats_.bad_crc;
      buffer_.erase(buffer_.begin());
      ++stats_.bytes_dropped;
      continue;
    }
    out->code = buffer_[2];
    out->data.assign(buffer_.begin() + 3, buffer_.begin() + 2 + len);
    buffer_.erase(buffer_.begin(), buffer_.begin() + total);
    ++stats_.frames;
    return true;
  }
}

std::vector<uint8_t> inventoryRequest() { return frame(INVENTORY, {}); }

std::vector<uint8_t> readBlocksRequest(const Uid& uid, int first_block, int count) {
  std::vector<uint8_t> d(uid.begin(), uid.end());
  d.push_back(static_cast<uint8_t>(first_block));
  d.push_back(static_cast<uint8_t>(std::clamp(count, 1, kMaxBlocksPerCommand) - 1));
  return frame(READ_BLOCKS, d);
}

std::vector<uint8_t> writeBlocksRequest(const Uid& uid, int first_block, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> d(uid.begin(), uid.end());
  const int count = static_cast<int>((data.size() + kBlockSize - 1) / kBlockSize);
  d.push_back(static_cast<uint8_t>(first_block));
  d.push_back(static_cast<uint8_t>(std::clamp(count, 1, kMaxBlocksPerCommand) - 1));
  d.insert(d.end(), data.begin(), data.end());
  d.resize(10 + count * kBlockSize, 0);  // whole blocks
  return frame(WRITE_BLOCKS, d);
}

namespace {
bool statusOk(const Frame& f, std::string* error) {
  if (f.code == OK) return true;
  if (error) {
    switch (f.code) {
      case NO_TAG: *error = "no tag answered"; break;
      case RF_ERROR: *error = "RF error (CRC or collision on the air)"; break;
      case TAG_ERROR:
        *error = "the tag reported an error" + (f.data.empty() ? std::string() : " 0x" + std::to_string(f.data[0]));
        break;
      case BAD_REQUEST: *error = "the reader refused the request"; break;
      default: *error = "unknown status " + std::to_string(f.code);
    }
  }
  return false;
}
}  // namespace

bool parseInventory(const Frame& f, std::vector<Uid>* uids, std::string* error) {
  uids->clear();
  if (f.code == NO_TAG) return true;  // an empty field is an answer
  if (!statusOk(f, error)) return false;
  if (f.data.empty() || f.data.size() != 1 + 9u * f.data[0]) {
    if (error) *error = "inventory reply of the wrong length";
    return false;
  }
  for (int i = 0; i < f.data[0]; ++i) {
    Uid u;
    std::copy(f.data.begin() + 2 + 9 * i, f.data.begin() + 10 + 9 * i, u.begin());
    uids->push_back(u);
  }
  return true;
}

bool parseReadBlocks(const Frame& f, int count, std::vector<uint8_t>* data, std::string* error) {
  if (!statusOk(f, error)) return false;
  if (static_cast<int>(f.data.size()) != count * kBlockSize) {
    if (error) *error = "read reply of the wrong length";
    return false;
  }
  *data = f.data;
  return true;
}

bool parseWriteBlocks(const Frame& f, std::string* error) { return statusOk(f, error); }

std::vector<uint8_t> airInventory() {
  std::vector<uint8_t> f = {0x26, 0x01, 0x00};  // flags: high data rate, inventory, 1 slot; INVENTORY; mask length 0
  const uint16_t c = crc16(f);
  f.push_back(c & 0xFF);
  f.push_back(c >> 8);
  return f;
}

std::vector<uint8_t> ReaderDevice::handle(const Frame& cmd) {
  auto uidAt = [&](Uid* u) {
    if (cmd.data.size() < 8) return false;
    std::copy(cmd.data.begin(), cmd.data.begin() + 8, u->begin());
    return true;
  };
  switch (cmd.code) {
    case INVENTORY: {
      if (field.empty()) return frame(NO_TAG, {});
      std::vector<uint8_t> d{static_cast<uint8_t>(std::min<size_t>(field.size(), 20))};
      int n = 0;
      for (const auto& kv : field) {
        if (n++ == 20) break;
        d.push_back(0x00);  // DSFID
        d.insert(d.end(), kv.first.begin(), kv.first.end());
      }
      return frame(OK, d);
    }
    case READ_BLOCKS:
    case WRITE_BLOCKS: {
      Uid u;
      if (!uidAt(&u) || cmd.data.size() < 10) return frame(BAD_REQUEST, {});
      auto it = field.find(u);
      if (it == field.end()) return frame(NO_TAG, {});
      const int first = cmd.data[8], count = cmd.data[9] + 1;
      if (first + count > blocks_per_tag) return frame(TAG_ERROR, {0x10});  // ISO 15693 error: block not available
      auto& mem = it->second;
      mem.resize(blocks_per_tag * kBlockSize, 0);
      if (cmd.code == READ_BLOCKS)
        return frame(
            OK, std::vector<uint8_t>(mem.begin() + first * kBlockSize, mem.begin() + (first + count) * kBlockSize));
      if (cmd.data.size() != 10u + count * kBlockSize) return frame(BAD_REQUEST, {});
      std::copy(cmd.data.begin() + 10, cmd.data.end(), mem.begin() + first * kBlockSize);
      return frame(OK, {});
    }
    default: return frame(BAD_REQUEST, {});
  }
}

}  // namespace iso15693
}  // namespace rescue_drivers
