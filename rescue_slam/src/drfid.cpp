#include "rescue_slam/drfid.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <boost/crc.hpp>

#include <Eigen/Dense>

#include "rescue_slam/pose_graph.h"

namespace rescue_slam {

uint32_t drfidKey(const std::string& uid) {
  auto fnv1a = [](const uint8_t* p, size_t n) {
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
    return h;
  };
  if (uid.rfind("start/", 0) == 0) return fnv1a(reinterpret_cast<const uint8_t*>(uid.data()), uid.size()) | 0x80000000u;
  std::vector<uint8_t> bytes;
  int nibble = -1;
  for (char c : uid) {
    int v = -1;
    if (c >= '0' && c <= '9')
      v = c - '0';
    else if (c >= 'a' && c <= 'f')
      v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
      v = c - 'A' + 10;
    if (v < 0) continue;
    if (nibble < 0)
      nibble = v;
    else
      bytes.push_back(static_cast<uint8_t>(nibble << 4 | v)), nibble = -1;
  }
  return fnv1a(bytes.data(), bytes.size()) & 0x7FFFFFFFu;
}

int drfidCapacity(int memory_bytes) {
  return std::max(0, std::min(16, (memory_bytes - kDrfidHeaderBytes) / kDrfidEntryBytes));
}

uint16_t crc16Ccitt(const uint8_t* data, size_t n) {
  boost::crc_ccitt_type crc;  // CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor
  crc.process_bytes(data, n);
  return crc.checksum();
}

// IEEE 754 binary16 through Eigen::half (round to nearest even): enough for covariances (3 significant digits).
uint16_t floatToHalf(float f) { return Eigen::numext::bit_cast<uint16_t>(Eigen::half(f)); }
float halfToFloat(uint16_t h) { return static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(h)); }

namespace {
void put16(std::vector<uint8_t>& b, size_t at, uint16_t v) { b[at] = v & 0xFF, b[at + 1] = v >> 8; }
void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = (v >> (8 * i)) & 0xFF;
}
uint16_t get16(const std::vector<uint8_t>& b, size_t at) { return static_cast<uint16_t>(b[at] | (b[at + 1] << 8)); }
uint32_t get32(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b[at + i]) << (8 * i);
  return v;
}
int16_t quantise(double v, double unit) {
  return static_cast<int16_t>(std::clamp(std::lround(v / unit), -32767L, 32767L));
}
uint16_t imageCrc(const std::vector<uint8_t>& b, size_t end) {
  // Over the header without its CRC field, and the entries.
  std::vector<uint8_t> all(b.begin(), b.begin() + 14);
  all.insert(all.end(), b.begin() + kDrfidHeaderBytes, b.begin() + end);
  return crc16Ccitt(all.data(), all.size());
}
}  // namespace

std::vector<uint8_t> encodeDrfid(const DrfidTagImage& img, int memory_bytes) {
  const int cap = drfidCapacity(memory_bytes);
  const int n = std::min<int>(cap, static_cast<int>(img.entries.size()));
  std::vector<uint8_t> b(static_cast<size_t>(std::max(memory_bytes, kDrfidHeaderBytes)), 0);
  b[0] = 'R', b[1] = 'D', b[2] = kDrfidVersion, b[3] = static_cast<uint8_t>(n), b[4] = img.counter;
  put32(b, 6, img.tag);
  uint16_t bitmap = 0;
  for (int i = 0; i < n; ++i)
    if (i < static_cast<int>(img.managed.size()) && img.managed[i]) bitmap |= static_cast<uint16_t>(1u << i);
  put16(b, 10, bitmap);
  for (int i = 0; i < n; ++i) {
    const DrfidEntry& e = img.entries[i];
    const size_t at = kDrfidHeaderBytes + static_cast<size_t>(i) * kDrfidEntryBytes;
    put32(b, at, e.from);
    put32(b, at + 4, e.to);
    b[at + 8] = e.counter;
    put16(b, at + 9, static_cast<uint16_t>(quantise(e.d.x(), 0.01)));
    put16(b, at + 11, static_cast<uint16_t>(quantise(e.d.y(), 0.01)));
    put16(b, at + 13, static_cast<uint16_t>(quantise(e.d.z(), 1e-4)));
    const double c[6] = {e.covariance(0, 0), e.covariance(0, 1), e.covariance(0, 2),
                         e.covariance(1, 1), e.covariance(1, 2), e.covariance(2, 2)};
    for (int k = 0; k < 6; ++k) put16(b, at + 15 + 2 * k, floatToHalf(static_cast<float>(c[k])));
  }
  put16(b, 14, imageCrc(b, kDrfidHeaderBytes + static_cast<size_t>(n) * kDrfidEntryBytes));
  return b;
}

