#include "robo_gui_panel.h"

#include <QHBoxLayout>
#include <QKeyEvent>
#include <QVBoxLayout>
#include <cmath>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <pluginlib/class_list_macros.hpp>
#include <rescue_msgs/HighLevelCommand.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/SlipState.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include "dock_area.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/node_options.h"
#include "image_conversion.h"
#include "operator_selection.h"

namespace rescue_gui {

RoboGuiPanel::RoboGuiPanel(QWidget* parent) : rviz::Panel(parent) {
  auto* top = new QHBoxLayout;
  robots_ = new QComboBox;
  robots_->setToolTip("The robot to drive and watch (each shows the age of its last message; grey: silent > 2 s)");
  estop_button_ = new QPushButton("E-STOP (Esc)");
  estop_button_->setCheckable(true);
  estop_button_->setStyleSheet(
      "QPushButton { background: #c00000; color: white; font-weight: bold; padding: 6px }"
      "QPushButton:checked { background: #ff2020 }");
  estop_button_->setToolTip("Esc: zero commands to every robot until released (click again or Shift+Esc)");
  top->addWidget(new QLabel("Robot"));
  top->addWidget(robots_, 1);
  top->addWidget(estop_button_);
  hud_ = new HudView;
  hud_->setToolTip(
      "Hold Space and W/A/S/D or the arrows to drive; 1-9, 0 toggle HUD layers; [ and ] set the last "
      "toggled layer's opacity");
  status_ = new QLabel;
  status_->setWordWrap(true);
  auto* layout = new QVBoxLayout;
  layout->addLayout(top);
  layout->addWidget(hud_, 1);
  layout->addWidget(status_);
  setLayout(layout);
  setFocusPolicy(Qt::StrongFocus);
  hud_->setFocusPolicy(Qt::ClickFocus);
  connect(robots_, qOverload<int>(&QComboBox::currentIndexChanged), this, &RoboGuiPanel::onRobotIndex);
  connect(estop_button_, &QPushButton::toggled, this, &RoboGuiPanel::setEstop);
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &RoboGuiPanel::tick);
  list_timer_ = new QTimer(this);
  connect(list_timer_, &QTimer::timeout, this, &RoboGuiPanel::refreshList);
}

RoboGuiPanel::~RoboGuiPanel() {
  // Leave nothing driving.
  for (const std::string& r : robot_names_) send(r, Velocity());
}

double RoboGuiPanel::now() const { return ros::WallTime::now().toSec(); }

void RoboGuiPanel::onInitialize() {
  try {
    const rescue_drivers::TeleopNodeOptions o =
        rescue_common::loadParameters(ros::NodeHandle("/rescue_gui/pad"), rescue_drivers::teleopParameters());
    pad_options_ = o.teleop;
    pad_ = PadTeleop(o.joy_timeout);
  } catch (const std::exception& e) {
    ROS_ERROR("RoboGui: /rescue_gui/pad: %s; the joypad uses the defaults", e.what());
  }
  joy_sub_ = nh_.subscribe<sensor_msgs::Joy>(joy_topic_, 5, &RoboGuiPanel::onJoy, this);
  std::string error;
  setTeam(loadTeam(team_file_, &error));
  if (!error.empty()) status_->setText(QString::fromStdString(error));
  timer_->start(50);        // 20 Hz: drive commands and the e-stop's zeros
  list_timer_->start(500);  // the list's ages and the HUD's repaint when images stop
}

void RoboGuiPanel::setTeam(const std::vector<TeamEntry>& team) {
  for (const std::string& r : robot_names_) send(r, Velocity());  // a new team: the old one stops first
  drive_.select("");
  robot_names_.clear();
  io_.clear();
  selected_subs_.clear();
  team_ = Team();
  robots_->blockSignals(true);
  robots_->clear();
  for (const TeamEntry& a : team) {
    team_.addAgent(a.name, a.kind);
    if (a.kind == AgentKind::RESPONDER) continue;
    robot_names_.push_back(a.name);
    RobotIo& io = io_[a.name];
    io.kind = a.kind;
    const CommandTopics t = commandTopics(a.name, a.kind);
    io.cmd_vel = nh_.advertise<geometry_msgs::Twist>(t.cmd_vel, 5);
    if (!t.lurker_cmd.empty()) io.lurker_cmd = nh_.advertise<rescue_msgs::LurkerCommand>(t.lurker_cmd, 5);
    io.high_level = nh_.advertise<rescue_msgs::HighLevelCommand>(t.high_level, 5);
    const std::string name = a.name;
    io.heartbeat = subscribeTeamFeed(nh_, &team_, name);  // whether selected or not
    robots_->addItem(QString::fromStdString(name));
  }
  robots_->blockSignals(false);
  int index = pending_robot_.empty() ? 0 : robots_->findText(QString::fromStdString(pending_robot_));
  if (robots_->count() > 0) {
    robots_->setCurrentIndex(std::max(0, index));
    onRobotIndex(robots_->currentIndex());
  }
}

