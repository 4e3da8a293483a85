#include "operator_selection.h"

namespace rescue_gui {

OperatorSelection& OperatorSelection::instance() {
  static OperatorSelection s;
  return s;
}

void OperatorSelection::setRobot(const QString& robot) {
  if (robot == robot_) return;
  robot_ = robot;
  emit robotChanged(robot);
}

}  // namespace rescue_gui