std::optional<DrfidTagImage> decodeDrfid(const std::vector<uint8_t>& b, uint32_t expected_tag, std::string* error) {
  auto fail = [&](const char* why) -> std::optional<DrfidTagImage> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (b.size() < static_cast<size_t>(kDrfidHeaderBytes)) return fail("shorter than the header");
  const bool zeros = std::all_of(b.begin(), b.end(), [](uint8_t x) { return x == 0; });
  const bool ones = std::all_of(b.begin(), b.end(), [](uint8_t x) { return x == 0xFF; });
  if (zeros || ones) {
    DrfidTagImage blank;
    blank.tag = expected_tag;
    return blank;
  }
  if (b[0] != 'R' || b[1] != 'D') return fail("not a DRFID image (magic)");
  if (b[2] != kDrfidVersion) return fail("unknown DRFID version");
  const int n = b[3];
  if (n > drfidCapacity(static_cast<int>(b.size()))) return fail("entry count beyond the memory");
  const size_t end = kDrfidHeaderBytes + static_cast<size_t>(n) * kDrfidEntryBytes;
  if (get16(b, 14) != imageCrc(b, end)) return fail("CRC mismatch (corrupt memory)");
  DrfidTagImage img;
  img.tag = get32(b, 6);
  if (img.tag != expected_tag) return fail("image of another tag (foreign)");
  img.counter = b[4];
  const uint16_t bitmap = get16(b, 10);
  for (int i = 0; i < n; ++i) {
    const size_t at = kDrfidHeaderBytes + static_cast<size_t>(i) * kDrfidEntryBytes;
    DrfidEntry e;
    e.from = get32(b, at);
    e.to = get32(b, at + 4);
    e.counter = b[at + 8];
    e.d = Eigen::Vector3d(static_cast<int16_t>(get16(b, at + 9)) * 0.01, static_cast<int16_t>(get16(b, at + 11)) * 0.01,
                          static_cast<int16_t>(get16(b, at + 13)) * 1e-4);
    float c[6];
    for (int k = 0; k < 6; ++k) c[k] = halfToFloat(get16(b, at + 15 + 2 * k));
    e.covariance << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
    if (!e.covariance.allFinite()) return fail("non-finite covariance");
    img.entries.push_back(e);
    img.managed.push_back((bitmap >> i) & 1);
  }
  return img;
}

bool DrfidGraph::contains(const DrfidEntry& e) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const DrfidEntry& x) { return x.key() == e.key(); });
}

bool DrfidGraph::add(const DrfidEntry& e) {
  if (contains(e)) return false;
  entries_.push_back(e);
  return true;
}

