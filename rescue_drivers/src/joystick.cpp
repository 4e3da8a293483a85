#include "rescue_drivers/joystick.h"

#include <algorithm>
#include <cmath>

namespace rescue_drivers {
namespace joystick {

Event decode(const uint8_t* b) {
  Event e;
  e.time_ms = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  e.value = static_cast<int16_t>(b[4] | b[5] << 8);
  e.type = b[6];
  e.number = b[7];
  return e;
}

void encode(const Event& e, uint8_t* b) {
  for (int i = 0; i < 4; ++i) b[i] = static_cast<uint8_t>(e.time_ms >> (8 * i));
  b[4] = static_cast<uint8_t>(e.value & 0xFF);
  b[5] = static_cast<uint8_t>((static_cast<uint16_t>(e.value) >> 8) & 0xFF);
  b[6] = e.type;
  b[7] = e.number;
}

bool apply(const Event& e, State* s, int max_index) {
  const uint8_t type = e.type & ~kInit;
  if (e.number >= max_index || (type != kButton && type != kAxis)) return false;
  if (type == kButton) {
    if (s->buttons.size() <= e.number) s->buttons.resize(e.number + 1, 0);
    s->buttons[e.number] = e.value != 0;
  } else {
    if (s->axes.size() <= e.number) s->axes.resize(e.number + 1, 0.0f);
    s->axes[e.number] = std::max(-1.0f, e.value / 32767.0f);
  }
  s->changed = true;
  return true;
}

namespace {
double axis(const State& s, int i, double deadzone) {
  if (i < 0 || i >= static_cast<int>(s.axes.size())) return 0.0;
  const double v = s.axes[i];
  if (std::abs(v) < deadzone) return 0.0;
  // Rescaled past the dead zone, so that the command starts at 0 and still reaches full scale.
  return (v - std::copysign(deadzone, v)) / (1.0 - deadzone);
}
bool button(const State& s, int i) { return i >= 0 && i < static_cast<int>(s.buttons.size()) && s.buttons[i]; }
}  // namespace

TeleopCommand teleop(const State& s, const TeleopOptions& o) {
  TeleopCommand c;
  c.active = button(s, o.deadman_button);
  if (!c.active) return c;  // released: everything stops
  const double lin = axis(s, o.axis_linear, o.deadzone), ang = axis(s, o.axis_angular, o.deadzone);
  c.linear = o.scale_linear * lin;
  c.angular = o.scale_angular * ang;
  // Tracks: the differential mix of the two axes, thresholded into the relays' three states.
  const double left = lin - ang, right = lin + ang;
  auto relay = [&](double v) { return v > o.track_threshold ? 1 : v < -o.track_threshold ? -1 : 0; };
  c.left_track = relay(left);
  c.right_track = relay(right);
  c.front_flipper = button(s, o.flipper_front_up) ? 1 : button(s, o.flipper_front_down) ? -1 : 0;
  c.rear_flipper = button(s, o.flipper_rear_up) ? 1 : button(s, o.flipper_rear_down) ? -1 : 0;
  return c;
}

}  // namespace joystick
}  // namespace rescue_drivers
