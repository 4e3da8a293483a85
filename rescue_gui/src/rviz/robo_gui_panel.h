// RoboGui (thesis 2.5.3) as an rviz panel: one robot at a time, full control. The selected robot's colour camera
// with the head-up display over it, keyboard driving with a dead-man key (Space + W/A/S/D or the arrows), switching
// between robots that all stream at once, and an e-stop that sends zero commands to every robot.
#pragma once

#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <map>
#include <memory>

#include <ros/ros.h>
#include <rviz/panel.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Joy.h>

#include "rescue_drivers/joystick.h"

#include "hud_view.h"
#include "rescue_gui/operator.h"
#include "rescue_gui/team.h"
#include "team_source.h"

namespace rescue_gui {

class RoboGuiPanel : public rviz::Panel {
  Q_OBJECT
 public:
  explicit RoboGuiPanel(QWidget* parent = nullptr);
  ~RoboGuiPanel() override;
  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;
  // For the tests and the IncidentCommander: select a robot by name (false if it is not on the team).
  bool selectRobot(const QString& name);
  QString selectedRobot() const;
  bool estopEngaged() const { return estop_.engaged(); }
  HudView* hud() const { return hud_; }
  const Team& team() const { return team_; }
  long commandsSent() const { return commands_sent_; }  // drive commands published (any robot)

 public slots:
  void setEstop(bool engaged);

 protected:
  bool event(QEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  void focusOutEvent(QFocusEvent* e) override;

 private slots:
  void onRobotIndex(int index);
  void onJoy(const sensor_msgs::JoyConstPtr& m);
  void tick();
  void refreshList();

 private:
  struct RobotIo {
    AgentKind kind = AgentKind::UNKNOWN;
    ros::Publisher cmd_vel, lurker_cmd, high_level;
    std::vector<ros::Subscriber> heartbeat;  // odom, mcu_state
  };
  void setTeam(const std::vector<TeamEntry>& team);
  void subscribeSelected();
  void send(const std::string& robot, const Velocity& v);
  double now() const;

  ros::NodeHandle nh_;
  QComboBox* robots_ = nullptr;
  HudView* hud_ = nullptr;
  QPushButton* estop_button_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* timer_ = nullptr;
  QTimer* list_timer_ = nullptr;
  Team team_;
  std::map<std::string, RobotIo> io_;
  std::vector<std::string> robot_names_;  // robots only (responders take no drive commands)
  std::vector<ros::Subscriber> selected_subs_;
  KeyTeleop keys_;
  // The command post's joypad: rescue_drivers' Joy driver publishes on joy_topic_, the teleop mapping (dead man, axes,
  // scales) comes from /rescue_gui/pad (rescue_drivers/config/teleop.yaml), its joy_timeout is the pad's.
  std::string joy_topic_ = "/operator/joy";
  rescue_drivers::joystick::TeleopOptions pad_options_;
  PadTeleop pad_;
  ros::Subscriber joy_sub_;
  DriveSelector drive_;
  Estop estop_;
  double last_image_ = -1e300;
  std::string team_file_, pending_robot_, last_error_;
  long commands_sent_ = 0;
  int alpha_layer_ = HUD_RANGE_RING;  // the layer '[' and ']' change the opacity of (the last toggled)
};

}  // namespace rescue_gui
