#include "rescue_explore/pose_memory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/crc.hpp>

namespace rescue_explore {

namespace {

uint16_t crc16(const std::vector<uint8_t>& section) {
  // CRC-16/CCITT-FALSE over the header without its CRC bytes, then the entries.
  boost::crc_ccitt_type crc;
  crc.process_bytes(section.data(), 6);
  if (section.size() > kPoseMemoryHeaderBytes)
    crc.process_bytes(section.data() + kPoseMemoryHeaderBytes, section.size() - kPoseMemoryHeaderBytes);
  return static_cast<uint16_t>(crc.checksum());
}

}  // namespace

PoseMemory::PoseMemory(const PoseMemoryOptions& options) : o_(options) {
  if (!(o_.resolution >= 0.01 && o_.resolution <= 2.55))
    throw std::invalid_argument("PoseMemoryOptions.resolution must lie in [0.01, 2.55] m (stored in cm in a byte)");
  if (!(o_.radius > 0.0)) throw std::invalid_argument("PoseMemoryOptions.radius must be positive");
}

bool PoseMemory::addVisit(const Eigen::Vector2d& tag, const Eigen::Vector2d& position) {
  const Eigen::Vector2d d = position - tag;
  if (!d.allFinite() || d.norm() > o_.radius) return false;
  const long dx = std::lround(d.x() / o_.resolution), dy = std::lround(d.y() / o_.resolution);
  if (std::labs(dx) > kPoseMemoryMaxOffset || std::labs(dy) > kPoseMemoryMaxOffset) return false;
  int& c = cells_[{static_cast<int>(dx), static_cast<int>(dy)}];
  c = std::min(kPoseMemoryMaxCount, c + 1);
  return true;
}

bool PoseMemory::merge(const PoseMemory& other) {
  if (std::fabs(other.o_.resolution - o_.resolution) > 1e-9) return false;
  for (const auto& [cell, c] : other.cells_) {
    int& mine = cells_[cell];
    mine = std::min(kPoseMemoryMaxCount, mine + c);
  }
  return true;
}

std::vector<VisitedPose> PoseMemory::visitedPoses(const Eigen::Vector2d& tag) const {
  std::vector<VisitedPose> out;
  out.reserve(cells_.size());
  for (const auto& [cell, c] : cells_)
    out.push_back({tag + Eigen::Vector2d(cell.first * o_.resolution, cell.second * o_.resolution), c});
  return out;
}

int PoseMemory::count(int dx, int dy) const {
  const auto it = cells_.find({dx, dy});
  return it == cells_.end() ? 0 : it->second;
}

int PoseMemory::capacity(int bytes) {
  return std::max(0, std::min(255, (bytes - kPoseMemoryHeaderBytes) / kPoseMemoryEntryBytes));
}

std::vector<uint8_t> PoseMemory::encode(int bytes, int* dropped) const {
  if (bytes < kPoseMemoryHeaderBytes) throw std::invalid_argument("PoseMemory::encode: fewer bytes than the header");
  std::vector<std::pair<std::pair<int, int>, int>> cells(cells_.begin(), cells_.end());
  const int keep = std::min(capacity(bytes), static_cast<int>(cells.size()));
  if (keep < static_cast<int>(cells.size()))
    std::stable_sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
      if (a.second != b.second) return a.second > b.second;
      return a.first.first * a.first.first + a.first.second * a.first.second <
             b.first.first * b.first.first + b.first.second * b.first.second;
    });
  if (dropped) *dropped = static_cast<int>(cells.size()) - keep;
  std::vector<uint8_t> s(kPoseMemoryHeaderBytes, 0);
  s[0] = 'R';
  s[1] = 'P';
  s[2] = 1;
  s[3] = static_cast<uint8_t>(keep);
  s[4] = static_cast<uint8_t>(std::lround(o_.resolution * 100.0));
  for (int k = 0; k < keep; ++k) {
    const auto& [cell, c] = cells[k];
    const uint16_t v = static_cast<uint16_t>(((cell.first & 0x1F) << 11) | ((cell.second & 0x1F) << 6) | (c & 0x3F));
    s.push_back(static_cast<uint8_t>(v >> 8));
    s.push_back(static_cast<uint8_t>(v & 0xFF));
  }
  const uint16_t crc = crc16(s);
  s[6] = static_cast<uint8_t>(crc >> 8);
  s[7] = static_cast<uint8_t>(crc & 0xFF);
  return s;
}

std::optional<PoseMemory> PoseMemory::decode(const std::vector<uint8_t>& bytes, std::string* error) {
  auto fail = [error](const std::string& why) -> std::optional<PoseMemory> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (bytes.size() < kPoseMemoryHeaderBytes) return fail("shorter than the pose-memory header");
  const bool all_zero = std::all_of(bytes.begin(), bytes.end(), [](uint8_t b) { return b == 0; });
  const bool all_ff = std::all_of(bytes.begin(), bytes.end(), [](uint8_t b) { return b == 0xFF; });
  if (all_zero || all_ff) return PoseMemory();
  if (bytes[0] != 'R' || bytes[1] != 'P') return fail("not a pose-memory section (magic)");
  if (bytes[2] != 1) return fail("pose-memory version " + std::to_string(bytes[2]) + " is not supported");
  const int n = bytes[3];
  if (bytes.size() < size_t(kPoseMemoryHeaderBytes + n * kPoseMemoryEntryBytes))
    return fail("pose-memory count " + std::to_string(n) + " exceeds the section");
  if (bytes[4] == 0) return fail("pose-memory resolution 0");
  std::vector<uint8_t> used(bytes.begin(), bytes.begin() + kPoseMemoryHeaderBytes + n * kPoseMemoryEntryBytes);
  const uint16_t stored = static_cast<uint16_t>((used[6] << 8) | used[7]);
  if (crc16(used) != stored) return fail("pose-memory CRC mismatch");
  PoseMemoryOptions o;
  o.resolution = bytes[4] / 100.0;
  PoseMemory m(o);
  for (int k = 0; k < n; ++k) {
    const uint16_t v = static_cast<uint16_t>((used[8 + 2 * k] << 8) | used[9 + 2 * k]);
    auto sign5 = [](int x) { return x >= 16 ? x - 32 : x; };
    const int dx = sign5((v >> 11) & 0x1F), dy = sign5((v >> 6) & 0x1F), c = v & 0x3F;
    if (c == 0) return fail("a pose-memory entry with count 0");
    int& mine = m.cells_[{dx, dy}];
    mine = std::min(kPoseMemoryMaxCount, mine + c);
  }
  return m;
}

}  // namespace rescue_explore
