// SCIP 2.0: the real URG-04LX-UG01 replies (VV, BM) parse with every checksum valid; the specification's encoding
// examples; device and parser round trip for GD and MD; corrupted, truncated and garbage-laden streams; clock sync.
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "rescue_drivers/scip2.h"

using namespace rescue_drivers::scip2;

namespace {
std::string readFile(const std::string& name) {
  std::ifstream f(std::string(TEST_DATA_DIR) + "/" + name, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
std::vector<Response> parseAll(const std::string& bytes, StreamParser* p) {
  p->feed(bytes.data(), bytes.size());
  std::vector<Response> out;
  Response r;
  while (p->next(&r)) out.push_back(r);
  return out;
}
}  // namespace

TEST(Scip2, EncodingExamplesOfTheSpecification) {
  uint32_t v;
  ASSERT_TRUE(decode("CB", 2, &v));
  EXPECT_EQ(v, 1234u);
  ASSERT_TRUE(decode("1Dh", 3, &v));
  EXPECT_EQ(v, 5432u);
  EXPECT_EQ(encode(1234, 2), "CB");
  EXPECT_EQ(encode(5432, 3), "1Dh");
  EXPECT_FALSE(decode("C\x7f", 2, &v));
  EXPECT_EQ(checksum("00"), 'P');  // the real status line "00P"
}

TEST(Scip2, RealVvReplyOfAUrg04lx) {
  const std::string bytes = readFile("urg04lx_ug01_VV_response.txt");
  ASSERT_FALSE(bytes.empty());
  StreamParser p;
  const auto rs = parseAll(bytes, &p);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(p.stats().bad_checksum, 0u);
  EXPECT_EQ(rs[0].echo, "VV");
  EXPECT_EQ(rs[0].status, "00");
  const auto m = decodeParameters(rs[0]);
  EXPECT_EQ(m.at("VEND"), "Hokuyo Automatic Co.,Ltd.");
  EXPECT_EQ(m.at("PROT"), "SCIP 2.0");
  EXPECT_EQ(m.at("SERI"), "H1510998");
}

TEST(Scip2, RealBmReplyAndCorruptedCopies) {
  const std::string bm = readFile("urg04lx_ug01_BM_response.txt");
  StreamParser p;
  auto rs = parseAll(bm, &p);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].echo, "BM");
  EXPECT_EQ(rs[0].status, "02");  // the laser was already on
  // A flipped bit in the VV reply's parameter lines is caught by its checksum; the next good reply still parses.
  std::string vv = readFile("urg04lx_ug01_VV_response.txt");
  std::string bad = vv;
  bad[20] ^= 0x04;
  StreamParser q;
  rs = parseAll(bad + vv, &q);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(q.stats().bad_checksum, 1u);
  EXPECT_EQ(decodeParameters(rs[0]).at("SERI"), "H1510998");
}

TEST(Scip2, DeviceAndParserRoundTripForGdAndMd) {
  SensorParameters sp;
  Device d(sp);
  StreamParser p;
  auto ask = [&](const std::string& cmd) { return parseAll(d.handle(cmd), &p); };
  auto pp = ask("PP");
  ASSERT_EQ(pp.size(), 1u);
  SensorParameters got;
  ASSERT_TRUE(sensorParameters(pp[0], &got));
  EXPECT_EQ(got.amin, 44);
  EXPECT_EQ(got.amax, 725);
  EXPECT_EQ(got.ares, 1024);
  EXPECT_EQ(got.dmax, 5600);
  std::vector<uint32_t> ranges(sp.amax - sp.amin + 1);
  for (size_t i = 0; i < ranges.size(); ++i) ranges[i] = 20 + (i * 37) % 5500;
  d.last_ranges = ranges;
  d.clock_ms = 123456;
  EXPECT_EQ(ask(gdCommand(44, 725, 1)).at(0).status, "10") << "GD with the laser off is refused";
  EXPECT_EQ(ask("BM").at(0).status, "00");
  auto gd = ask(gdCommand(44, 725, 1).substr(0, 12));
  ASSERT_EQ(gd.size(), 1u);
  ScanData s;
  std::string err;
  ASSERT_TRUE(decodeScan(gd[0], &s, &err)) << err;
  EXPECT_EQ(s.timestamp, 123456u);
  EXPECT_EQ(s.ranges, ranges);
  // MD, 3 scans, clustered by 2: the acknowledgement, then one reply per scan with the remaining count.
  auto md = ask(mdCommand(44, 725, 2, 0, 3).substr(0, 15));
  ASSERT_EQ(md.size(), 1u);
  EXPECT_EQ(md[0].status, "00");
  for (int k = 0; k < 4; ++k) {
    const std::string bytes = d.scanReply(ranges, 1000 + 100 * k);
    const auto r = parseAll(bytes, &p);
    if (k == 3) {
      EXPECT_TRUE(r.empty()) << "three scans were asked for";
      continue;
    }
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].status, "99");
    ASSERT_TRUE(decodeScan(r[0], &s, &err)) << err;
    EXPECT_EQ(s.remaining_scans, 2 - k);
    EXPECT_EQ(s.ranges.size(), 341u);  // (725 - 44) / 2 + 1
    EXPECT_EQ(s.ranges[0], std::min(ranges[0], ranges[1]));
  }
}

