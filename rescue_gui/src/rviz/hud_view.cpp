#include "hud_view.h"

#include <QPainter>
#include <QPainterPath>
#include <cmath>

namespace rescue_gui {

namespace {
QColor withAlpha(QColor c, double a) {
  c.setAlphaF(std::max(0.0, std::min(1.0, a)));
  return c;
}
}  // namespace

HudView::HudView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(320, 240);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void HudView::setImage(const QImage& img, const QString& error) {
  image_ = img;
  image_error_ = error;
}

QRect HudView::ringRect() const {
  const int s = std::min(width(), height()) / 3;
  return QRect(width() - s - 10, height() - s - 10, s, s);
}

QRect HudView::thermalRect() const {
  const int w = width() / 4, h = w * 3 / 4;
  return QRect(10, height() - h - 10, w, h);
}

void HudView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::black);
  const bool stale = !(image_age_ <= 2.0);
  if (!image_.isNull()) {
    p.drawImage(rect(), image_);
  } else {
    p.setPen(Qt::white);
    p.drawText(rect(), Qt::AlignCenter, image_error_.isEmpty() ? QString("no camera image") : image_error_);
  }
  if (stale && !image_.isNull()) {  // never frozen on the last image without saying so
    p.fillRect(rect(), QColor(60, 60, 60, 170));
    p.setPen(Qt::white);
    p.drawText(
        rect(), Qt::AlignCenter,
        std::isfinite(image_age_) ? QString("no image for %1 s").arg(image_age_, 0, 'f', 1) : QString("no image"));
  }
  const auto& s = settings_;
  const auto& d = data_;
  QFont f = p.font();
  f.setPointSize(9);
  p.setFont(f);
  // Top bar: robot and text layers, on a dark strip so that they read over a bright image.
  p.fillRect(QRect(0, 0, width(), 58), QColor(0, 0, 0, 110));
  int x = 8;
  auto text = [&](HudLayer layer, const QString& t, QColor c) {
    if (!s.visible[layer]) return;
    p.setPen(withAlpha(c, s.alpha[layer]));
    p.drawText(x, 16, t);
    x += p.fontMetrics().horizontalAdvance(t) + 14;
  };
  p.setPen(Qt::white);
  p.drawText(x, 16, label_);
  x += p.fontMetrics().horizontalAdvance(label_) + 14;
  if (d.have_mcu) {
    const double frac = batteryFraction(d.battery_v, 21.0, 25.2);
    text(HUD_BATTERY, QString("battery %1 V").arg(d.battery_v, 0, 'f', 1),
         std::isfinite(frac) && frac < 0.2 ? QColor(255, 60, 60) : QColor(255, 255, 255));
    text(HUD_TAGS, QString("tags %1").arg(d.tags_left), QColor(255, 255, 0));
    if (d.watchdog_tripped || !d.motors_enabled)
      text(HUD_WATCHDOG, d.watchdog_tripped ? "WATCHDOG" : "motors held", QColor(255, 60, 60));
  }
  text(HUD_LINK, std::isfinite(d.link_age) ? QString("link %1 s").arg(d.link_age, 0, 'f', 1) : QString("no link"),
       d.link_age < 1.0 ? QColor(120, 255, 120) : QColor(255, 160, 0));
  if (d.have_slip) text(HUD_SLIP, d.slip ? "SLIP" : "grip", d.slip ? QColor(255, 60, 60) : QColor(120, 255, 120));
  if (d.estop) {
    p.setPen(QColor(255, 0, 0));
    QFont big = f;
    big.setPointSize(16);
    big.setBold(true);
    p.setFont(big);
    p.drawText(rect(), Qt::AlignTop | Qt::AlignHCenter, "\nE-STOP");
    p.setFont(f);
  }
  // Attitude: the horizon and the roll / pitch numbers.
  if (s.visible[HUD_ATTITUDE] && d.have_imu) {
    const Line l = horizon(d.roll, d.pitch, width(), height(), 0.75);  // the cameras' 43 deg vertical field of view
    p.setPen(QPen(withAlpha(QColor(0, 200, 255), s.alpha[HUD_ATTITUDE]), 2));
    p.drawLine(QPointF(l.x0 + 0.3 * (l.x1 - l.x0), l.y0 + 0.3 * (l.y1 - l.y0)),
               QPointF(l.x0 + 0.7 * (l.x1 - l.x0), l.y0 + 0.7 * (l.y1 - l.y0)));
    p.drawText(8, 34,
               QString("roll %1  pitch %2").arg(d.roll * 180 / M_PI, 0, 'f', 0).arg(d.pitch * 180 / M_PI, 0, 'f', 0));
  }
  // Compass: heading as a tape across the top centre.
  if (s.visible[HUD_COMPASS] && d.have_imu) {
    const double deg = std::fmod(std::fmod(90.0 - d.yaw * 180.0 / M_PI, 360.0) + 360.0, 360.0);  // 0 = north (map +y)
    p.setPen(withAlpha(QColor(255, 255, 255), s.alpha[HUD_COMPASS]));
    p.drawText(QRect(0, 20, width(), 20), Qt::AlignHCenter, QString("heading %1°").arg(deg, 0, 'f', 0));
  }
  // Flippers (Lurker): angles and touch sensors.
  if (s.visible[HUD_FLIPPERS] && d.have_mcu && std::isfinite(d.front_flipper)) {
    p.setPen(withAlpha(QColor(255, 200, 100), s.alpha[HUD_FLIPPERS]));
    p.drawText(8, 52,
               QString("flippers front %1° rear %2°  touch %3")
                   .arg(d.front_flipper * 180 / M_PI, 0, 'f', 0)
                   .arg(d.rear_flipper * 180 / M_PI, 0, 'f', 0)
                   .arg(d.touch_pressed));
  }
  // Range ring: the scan from above, bottom right; pure green returns so that tests can find them.
  if (s.visible[HUD_RANGE_RING] && d.have_scan) {
    const QRect r = ringRect();
    const double radius = r.width() / 2.0;
    p.setPen(QPen(withAlpha(QColor(255, 255, 255), 0.5 * s.alpha[HUD_RANGE_RING]), 1));
    p.setBrush(withAlpha(QColor(0, 0, 0), 0.4 * s.alpha[HUD_RANGE_RING]));
    p.drawEllipse(r);
    const auto pts = rangeRing(d.ranges, d.angle_min, d.angle_increment, d.range_min, d.range_max, 4.0, r.center().x(),
                               r.center().y(), radius);
    p.setRenderHint(QPainter::Antialiasing, false);
    for (const RingPoint& q : pts) {
      if (!q.valid) continue;
      const QColor c = q.range < 0.5 ? QColor(255, 0, 0) : QColor(0, 255, 0);
      p.fillRect(QRectF(q.x - 1.5, q.y - 1.5, 3, 3), withAlpha(c, s.alpha[HUD_RANGE_RING]));
    }
    p.setRenderHint(QPainter::Antialiasing);
    p.setBrush(withAlpha(QColor(255, 255, 255), s.alpha[HUD_RANGE_RING]));
    p.drawEllipse(r.center(), 3, 3);  // the robot
  }
  if (s.visible[HUD_THERMAL] && !thermal_.isNull()) {
    p.setOpacity(s.alpha[HUD_THERMAL]);
    p.drawImage(thermalRect(), thermal_);
    p.setOpacity(1.0);
    p.setPen(QColor(255, 140, 0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(thermalRect());
  }
}

}  // namespace rescue_gui
