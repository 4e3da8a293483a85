// IncidentCommander (thesis 2.5.3) as an rviz panel: the team at a glance (kind, state, battery, tags left, distance,
// age of the last message; greyed when silent), high-level commands to the selected robot or all of them
// (rescue_msgs/HighLevelCommand on /<robot>/high_level_command), and the victim registry's victims with their crops,
// confirmed or discarded through ReviewVictim without ever blocking the GUI. Targets are assigned with the
// "Assign target" tool (rescue_gui/AssignTarget) on the robot selected here.
#pragma once

#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <map>
#include <memory>

#include <ros/ros.h>
#include <rescue_msgs/VictimList.h>
#include <rviz/panel.h>

#include "rescue_gui/operator.h"
#include "rescue_gui/team.h"
#include "rescue_gui/victims.h"
#include "team_source.h"

namespace rescue_gui {

class IncidentCommanderPanel : public rviz::Panel {
  Q_OBJECT
 public:
  explicit IncidentCommanderPanel(QWidget* parent = nullptr);
  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;
  // For the tests.
  QTableWidget* teamTable() const { return table_; }
  QListWidget* victimList() const { return victims_; }
  QPushButton* confirmButton() const { return confirm_; }
  QPushButton* discardButton() const { return discard_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* colorCrop() const { return color_; }
  bool selectAgent(const QString& name);
  const VictimListModel& victimModel() const { return model_; }

 public slots:
  void command(int which);  // rescue_gui::Command, to the selected robot
  void stopAll();
  void review(int action);  // 1 confirm, 2 discard, the selected victim

 private slots:
  void refresh();
  void onVictimRow(int row);
  void onAgentRow();

 private:
  void setTeam(const std::vector<TeamEntry>& team);
  void onVictims(const rescue_msgs::VictimListConstPtr& m);
  void showSelected();
  void reviewDone(bool ok, const QString& message);
  bool publishCommand(const std::string& robot, Command c, std::string* why);
  std::string selectedAgent() const;
  double now() const { return ros::WallTime::now().toSec(); }

  ros::NodeHandle nh_;
  QTableWidget* table_ = nullptr;
  QListWidget* victims_ = nullptr;
  QLabel *color_ = nullptr, *thermal_ = nullptr, *details_ = nullptr, *status_ = nullptr;
  QLineEdit* note_ = nullptr;
  QPushButton *confirm_ = nullptr, *discard_ = nullptr;
  QTimer* timer_ = nullptr;
  Team team_;
  std::vector<std::string> order_;
  std::map<std::string, ros::Publisher> high_level_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber victims_sub_;
  rescue_msgs::VictimListConstPtr last_list_;
  VictimListModel model_;
  std::string team_file_, review_service_ = "/station/review_victim", victims_topic_ = "/station/victims";
  bool review_pending_ = false;
};

}  // namespace rescue_gui
