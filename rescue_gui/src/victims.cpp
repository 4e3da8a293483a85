#include "rescue_gui/victims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rescue_gui {

std::string victimStateName(int state) {
  switch (state) {
    case 0: return "pending";
    case 1: return "confirmed";
    case 2: return "discarded";
    default: return "unknown";
  }
}

void VictimListModel::update(std::vector<VictimItem> victims) {
  std::sort(victims.begin(), victims.end(), [](const VictimItem& a, const VictimItem& b) { return a.id < b.id; });
  items_ = std::move(victims);
  if (row(selected_) < 0) selected_ = 0;
}

bool VictimListModel::select(uint32_t id) {
  if (row(id) < 0) return false;
  selected_ = id;
  return true;
}

const VictimItem* VictimListModel::selected() const {
  const int r = row(selected_);
  return r < 0 ? nullptr : &items_[r];
}

int VictimListModel::row(uint32_t id) const {
  if (id == 0) return -1;
  for (size_t i = 0; i < items_.size(); ++i)
    if (items_[i].id == id) return static_cast<int>(i);
  return -1;
}

uint32_t VictimListModel::nearest(double x, double y, double radius) const {
  uint32_t best = 0;
  double best_d = radius;
  for (const VictimItem& v : items_) {
    const double d = std::hypot(v.x - x, v.y - y);
    if (d <= best_d) best_d = d, best = v.id;
  }
  return best;
}

std::string VictimListModel::label(const VictimItem& v) {
  std::string agents;
  for (const std::string& a : v.agents) agents += (agents.empty() ? "" : ", ") + a;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "#%u %s %.2f ", v.id, victimStateName(v.state).c_str(), v.confidence);
  return buf + agents;
}

int VictimListModel::count(int state) const {
  return static_cast<int>(
      std::count_if(items_.begin(), items_.end(), [state](const VictimItem& v) { return v.state == state; }));
}

}  // namespace rescue_gui
