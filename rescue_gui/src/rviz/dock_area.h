// A panel's default dock side from its config ("Dock Area": left, right, bottom). rviz docks every panel on the
// left and then restores the window's saved layout, so a user's own arrangement still wins over this default.
#pragma once

#include <QDockWidget>
#include <QMainWindow>
#include <QString>

namespace rescue_gui {

inline void placeDock(QWidget* panel, const QString& area) {
  QDockWidget* dock = nullptr;
  for (QWidget* w = panel->parentWidget(); w && !dock; w = w->parentWidget()) dock = qobject_cast<QDockWidget*>(w);
  QMainWindow* window = dock ? qobject_cast<QMainWindow*>(dock->parentWidget()) : nullptr;
  if (!window) return;
  const Qt::DockWidgetArea a = area == "right"    ? Qt::RightDockWidgetArea
                               : area == "bottom" ? Qt::BottomDockWidgetArea
                                                  : Qt::LeftDockWidgetArea;
  window->addDockWidget(a, dock);
}

}  // namespace rescue_gui
