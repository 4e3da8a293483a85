// Joypad input and teleoperation, ROS-free. The Linux joystick API (linux/joystick.h: 8-byte js_event records of
// time, value, type, number; the 0x80 bit marks the initial state the kernel sends on open) into a state of axes in
// [-1, 1] and buttons; and the teleop mapping: a dead-man button that must be held, axes to a velocity command (and
// to the Lurker's relay commands), flipper buttons, a dead zone.
#pragma once

#include <cstdint>
#include <vector>

namespace rescue_drivers {
namespace joystick {

struct Event {  // struct js_event
  uint32_t time_ms = 0;
  int16_t value = 0;
  uint8_t type = 0;  // 0x01 button, 0x02 axis, | 0x80 initial state
  uint8_t number = 0;
};
constexpr uint8_t kButton = 0x01, kAxis = 0x02, kInit = 0x80;
constexpr int kEventBytes = 8;

// Decodes one 8-byte record (little endian, as the kernel writes it on x86 and ARM).
Event decode(const uint8_t* bytes);
void encode(const Event& e, uint8_t* bytes);

struct State {
  std::vector<float> axes;   // [-1, 1]; the kernel's -32767..32767 (the value -32768 clips to -1)
  std::vector<int> buttons;  // 0 / 1
  bool changed = false;      // since the last take
};
// Applies an event; false for a record that is not a button or an axis, or a number beyond max_index (ignored).
bool apply(const Event& e, State* s, int max_index = 64);

struct TeleopOptions {
  int deadman_button = 4;  // must be held to drive (left shoulder of the usual pads)
  int axis_linear = 1, axis_angular = 0;
  double scale_linear = 0.5;   // m/s at full deflection
  double scale_angular = 1.0;  // rad/s
  double deadzone = 0.1;       // |axis| below: 0
  int flipper_front_up = 3, flipper_front_down = 0, flipper_rear_up = 2, flipper_rear_down = 1;
  double track_threshold = 0.3;  // Lurker relays: a track runs when its mixed command passes this
};
struct TeleopCommand {
  bool active = false;  // dead man held
  double linear = 0.0, angular = 0.0;
  int left_track = 0, right_track = 0, front_flipper = 0, rear_flipper = 0;  // -1, 0, 1
};
TeleopCommand teleop(const State& s, const TeleopOptions& o);

}  // namespace joystick
}  // namespace rescue_drivers
