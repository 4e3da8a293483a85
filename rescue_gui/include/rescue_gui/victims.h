// IncidentCommander's victim list (thesis 2.5.3): the registry's victims as rows and map crosses, the operator's
// selection kept across updates, the cross under a click. Qt-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rescue_gui {

struct VictimItem {
  uint32_t id = 0;
  int state = 0;            // rescue_msgs/VictimReport: PENDING 0, CONFIRMED 1, DISCARDED 2
  double x = 0.0, y = 0.0;  // m, map (corrected position)
  double confidence = 0.0;
  std::vector<std::string> agents;
  double first_seen = 0.0;  // s
  uint32_t detections = 0;
  bool has_color = false, has_thermal = false;
};

std::string victimStateName(int state);

class VictimListModel {
 public:
  // A new list from the registry; the selection stays on the same id if it is still listed. Rows are by id.
  void update(std::vector<VictimItem> victims);
  const std::vector<VictimItem>& items() const { return items_; }
  bool select(uint32_t id);  // false (selection unchanged) for an id not listed
  void clearSelection() { selected_ = 0; }
  const VictimItem* selected() const;
  int row(uint32_t id) const;  // -1 if not listed
  // The victim whose cross is nearest to (x, y) within radius (m), 0 if none.
  uint32_t nearest(double x, double y, double radius) const;
  // "#3 pending 0.92 zerg1, lurker1"
  static std::string label(const VictimItem& v);
  int count(int state) const;

 private:
  std::vector<VictimItem> items_;
  uint32_t selected_ = 0;
};

}  // namespace rescue_gui
