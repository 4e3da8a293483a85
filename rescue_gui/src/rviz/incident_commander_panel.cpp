#include "incident_commander_panel.h"

#include <QApplication>
#include <QDateTime>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QShortcut>
#include <QSplitter>
#include <QVBoxLayout>
#include <cmath>

#include <nav_msgs/Odometry.h>
#include <pluginlib/class_list_macros.hpp>
#include <rescue_msgs/HighLevelCommand.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/ReviewVictim.h>

#include "async_service.h"
#include "dock_area.h"
#include "image_conversion.h"
#include "operator_selection.h"

namespace rescue_gui {

namespace {
enum Column { COL_NAME, COL_KIND, COL_STATE, COL_BATTERY, COL_TAGS, COL_DISTANCE, COL_AGE, COL_COUNT };
}

IncidentCommanderPanel::IncidentCommanderPanel(QWidget* parent) : rviz::Panel(parent) {
  table_ = new QTableWidget(0, COL_COUNT);
  table_->setHorizontalHeaderLabels(
      {"agent", "type", "state", "battery (V)", "tags left", "travelled (m)", "last msg (s)"});
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setMinimumHeight(170);
  table_->setToolTip("The team; select a robot for the commands and the Assign target tool (grey: silent > 2 s)");
  auto* buttons = new QHBoxLayout;
  struct B {
    const char* text;
    Command c;
    const char* key;
  };
  for (const B& b : {B{"Explore", Command::EXPLORE, "Ctrl+E"}, B{"Go home", Command::GO_HOME, "Ctrl+H"},
                     B{"Stop", Command::STOP, "Ctrl+S"}, B{"Climb stairs", Command::CLIMB_STAIRS, "Ctrl+L"}}) {
    auto* button = new QPushButton(b.text);
    button->setToolTip(QString("%1 the selected robot (%2)").arg(b.text).arg(b.key));
    const int which = static_cast<int>(b.c);
    connect(button, &QPushButton::clicked, this, [this, which] { command(which); });
    auto* sc = new QShortcut(QKeySequence(b.key), this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
    connect(sc, &QShortcut::activated, this, [this, which] { command(which); });
    buttons->addWidget(button);
  }
  auto* stop_all = new QPushButton("Stop all");
  stop_all->setToolTip("Stop every robot (Ctrl+Shift+S)");
  stop_all->setStyleSheet("QPushButton { background: #c00000; color: white; font-weight: bold }");
  connect(stop_all, &QPushButton::clicked, this, &IncidentCommanderPanel::stopAll);
  auto* sc = new QShortcut(QKeySequence("Ctrl+Shift+S"), this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
  connect(sc, &QShortcut::activated, this, &IncidentCommanderPanel::stopAll);
  buttons->addWidget(stop_all);

  victims_ = new QListWidget;
  victims_->setMinimumHeight(60);
  victims_->setToolTip("The registry's victims (numbered as on the map); select one to see its crops");
  color_ = new QLabel("colour crop");
  thermal_ = new QLabel("thermal crop");
  for (QLabel* l : {color_, thermal_}) {
    l->setFixedSize(100, 100);
    l->setAlignment(Qt::AlignCenter);
    l->setFrameShape(QFrame::Box);
  }
  details_ = new QLabel;
  details_->setWordWrap(true);
  note_ = new QLineEdit;
  note_->setPlaceholderText("note for the review (optional)");
  confirm_ = new QPushButton("Confirm");
  confirm_->setToolTip("Confirm the selected victim (Ctrl+Return)");
  discard_ = new QPushButton("Discard");
  discard_->setToolTip("Discard the selected victim as a false alarm (Ctrl+Delete)");
  connect(confirm_, &QPushButton::clicked, this, [this] { review(1); });
  connect(discard_, &QPushButton::clicked, this, [this] { review(2); });
  auto* c1 = new QShortcut(QKeySequence("Ctrl+Return"), this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
  connect(c1, &QShortcut::activated, this, [this] { review(1); });
  auto* c2 = new QShortcut(QKeySequence("Ctrl+Delete"), this, nullptr, nullptr, Qt::WidgetWithChildrenShortcut);
  connect(c2, &QShortcut::activated, this, [this] { review(2); });
  connect(victims_, &QListWidget::currentRowChanged, this, &IncidentCommanderPanel::onVictimRow);
  connect(table_, &QTableWidget::itemSelectionChanged, this, &IncidentCommanderPanel::onAgentRow);

  auto* crops = new QHBoxLayout;
  crops->addWidget(color_);
  crops->addWidget(thermal_);
  auto* review_row = new QHBoxLayout;
  review_row->addWidget(note_, 1);
  review_row->addWidget(confirm_);
  review_row->addWidget(discard_);
  auto* victim_box = new QGroupBox("Victims");
  auto* vl = new QVBoxLayout(victim_box);
  vl->addWidget(victims_, 1);
  vl->addLayout(crops);
  vl->addWidget(details_);
  vl->addLayout(review_row);
  auto* team_box = new QGroupBox("Team");
  auto* tl = new QVBoxLayout(team_box);
  tl->addWidget(table_, 1);
  tl->addLayout(buttons);
  status_ = new QLabel;
  status_->setWordWrap(true);
  auto* layout = new QVBoxLayout;
  layout->addWidget(team_box, 3);
  layout->addWidget(victim_box, 2);
  layout->addWidget(status_);
  setLayout(layout);
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &IncidentCommanderPanel::refresh);
  connect(&OperatorSelection::instance(), &OperatorSelection::targetSent, this,
          [this](const QString& robot, double x, double y, const QString& error) {
            if (!error.isEmpty()) {
              status_->setText("target not sent: " + error);
              return;
            }
            team_.setMode(robot.toStdString(), AgentMode::GOING_TO_TARGET);
            status_->setText(QString("%1: go to (%2, %3) in map").arg(robot).arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
          });
  confirm_->setEnabled(false);
  discard_->setEnabled(false);
}

void IncidentCommanderPanel::onInitialize() {
  std::string error;
  setTeam(loadTeam(team_file_, &error));
  if (!error.empty()) status_->setText(QString::fromStdString(error));
  victims_sub_ = nh_.subscribe(victims_topic_, 2, &IncidentCommanderPanel::onVictims, this);
  timer_->start(500);
}

void IncidentCommanderPanel::setTeam(const std::vector<TeamEntry>& team) {
  team_ = Team();
  order_.clear();
  high_level_.clear();
  subs_.clear();
  table_->setRowCount(0);
  for (const TeamEntry& a : team) {
    team_.addAgent(a.name, a.kind);
    order_.push_back(a.name);
    const std::string name = a.name;
    if (a.kind != AgentKind::RESPONDER)
      high_level_[name] = nh_.advertise<rescue_msgs::HighLevelCommand>(commandTopics(name, a.kind).high_level, 5);
    for (auto& sub : subscribeTeamFeed(nh_, &team_, name)) subs_.push_back(sub);
    const int row = table_->rowCount();
    table_->insertRow(row);
    for (int c = 0; c < COL_COUNT; ++c) table_->setItem(row, c, new QTableWidgetItem);
    table_->item(row, COL_NAME)->setText(QString::fromStdString(name));
    table_->item(row, COL_KIND)->setText(QString::fromStdString(kindName(a.kind)));
  }
  refresh();
}

bool IncidentCommanderPanel::selectAgent(const QString& name) {
  for (int r = 0; r < table_->rowCount(); ++r)
    if (table_->item(r, COL_NAME)->text() == name) {
      table_->selectRow(r);
      return true;
    }
  return false;
}

std::string IncidentCommanderPanel::selectedAgent() const {
  const auto rows = table_->selectionModel() ? table_->selectionModel()->selectedRows() : QModelIndexList();
  if (rows.isEmpty()) return "";
  return table_->item(rows.front().row(), COL_NAME)->text().toStdString();
}

void IncidentCommanderPanel::onAgentRow() {
  const std::string a = selectedAgent();
  if (!a.empty() && high_level_.count(a)) OperatorSelection::instance().setRobot(QString::fromStdString(a));
}

void IncidentCommanderPanel::refresh() {
  const double t = now();
  for (int r = 0; r < table_->rowCount() && r < int(order_.size()); ++r) {
    const AgentStatus* a = team_.find(order_[r]);
    if (!a) continue;
    const double age = team_.age(a->name, t);
    table_->item(r, COL_STATE)->setText(QString::fromStdString(modeName(team_.displayedMode(a->name, t))));
    table_->item(r, COL_BATTERY)->setText(std::isfinite(a->battery_v) ? QString::number(a->battery_v, 'f', 1) : "");
    table_->item(r, COL_TAGS)->setText(a->tags_left >= 0 ? QString::number(a->tags_left) : "");
    table_->item(r, COL_DISTANCE)->setText(QString::number(a->distance_m, 'f', 1));
    table_->item(r, COL_AGE)->setText(std::isfinite(age) ? QString::number(age, 'f', 1) : "never");
    const QColor fg = team_.stale(a->name, t) ? QColor(Qt::gray) : QColor(Qt::black);
    for (int c = 0; c < COL_COUNT; ++c) table_->item(r, c)->setForeground(fg);
  }
}

bool IncidentCommanderPanel::publishCommand(const std::string& robot, Command c, std::string* why) {
  const AgentStatus* a = team_.find(robot);
  HighLevel h;
  if (!a || !highLevelFor(c, a->kind, &h, why)) {
    if (!a && why) *why = "no agent '" + robot + "'";
    return false;
  }
  rescue_msgs::HighLevelCommand m;
  m.header.stamp = ros::Time::now();
  m.robot = robot;
  m.type = static_cast<uint8_t>(h.type);
  m.behavior = h.behavior;
  high_level_[robot].publish(m);
  team_.setMode(robot, c == Command::STOP ? AgentMode::STOPPED : AgentMode::EXPLORING);
  return true;
}

void IncidentCommanderPanel::command(int which) {
  const Command c = static_cast<Command>(which);
  const std::string robot = selectedAgent();
  std::string why;
  if (robot.empty())
    status_->setText("select a robot in the team list first");
  else if (!publishCommand(robot, c, &why))
    status_->setText(QString::fromStdString(commandName(c) + " not sent to " + robot + ": " + why));
  else
    status_->setText(QString::fromStdString(commandName(c) + " sent to " + robot));
}

void IncidentCommanderPanel::stopAll() {
  int n = 0;
  for (const std::string& r : order_) {
    std::string why;
    n += publishCommand(r, Command::STOP, &why);
  }
  status_->setText(QString("stop sent to %1 robots").arg(n));
}

void IncidentCommanderPanel::onVictims(const rescue_msgs::VictimListConstPtr& m) {
  last_list_ = m;
  std::vector<VictimItem> items;
  for (const auto& v : m->victims) {
    VictimItem i;
    i.id = v.id, i.state = v.state, i.confidence = v.confidence, i.agents = v.agents;
    i.x = v.corrected.point.x, i.y = v.corrected.point.y;
    if (!std::isfinite(i.x) || !std::isfinite(i.y)) i.x = v.position.point.x, i.y = v.position.point.y;
    i.first_seen = v.header.stamp.toSec(), i.detections = v.detections;
    i.has_color = !v.color.data.empty(), i.has_thermal = !v.thermal.data.empty();
    items.push_back(i);
  }
  model_.update(items);
  victims_->blockSignals(true);
  victims_->clear();
  for (const VictimItem& v : model_.items()) {
    auto* it = new QListWidgetItem(QString::fromStdString(VictimListModel::label(v)));
    it->setForeground(v.state == 1 ? QColor(0, 140, 0) : v.state == 2 ? QColor(Qt::gray) : QColor(200, 0, 0));
    victims_->addItem(it);
  }
  const VictimItem* sel = model_.selected();
  if (sel) victims_->setCurrentRow(model_.row(sel->id));
  victims_->blockSignals(false);
  showSelected();
}

void IncidentCommanderPanel::onVictimRow(int row) {
  if (row >= 0 && row < int(model_.items().size())) model_.select(model_.items()[row].id);
  showSelected();
}

void IncidentCommanderPanel::showSelected() {
  const VictimItem* v = model_.selected();
  confirm_->setEnabled(v && !review_pending_);
  discard_->setEnabled(v && !review_pending_);
  color_->setPixmap(QPixmap());
  thermal_->setPixmap(QPixmap());
  if (!v || !last_list_) {
    color_->setText("colour crop");
    thermal_->setText("thermal crop");
    details_->clear();
    return;
  }
  for (const auto& m : last_list_->victims)
    if (m.id == v->id) {
      QString error;
      const QImage c = v->has_color ? toQImage(m.color, &error) : QImage();
      if (!c.isNull())
        color_->setPixmap(QPixmap::fromImage(c).scaled(96, 96, Qt::KeepAspectRatio));
      else
        color_->setText(v->has_color ? error : "no colour crop");
      const QImage t = v->has_thermal ? toQImage(m.thermal, &error) : QImage();
      if (!t.isNull())
        thermal_->setPixmap(QPixmap::fromImage(t).scaled(96, 96, Qt::KeepAspectRatio));
      else
        thermal_->setText(v->has_thermal ? error : "no thermal crop");
    }
  QString agents;
  for (const auto& a : v->agents) agents += (agents.isEmpty() ? "" : ", ") + QString::fromStdString(a);
  // The time of day (UTC) of the first detection: what a commander compares with the radio log, not epoch seconds.
  const QString when =
      QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(v->first_seen * 1000.0), Qt::UTC).toString("HH:mm:ss");
  details_->setText(QString("#%1 %2 at (%3, %4) m; confidence %5; found by %6 at %7 UTC; %8 detections")
                        .arg(v->id)
                        .arg(QString::fromStdString(victimStateName(v->state)))
                        .arg(v->x, 0, 'f', 2)
                        .arg(v->y, 0, 'f', 2)
                        .arg(v->confidence, 0, 'f', 2)
                        .arg(agents)
                        .arg(when)
                        .arg(v->detections));
}

void IncidentCommanderPanel::review(int action) {
  const VictimItem* v = model_.selected();
  if (!v || review_pending_) return;
  review_pending_ = true;
  showSelected();
  status_->setText(QString("reviewing victim #%1 ...").arg(v->id));
  rescue_msgs::ReviewVictim srv;
  srv.request.id = v->id;
  srv.request.action = static_cast<uint8_t>(action);
  srv.request.note = note_->text().toStdString();
  callServiceAsync<rescue_msgs::ReviewVictim, IncidentCommanderPanel>(
      this, review_service_, "the victim registry", srv,
      [](IncidentCommanderPanel* p, bool called, const rescue_msgs::ReviewVictim& r, const QString& error) {
        p->reviewDone(called && r.response.success, called ? QString::fromStdString(r.response.message) : error);
      });
}

void IncidentCommanderPanel::reviewDone(bool ok, const QString& message) {
  review_pending_ = false;
  status_->setText(ok ? message : "review failed: " + message);
  status_->setStyleSheet(ok ? "" : "color: #c00000");
  if (ok) note_->clear();
  showSelected();
}

void IncidentCommanderPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString s;
  if (config.mapGetString("Dock Area", &s)) placeDock(this, s);
  if (config.mapGetString("TeamFile", &s) && s.toStdString() != team_file_) {
    team_file_ = s.toStdString();
    std::string error;
    setTeam(loadTeam(team_file_, &error));
    if (!error.empty()) status_->setText(QString::fromStdString(error));
  }
  if (config.mapGetString("ReviewService", &s) && !s.isEmpty()) review_service_ = s.toStdString();
  if (config.mapGetString("Agent", &s)) selectAgent(s);
}

void IncidentCommanderPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("TeamFile", QString::fromStdString(team_file_));
  config.mapSetValue("ReviewService", QString::fromStdString(review_service_));
  config.mapSetValue("Agent", QString::fromStdString(selectedAgent()));
}

}  // namespace rescue_gui

PLUGINLIB_EXPORT_CLASS(rescue_gui::IncidentCommanderPanel, rviz::Panel)