TEST(Scip2, GarbageTruncationAndCorruptionInAStream) {
  Device d;
  d.handle("BM");
  d.handle(mdCommand(44, 725, 1, 0, 0).substr(0, 15));
  std::vector<uint32_t> ranges(682, 1500);
  std::string stream;
  std::mt19937 rng(3);
  int expected = 0;
  for (int k = 0; k < 50; ++k) {
    std::string scan = d.scanReply(ranges, 100 * k);
    switch (k % 5) {
      case 0: ++expected; break;  // clean
      case 1:
        stream += "\x13\xff garbage \n";
        ++expected;
        break;                                                         // garbage before the frame
      case 2: scan[40] ^= 0x01; break;                                 // a flipped bit in the data: dropped
      case 3: scan = scan.substr(0, scan.size() / 2) + "\n\n"; break;  // truncated, then the next starts: dropped
      case 4:
        stream += "\x00\x00";
        ++expected;
        break;  // NULs
    }
    stream += scan;
  }
  StreamParser p;
  // Fed in random pieces, as a serial port delivers.
  std::vector<Response> got;
  for (size_t a = 0; a < stream.size();) {
    const size_t n = std::min<size_t>(stream.size() - a, 1 + rng() % 200);
    p.feed(stream.data() + a, n);
    a += n;
    Response r;
    while (p.next(&r)) got.push_back(r);
  }
  int scans = 0;
  for (const auto& r : got) {
    ScanData s;
    std::string err;
    if (decodeScan(r, &s, &err)) {
      ++scans;
      EXPECT_EQ(s.ranges, ranges) << "a corrupt reading came through";
    }
  }
  EXPECT_EQ(scans, expected);
  EXPECT_GE(p.stats().bad_checksum + p.stats().malformed, 20u);
}

TEST(Scip2, ClockSyncTakesTheLeastDelayedSampleAndUnrollsTheWrap) {
  ClockSync c(10);
  // Sensor clock 1000 s behind the host; delays of 5-30 ms.
  const double delays[] = {0.030, 0.005, 0.020, 0.012};
  double t = 0;
  for (int k = 0; k < 4; ++k) t = c.stamp(100 * k, 1000.0 + 0.1 * k + delays[k]);
  EXPECT_NEAR(t, 1000.0 + 0.3 + 0.005, 1e-9);
  // Across the 24-bit wrap the stamps keep increasing.
  ClockSync w;
  const double a = w.stamp(0xFFFFF0, 5000.0);
  const double b = w.stamp(0x000010, 5000.032);
  EXPECT_NEAR(b - a, 0.032, 1e-6);
}

TEST(Scip2, StatusIsTwoCharactersNotAParameterLine) {
  // Found by fuzzing (bench/fuzz_parsers): a status line "0;`" passed as status "0", because parameter lines may
  // carry their checksum after a ';' ("0" sums to 0x30, checksum '`'). A status has two characters: dropped.
  StreamParser p;
  const std::string bad = "BM\n0;`\n\n";
  p.feed(bad.data(), bad.size());
  Response r;
  EXPECT_FALSE(p.next(&r)) << "status '" << r.status << "'";
  EXPECT_EQ(p.stats().malformed, 1u);
  // The same reply with a proper status still parses.
  const std::string good = "BM\n00P\n\n";
  p.feed(good.data(), good.size());
  ASSERT_TRUE(p.next(&r));
  EXPECT_EQ(r.status, "00");
}