bool RoboGuiPanel::selectRobot(const QString& name) {
  const int i = robots_->findText(name, Qt::MatchStartsWith);
  if (i < 0) return false;
  robots_->setCurrentIndex(i);
  onRobotIndex(i);
  return true;
}

QString RoboGuiPanel::selectedRobot() const { return QString::fromStdString(drive_.selected()); }

void RoboGuiPanel::onJoy(const sensor_msgs::JoyConstPtr& m) {
  rescue_drivers::joystick::State s;
  s.axes = m->axes;
  s.buttons = m->buttons;
  const rescue_drivers::joystick::TeleopCommand c = rescue_drivers::joystick::teleop(s, pad_options_);
  Velocity v;
  v.linear = c.linear, v.angular = c.angular;
  pad_.update(c.active, v, now());
}

void RoboGuiPanel::onRobotIndex(int index) {
  if (index < 0 || index >= int(robot_names_.size())) return;
  const std::string robot = robot_names_[index];
  if (robot == drive_.selected()) return;
  keys_.releaseAll();
  pad_.release();  // a pad held through the switch does not start the next robot
  for (const DriveOrder& o : drive_.select(robot)) send(o.robot, o.velocity);  // the previous robot stops
  subscribeSelected();
  OperatorSelection::instance().setRobot(QString::fromStdString(robot));
  Q_EMIT configChanged();
}

void RoboGuiPanel::subscribeSelected() {
  selected_subs_.clear();
  hud_->data() = HudData();
  hud_->setImage(QImage(), "waiting for the camera");
  hud_->setThermal(QImage());
  last_image_ = -1e300;
  const std::string r = "/" + drive_.selected();
  hud_->setRobotLabel(QString::fromStdString(drive_.selected()));
  selected_subs_.push_back(
      nh_.subscribe<sensor_msgs::Image>(r + "/camera_color/image_raw", 1, [this](const sensor_msgs::ImageConstPtr& m) {
        QString error;
        const QImage img = toQImage(*m, &error);
        hud_->setImage(img, error);
        if (!img.isNull()) last_image_ = now();
        hud_->update();
      }));
  selected_subs_.push_back(nh_.subscribe<sensor_msgs::Image>(
      r + "/camera_thermal/image_raw", 1, [this](const sensor_msgs::ImageConstPtr& m) {
        hud_->setThermal(toQImage(*m, nullptr));  // a bad thermal image: no inset, the colour camera goes on
      }));
  selected_subs_.push_back(
      nh_.subscribe<sensor_msgs::LaserScan>(r + "/scan", 1, [this](const sensor_msgs::LaserScanConstPtr& m) {
        HudData& d = hud_->data();
        d.ranges = m->ranges, d.angle_min = m->angle_min, d.angle_increment = m->angle_increment;
        d.range_min = m->range_min, d.range_max = m->range_max, d.have_scan = true;
      }));
  selected_subs_.push_back(
      nh_.subscribe<sensor_msgs::Imu>(r + "/imu/data", 1, [this](const sensor_msgs::ImuConstPtr& m) {
        const auto& q = m->orientation;
        if (!std::isfinite(q.x) || !std::isfinite(q.w) || (q.x == 0 && q.y == 0 && q.z == 0 && q.w == 0)) return;
        double roll, pitch, yaw;
        tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
        HudData& d = hud_->data();
        d.roll = roll, d.pitch = pitch, d.yaw = yaw, d.have_imu = true;
      }));
  selected_subs_.push_back(
      nh_.subscribe<rescue_msgs::McuState>(r + "/mcu_state", 1, [this](const rescue_msgs::McuStateConstPtr& m) {
        HudData& d = hud_->data();
        d.battery_v = m->battery_voltage, d.tags_left = m->tags_remaining;
        d.front_flipper = m->front_flipper_angle, d.rear_flipper = m->rear_flipper_angle;
        int pressed = 0;
        for (uint16_t b : m->touch_bits) pressed += __builtin_popcount(b);
        d.touch_pressed = pressed;
        d.watchdog_tripped = m->watchdog_tripped, d.motors_enabled = m->motors_enabled, d.have_mcu = true;
      }));
  selected_subs_.push_back(nh_.subscribe<rescue_msgs::SlipState>(
      r + "/slip_state", 1,
      [this](const rescue_msgs::SlipStateConstPtr& m) { hud_->data().slip = m->slip, hud_->data().have_slip = true; }));
}

