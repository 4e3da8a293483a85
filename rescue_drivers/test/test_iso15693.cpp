// ISO 15693 and the reader's serial framing: the CRC against its check value and against a real captured INVENTORY
// exchange (Proxmark3 trace), UID byte order, framing round trip, resynchronisation after garbage and corruption,
// and the emulated reader's inventory, read and write.
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "rescue_drivers/iso15693.h"

using namespace rescue_drivers::iso15693;

namespace {
// Proxmark3 tracelog records: u32 timestamp, u16 duration, u16 length (bit 15: tag response), data, parity bytes.
std::vector<std::pair<bool, std::vector<uint8_t>>> readTrace(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::pair<bool, std::vector<uint8_t>>> out;
  size_t p = 0;
  while (p + 8 <= b.size()) {
    const uint16_t len = b[p + 6] | b[p + 7] << 8;
    const size_t n = len & 0x7FFF;
    if (p + 8 + n > b.size()) break;
    out.emplace_back((len & 0x8000) != 0, std::vector<uint8_t>(b.begin() + p + 8, b.begin() + p + 8 + n));
    p += 8 + n + (n + 7) / 8;
  }
  return out;
}
}  // namespace

TEST(Iso15693, CrcCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0x906E);  // CRC-16/ISO-IEC-15693 check
}

TEST(Iso15693, RealCapturedInventoryExchange) {
  const auto t = readTrace(std::string(TEST_DATA_DIR) + "/pm3_hf_15_reader.trace");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_FALSE(t[0].first);
  EXPECT_TRUE(t[1].first);
  EXPECT_TRUE(checkRfCrc(t[0].second));
  EXPECT_TRUE(checkRfCrc(t[1].second));
  EXPECT_EQ(t[0].second, airInventory()) << "our INVENTORY request is the real reader's";
  // Tag reply: flags, DSFID, UID LSB first, CRC.
  Uid u;
  std::copy(t[1].second.begin() + 2, t[1].second.begin() + 10, u.begin());
  EXPECT_EQ(uidToHex(u), "E00780983E796083");  // as the capture's notes print it
  Uid back;
  ASSERT_TRUE(uidFromHex("E00780983E796083", &back));
  EXPECT_EQ(back, u);
  // Any single flipped bit breaks the CRC.
  for (size_t i = 0; i < t[1].second.size() * 8; ++i) {
    auto f = t[1].second;
    f[i / 8] ^= static_cast<uint8_t>(1 << (i % 8));
    EXPECT_FALSE(checkRfCrc(f)) << "bit " << i;
  }
}

TEST(Iso15693, FramingRoundTripResyncAndCorruption) {
  Uid u;
  ASSERT_TRUE(uidFromHex("E007000100000001", &u));
  std::vector<uint8_t> data(8);
  for (int i = 0; i < 8; ++i) data[i] = static_cast<uint8_t>(i * 31);
  std::vector<uint8_t> stream;
  std::vector<std::vector<uint8_t>> sent;
  std::mt19937 rng(5);
  int good = 0;
  for (int k = 0; k < 40; ++k) {
    auto f = writeBlocksRequest(u, k % 60, data);
    if (k % 4 == 1)
      for (int j = 0; j < 7; ++j) stream.push_back(static_cast<uint8_t>(rng()));  // garbage
    if (k % 4 == 2)
      f[5] ^= 0x20;  // corrupt
    else
      ++good;
    stream.insert(stream.end(), f.begin(), f.end());
  }
  StreamParser p;
  int got = 0;
  for (size_t a = 0; a < stream.size();) {
    const size_t n = std::min<size_t>(stream.size() - a, 1 + rng() % 17);
    p.feed(stream.data() + a, n);
    a += n;
    Frame f;
    while (p.next(&f)) {
      ASSERT_EQ(f.code, WRITE_BLOCKS);
      ASSERT_EQ(f.data.size(), 18u);
      EXPECT_TRUE(std::equal(f.data.begin(), f.data.begin() + 8, u.begin()));
      EXPECT_TRUE(std::equal(f.data.begin() + 10, f.data.end(), data.begin()));
      ++got;
    }
  }
  EXPECT_EQ(got, good);
  EXPECT_GE(p.stats().bad_crc, 10u);
}

TEST(Iso15693, EmulatedReaderInventoryReadWrite) {
  ReaderDevice d;
  Uid a, b;
  uidFromHex("E007000100000001", &a);
  uidFromHex("E007000300000001", &b);
  auto ask = [&](const std::vector<uint8_t>& req) {
    StreamParser p;
    p.feed(req.data(), req.size());
    Frame cmd, reply;
    EXPECT_TRUE(p.next(&cmd));
    const auto bytes = d.handle(cmd);
    StreamParser q;
    q.feed(bytes.data(), bytes.size());
    EXPECT_TRUE(q.next(&reply));
    return reply;
  };
  std::vector<Uid> uids;
  std::string err;
  ASSERT_TRUE(parseInventory(ask(inventoryRequest()), &uids, &err)) << err;
  EXPECT_TRUE(uids.empty());
  d.field[a] = {};
  d.field[b] = {};
  ASSERT_TRUE(parseInventory(ask(inventoryRequest()), &uids, &err)) << err;
  EXPECT_EQ(uids.size(), 2u);
  const std::vector<uint8_t> data = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  ASSERT_TRUE(parseWriteBlocks(ask(writeBlocksRequest(a, 3, data)), &err)) << err;
  std::vector<uint8_t> back;
  ASSERT_TRUE(parseReadBlocks(ask(readBlocksRequest(a, 3, 3)), 3, &back, &err)) << err;
  EXPECT_EQ(std::vector<uint8_t>(back.begin(), back.begin() + 9), data);
  EXPECT_EQ(back[9], 0);  // padded to whole blocks
  ASSERT_TRUE(parseReadBlocks(ask(readBlocksRequest(b, 3, 1)), 1, &back, &err));
  EXPECT_EQ(back, std::vector<uint8_t>(4, 0)) << "the other tag is untouched";
  EXPECT_FALSE(parseReadBlocks(ask(readBlocksRequest(a, 62, 4)), 4, &back, &err)) << "past the tag's 64 blocks";
  d.field.erase(a);
  EXPECT_FALSE(parseReadBlocks(ask(readBlocksRequest(a, 0, 1)), 1, &back, &err));
  EXPECT_EQ(err, "no tag answered");
}
