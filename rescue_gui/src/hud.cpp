#include "rescue_gui/hud.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace rescue_gui {

std::string layerName(HudLayer l) {
  static const char* names[HUD_LAYER_COUNT] = {"range ring", "attitude", "compass", "battery",  "tags",
                                               "link",       "flippers", "slip",    "watchdog", "thermal"};
  return l >= 0 && l < HUD_LAYER_COUNT ? names[l] : "?";
}

int layerForKey(int key) {
  if (key >= '1' && key <= '9') return key - '1';
  if (key == '0') return 9;
  return -1;
}

HudSettings::HudSettings() {
  visible.fill(true);
  alpha.fill(0.8);
}

void HudSettings::setAlpha(HudLayer l, double a) {
  if (std::isfinite(a)) alpha[l] = std::min(1.0, std::max(0.1, a));
}

std::string HudSettings::serialize() const {
  std::string s;
  for (bool v : visible) s += v ? '1' : '0';
  s += ';';
  for (int i = 0; i < HUD_LAYER_COUNT; ++i) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%s%.2f", i ? "," : "", alpha[i]);
    s += buf;
  }
  return s;
}

bool HudSettings::parse(const std::string& text) {
  const size_t semi = text.find(';');
  if (semi != HUD_LAYER_COUNT) return false;
  HudSettings out;
  for (int i = 0; i < HUD_LAYER_COUNT; ++i) {
    if (text[i] != '0' && text[i] != '1') return false;
    out.visible[i] = text[i] == '1';
  }
  std::stringstream ss(text.substr(semi + 1));
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= HUD_LAYER_COUNT) return false;
    char* end = nullptr;
    const double a = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(a)) return false;
    out.setAlpha(static_cast<HudLayer>(i++), a);
  }
  if (i != HUD_LAYER_COUNT) return false;
  *this = out;
  return true;
}

std::vector<RingPoint> rangeRing(const std::vector<float>& ranges, double angle_min, double angle_increment,
                                 double range_min, double range_max, double display_range, double cx, double cy,
                                 double radius_px) {
  std::vector<RingPoint> out;
  if (!(display_range > 0.0) || !std::isfinite(angle_min) || !std::isfinite(angle_increment)) return out;
  out.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double a = angle_min + angle_increment * double(i);
    const double r = ranges[i];
    RingPoint p;
    p.valid = std::isfinite(r) && r >= range_min && r <= range_max;
    p.range = p.valid ? r : display_range;
    const double rho = radius_px * std::min(p.range, display_range) / display_range;
    // x ahead -> up (-y on screen); y left -> left (-x on screen).
    p.x = cx - rho * std::sin(a);
    p.y = cy - rho * std::cos(a);
    out.push_back(p);
  }
  return out;
}

Line horizon(double roll, double pitch, double w, double h, double fov_v) {
  // A camera pitched down sees the horizon higher in the image: offset = f * tan(pitch), f from the field of view.
  const double f = 0.5 * h / std::tan(0.5 * fov_v);
  const double cy = 0.5 * h - f * std::tan(pitch), cx = 0.5 * w, half = 0.5 * w;
  // Right side down (roll > 0): the world's horizon rises on the right of the image.
  const double dx = half * std::cos(roll), dy = half * std::sin(roll);
  return Line{cx - dx, cy + dy, cx + dx, cy - dy};
}

double batteryFraction(double volts, double empty_v, double full_v) {
  if (!std::isfinite(volts) || !(full_v > empty_v)) return std::numeric_limits<double>::quiet_NaN();
  return std::min(1.0, std::max(0.0, (volts - empty_v) / (full_v - empty_v)));
}

}  // namespace rescue_gui