void RoboGuiPanel::send(const std::string& robot, const Velocity& v) {
  auto it = io_.find(robot);
  if (it == io_.end()) return;
  geometry_msgs::Twist t;
  t.linear.x = v.linear;
  t.angular.z = v.angular;
  it->second.cmd_vel.publish(t);
  ++commands_sent_;
  if (it->second.lurker_cmd) {
    rescue_msgs::LurkerCommand l;
    l.header.stamp = ros::Time::now();
    const TrackRelays tr = lurkerTracks(v);
    l.left_track = static_cast<int8_t>(tr.left), l.right_track = static_cast<int8_t>(tr.right);
    it->second.lurker_cmd.publish(l);
  }
}

void RoboGuiPanel::setEstop(bool engaged) {
  if (engaged == estop_.engaged()) return;
  if (engaged) {
    estop_.engage();
    keys_.releaseAll();
    pad_.release();
  } else
    estop_.release();
  estop_button_->blockSignals(true);
  estop_button_->setChecked(engaged);
  estop_button_->blockSignals(false);
  hud_->data().estop = engaged;
  tick();  // the zeros go out now, not at the next tick
}

void RoboGuiPanel::tick() {
  const double t = now();
  for (const std::string& r : estop_.zeroTargets(robot_names_)) send(r, Velocity());
  for (const std::string& r : estop_.stopTargets(robot_names_)) {
    rescue_msgs::HighLevelCommand c;
    c.header.stamp = ros::Time::now();
    c.robot = r;
    c.type = rescue_msgs::HighLevelCommand::STOP;
    io_[r].high_level.publish(c);
  }
  for (const DriveOrder& o : drive_.tick(operatorCommand(keys_.command(t), pad_.command(t)), estop_.engaged())) {
    send(o.robot, o.velocity);
    team_.setMode(o.robot, o.velocity.isZero() ? AgentMode::EXPLORING : AgentMode::TELEOPERATED);
  }
}

void RoboGuiPanel::refreshList() {
  const double t = now();
  for (int i = 0; i < robots_->count() && i < int(robot_names_.size()); ++i) {
    const std::string& r = robot_names_[i];
    const double age = team_.age(r, t);
    robots_->setItemText(i, QString::fromStdString(r) +
                                (std::isfinite(age) ? QString("  (%1 s)").arg(age, 0, 'f', 1) : QString("  (silent)")));
    robots_->setItemData(i, team_.stale(r, t) ? QColor(Qt::gray) : QColor(Qt::black), Qt::ForegroundRole);
  }
  hud_->setImageAge(t - last_image_);
  hud_->data().link_age = team_.age(drive_.selected(), t);
  const Velocity v = operatorCommand(keys_.command(t), pad_.command(t));
  status_->setText(estop_.engaged() ? "E-STOP engaged: every robot gets zero commands"
                   : v.isZero()     ? QString("Hold Space + W/A/S/D%1 to drive %2")
                                      .arg(pad_.present(t) ? " (or the pad's dead man)" : "")
                                      .arg(selectedRobot())
                                : QString("driving %1: %2 m/s, %3 rad/s")
                                      .arg(selectedRobot())
                                      .arg(v.linear, 0, 'f', 2)
                                      .arg(v.angular, 0, 'f', 2));
  hud_->update();
}

