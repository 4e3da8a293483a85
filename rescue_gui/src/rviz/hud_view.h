// The RoboGui picture: the selected robot's colour camera, the head-up display drawn over it (rescue_gui/hud.h for
// what and where), a thermal inset; greyed with the age of the last image once the robot falls silent.
#pragma once

#include <QImage>
#include <QString>
#include <QWidget>
#include <vector>

#include "rescue_gui/hud.h"

namespace rescue_gui {

struct HudData {
  // Laser
  std::vector<float> ranges;
  double angle_min = 0.0, angle_increment = 0.0, range_min = 0.0, range_max = 0.0;
  bool have_scan = false;
  // IMU (rad)
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  bool have_imu = false;
  // MCU
  double battery_v = std::numeric_limits<double>::quiet_NaN();
  int tags_left = -1;
  double front_flipper = std::numeric_limits<double>::quiet_NaN(), rear_flipper = front_flipper;  // rad
  int touch_pressed = 0;  // touch sensors pressed, of 40
  bool watchdog_tripped = false, motors_enabled = true;
  bool have_mcu = false;
  bool slip = false, have_slip = false;
  double link_age = std::numeric_limits<double>::infinity();  // s since the robot's last message
  bool estop = false;
};

class HudView : public QWidget {
  Q_OBJECT
 public:
  explicit HudView(QWidget* parent = nullptr);
  void setImage(const QImage& img, const QString& error);
  void setThermal(const QImage& img) { thermal_ = img; }
  void setImageAge(double seconds) { image_age_ = seconds; }  // greyed beyond 2 s
  HudData& data() { return data_; }
  HudSettings& settings() { return settings_; }
  void setRobotLabel(const QString& s) { label_ = s; }
  const QString& imageError() const { return image_error_; }
  bool hasImage() const { return !image_.isNull(); }
  // Where the HUD draws (in widget pixels), for the screenshot tests.
  QRect ringRect() const;
  QRect thermalRect() const;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QImage image_, thermal_;
  QString image_error_, label_;
  double image_age_ = std::numeric_limits<double>::infinity();
  HudData data_;
  HudSettings settings_;
};

}  // namespace rescue_gui
