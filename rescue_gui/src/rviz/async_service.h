// A ROS service call that never blocks the GUI: it runs on a thread of its own, waits at most `wait` for the service
// to appear, and hands the outcome to `done` on the GUI thread (through qApp's event loop, which outlives any panel or
// tool; `owner`'s QPointer says whether the caller still exists, else the answer is dropped).
#pragma once

#include <QApplication>
#include <QPointer>
#include <QString>
#include <functional>
#include <string>
#include <thread>

#include <ros/ros.h>

namespace rescue_gui {

// done(called, srv, error): called false with error ("<what> (<service>) is not there" or "the call ... failed")
// when the service could not be reached; true with the response filled in otherwise.
template <class Service, class Owner>
void callServiceAsync(Owner* owner, const std::string& service, const std::string& what, Service srv,
                      std::function<void(Owner*, bool, const Service&, const QString&)> done,
                      ros::Duration wait = ros::Duration(2.0)) {
  QPointer<Owner> self(owner);
  std::thread([self, service, what, srv, done, wait]() mutable {
    QString error;
    bool called = false;
    if (!ros::service::waitForService(service, wait))
      error = QString::fromStdString(what + " (" + service + ") is not there");
    else if (!ros::service::call(service, srv))
      error = QString::fromStdString("the call to " + service + " failed");
    else
      called = true;
    QMetaObject::invokeMethod(
        qApp,
        [self, called, srv, error, done] {
          if (self) done(self.data(), called, srv, error);
        },
        Qt::QueuedConnection);
  }).detach();
}

}  // namespace rescue_gui