namespace {
// The drive keys: W/A/S/D or the arrows, Space the dead man.
bool driveKeyOf(int key, DriveKey* k) {
  switch (key) {
    case Qt::Key_Space: *k = DriveKey::DEADMAN; return true;
    case Qt::Key_W:
    case Qt::Key_Up: *k = DriveKey::FORWARD; return true;
    case Qt::Key_S:
    case Qt::Key_Down: *k = DriveKey::BACKWARD; return true;
    case Qt::Key_A:
    case Qt::Key_Left: *k = DriveKey::LEFT; return true;
    case Qt::Key_D:
    case Qt::Key_Right: *k = DriveKey::RIGHT; return true;
    default: return false;
  }
}
}  // namespace

bool RoboGuiPanel::event(QEvent* e) {
  // The panel's keys are the panel's while it has the focus: rviz's window shortcuts (Esc among them) must not
  // take the e-stop or the drive keys away.
  if (e->type() == QEvent::ShortcutOverride) {
    const int key = static_cast<QKeyEvent*>(e)->key();
    DriveKey k;
    if (driveKeyOf(key, &k) || key == Qt::Key_Escape || key == Qt::Key_BracketLeft || key == Qt::Key_BracketRight) {
      e->accept();
      return true;
    }
  }
  return rviz::Panel::event(e);
}

void RoboGuiPanel::keyPressEvent(QKeyEvent* e) {
  DriveKey k;
  if (driveKeyOf(e->key(), &k)) {
    keys_.press(k, now());
    return;
  }
  if (e->key() == Qt::Key_Escape) {
    setEstop(!(e->modifiers() & Qt::ShiftModifier));
    return;
  }
  if (e->key() == Qt::Key_BracketLeft || e->key() == Qt::Key_BracketRight) {
    HudLayer l = static_cast<HudLayer>(alpha_layer_);
    hud_->settings().setAlpha(l, hud_->settings().alpha[l] + (e->key() == Qt::Key_BracketRight ? 0.1 : -0.1));
    hud_->update();
    Q_EMIT configChanged();
    return;
  }
  const int layer = e->text().isEmpty() ? -1 : layerForKey(e->text().at(0).toLatin1());
  if (layer >= 0 && !e->isAutoRepeat()) {
    hud_->settings().toggle(static_cast<HudLayer>(layer));
    alpha_layer_ = layer;
    hud_->update();
    Q_EMIT configChanged();
    return;
  }
  rviz::Panel::keyPressEvent(e);
}

void RoboGuiPanel::keyReleaseEvent(QKeyEvent* e) {
  if (e->isAutoRepeat()) return;  // a held key repeats press / release pairs; the press refreshed it
  DriveKey k;
  if (driveKeyOf(e->key(), &k))
    keys_.release(k, now());
  else
    rviz::Panel::keyReleaseEvent(e);
}

void RoboGuiPanel::focusOutEvent(QFocusEvent* e) {
  keys_.releaseAll();  // the keys' releases go elsewhere now: stop rather than drive on
  rviz::Panel::focusOutEvent(e);
}

void RoboGuiPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString s;
  if (config.mapGetString("Dock Area", &s)) placeDock(this, s);
  if (config.mapGetString("Robot", &s)) pending_robot_ = s.toStdString();
  if (config.mapGetString("TeamFile", &s) && s.toStdString() != team_file_) {
    team_file_ = s.toStdString();
    std::string error;
    setTeam(loadTeam(team_file_, &error));
    if (!error.empty()) status_->setText(QString::fromStdString(error));
  }
  if (config.mapGetString("JoyTopic", &s) && !s.isEmpty() && s.toStdString() != joy_topic_) {
    joy_topic_ = s.toStdString();
    joy_sub_ = nh_.subscribe<sensor_msgs::Joy>(joy_topic_, 5, &RoboGuiPanel::onJoy, this);
  }
  if (config.mapGetString("Hud", &s) && !hud_->settings().parse(s.toStdString()))
    ROS_WARN("RoboGui: HUD settings '%s' in the config are malformed; defaults used", s.toStdString().c_str());
  if (!pending_robot_.empty()) selectRobot(QString::fromStdString(pending_robot_));
}

void RoboGuiPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("Robot", selectedRobot());
  config.mapSetValue("TeamFile", QString::fromStdString(team_file_));
  config.mapSetValue("JoyTopic", QString::fromStdString(joy_topic_));
  config.mapSetValue("Hud", QString::fromStdString(hud_->settings().serialize()));
}

}  // namespace rescue_gui

PLUGINLIB_EXPORT_CLASS(rescue_gui::RoboGuiPanel, rviz::Panel)
