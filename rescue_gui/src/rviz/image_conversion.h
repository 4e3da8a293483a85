// sensor_msgs/Image into a QImage for painting: bgr8, rgb8, mono8 (and 8UC1); anything else is refused with the
// reason, which the panels show in place of the picture.
#pragma once

#include <QImage>
#include <QString>
#include <sensor_msgs/Image.h>

namespace rescue_gui {

inline QImage toQImage(const sensor_msgs::Image& m, QString* error) {
  const bool mono = m.encoding == "mono8" || m.encoding == "8UC1";
  const bool bgr = m.encoding == "bgr8", rgb = m.encoding == "rgb8";
  if (!mono && !bgr && !rgb) {
    if (error) *error = QString("unsupported image encoding '%1'").arg(QString::fromStdString(m.encoding));
    return QImage();
  }
  const size_t ch = mono ? 1 : 3;
  if (m.width == 0 || m.height == 0 || m.step < m.width * ch || m.data.size() < size_t(m.step) * m.height) {
    if (error)
      *error =
          QString("corrupt image %1x%2 (step %3, %4 bytes)").arg(m.width).arg(m.height).arg(m.step).arg(m.data.size());
    return QImage();
  }
  QImage img(m.data.data(), int(m.width), int(m.height), int(m.step),
             mono ? QImage::Format_Grayscale8 : QImage::Format_RGB888);
  QImage out = bgr ? img.rgbSwapped() : img.copy();  // a deep copy: the message goes away
  if (error) error->clear();
  return out;
}

}  // namespace rescue_gui
