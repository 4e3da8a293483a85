// What the operator has selected, shared by the plugins of one rviz (the panels and the target tool live in one
// library and one process): the robot a click on the map sends, and the team as the panels know it.
#pragma once

#include <QObject>
#include <QString>

namespace rescue_gui {

class OperatorSelection : public QObject {
  Q_OBJECT
 public:
  static OperatorSelection& instance();
  QString robot() const { return robot_; }
  void setRobot(const QString& robot);
  // The target tool reports each target it sent (for the panel's log): the robot, the map point, and an error
  // ("" when sent).
  void reportTarget(const QString& robot, double x, double y, const QString& error) {
    emit targetSent(robot, x, y, error);
  }

 signals:
  void robotChanged(const QString& robot);
  void targetSent(const QString& robot, double x, double y, const QString& error);

 private:
  QString robot_;
};

}  // namespace rescue_gui