void drfidVisit(DrfidTagImage* tag, uint32_t from, const Eigen::Vector3d& d, const Eigen::Matrix3d& cov,
                DrfidGraph* agent, int capacity) {
  auto has = [&](const DrfidEntry& e) {
    return std::any_of(tag->entries.begin(), tag->entries.end(),
                       [&](const DrfidEntry& x) { return x.key() == e.key(); });
  };
  auto makeRoom = [&]() {
    if (static_cast<int>(tag->entries.size()) < capacity) return true;
    // The oldest propagated entry goes first; a managed one only if there is nothing else.
    for (size_t i = 0; i < tag->entries.size(); ++i)
      if (!tag->managed[i]) {
        tag->entries.erase(tag->entries.begin() + i);
        tag->managed.erase(tag->managed.begin() + i);
        return true;
      }
    if (tag->entries.empty()) return false;
    tag->entries.erase(tag->entries.begin());
    tag->managed.erase(tag->managed.begin());
    return true;
  };
  DrfidEntry mine;
  mine.from = from;
  mine.to = tag->tag;
  mine.counter = tag->counter;
  mine.d = d;
  mine.covariance = cov;
  tag->counter = static_cast<uint8_t>(tag->counter + 1);
  if (capacity > 0 && makeRoom()) {
    tag->entries.push_back(mine);
    tag->managed.push_back(true);
  }
  // Propagated: what the agent knows and the tag does not, while there is room without evicting managed entries.
  for (const auto& e : agent->entries()) {
    if (has(e)) continue;
    if (static_cast<int>(tag->entries.size()) >= capacity) {
      const bool any_propagated = std::find(tag->managed.begin(), tag->managed.end(), false) != tag->managed.end();
      if (!any_propagated) break;
      makeRoom();
    }
    tag->entries.push_back(e);
    tag->managed.push_back(false);
  }
  agent->unite(tag->entries);
  agent->add(mine);
}

void northAlign(double heading_from, const Eigen::Vector3d& d, const Eigen::Matrix3d& cov, Eigen::Vector3d* d_map,
                Eigen::Matrix3d* cov_map) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const double c = std::cos(heading_from), s = std::sin(heading_from);
  r.topLeftCorner<2, 2>() << c, -s, s, c;
  *d_map = r * d;
  *cov_map = r * cov * r.transpose();
}

std::map<uint32_t, Eigen::Vector2d> drfidCorrectPositions(const DrfidGraph& graph, uint32_t anchor,
                                                          const Eigen::Vector2d& anchor_position,
                                                          const std::map<uint32_t, Eigen::Vector2d>& initial_guess) {
  // Only what is connected to the anchor can be placed.
  std::map<uint32_t, std::vector<uint32_t>> adjacent;
  for (const auto& e : graph.entries())
    if (e.d.allFinite() && e.covariance.allFinite()) {
      adjacent[e.from].push_back(e.to);
      adjacent[e.to].push_back(e.from);
    }
  std::map<uint32_t, int> id{{anchor, 0}};
  std::vector<uint32_t> queue{anchor};
  for (size_t q = 0; q < queue.size(); ++q)
    for (uint32_t n : adjacent[queue[q]])
      if (!id.count(n)) {
        id[n] = static_cast<int>(id.size());
        queue.push_back(n);
      }
  PoseGraph2D pg;
  for (const auto& kv : id) {
    auto g = initial_guess.find(kv.first);
    pg.vertices[kv.second] =
        g == initial_guess.end() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(g->second.x(), g->second.y(), 0.0);
  }
  pg.vertices[0] = Eigen::Vector3d(anchor_position.x(), anchor_position.y(), 0.0);
  pg.fixed.push_back(0);
  for (const auto& e : graph.entries()) {
    auto a = id.find(e.from), b = id.find(e.to);
    if (a == id.end() || b == id.end() || a->second == b->second) continue;
    PoseGraphEdge pe;
    pe.from = a->second;
    pe.to = b->second;
    pe.measurement = Eigen::Vector3d(e.d.x(), e.d.y(), 0.0);
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    c.topLeftCorner<2, 2>() =
        0.5 * (e.covariance.topLeftCorner<2, 2>() + e.covariance.topLeftCorner<2, 2>().transpose());
    c.topLeftCorner<2, 2>() += 1e-6 * Eigen::Matrix2d::Identity();  // a zero-length edge stays invertible
    c(2, 2) = 1e-6;  // all vertex headings stay 0: the edges are north-aligned, headings are not estimated
    pe.information = c.inverse();
    pg.edges.push_back(pe);
  }
  std::map<uint32_t, Eigen::Vector2d> out;
  if (pg.edges.empty()) {
    out[anchor] = anchor_position;
    return out;
  }
  PoseGraphOptimizerOptions o;
  o.linear_initialization = true;  // with headings 0 the linear solution is the answer; LM only confirms it
  PoseGraphOptimizer(o).optimize(&pg);
  for (const auto& kv : id) out[kv.first] = pg.vertices.at(kv.second).head<2>();
  return out;
}

}  // namespace rescue_slam
