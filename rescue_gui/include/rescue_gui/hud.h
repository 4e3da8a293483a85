// RoboGui's head-up display over the selected robot's camera (thesis 2.5.3): which layers are shown and how opaque,
// and the geometry each layer draws, in the widget's pixels. Qt-free: the panel paints what these return.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace rescue_gui {

enum HudLayer : int {
  HUD_RANGE_RING = 0,  // laser ranges as a ring around the robot, seen from above
  HUD_ATTITUDE,        // artificial horizon from roll and pitch
  HUD_COMPASS,         // heading tape
  HUD_BATTERY,
  HUD_TAGS,      // tags left in the releaser
  HUD_LINK,      // age of the robot's messages at the command post
  HUD_FLIPPERS,  // the Lurker's flipper angles and touch sensors
  HUD_SLIP,      // slip state of the wheel odometry
  HUD_WATCHDOG,  // MCU watchdog trips and motors held
  HUD_THERMAL,   // the thermal camera as an inset
  HUD_LAYER_COUNT
};

std::string layerName(HudLayer l);
// Keys '1'..'9' and '0' toggle the layers in the order above; -1 for any other key.
int layerForKey(int key);

struct HudSettings {
  std::array<bool, HUD_LAYER_COUNT> visible;
  std::array<double, HUD_LAYER_COUNT> alpha;  // 0.1 .. 1
  HudSettings();
  void toggle(HudLayer l) { visible[l] = !visible[l]; }
  void setAlpha(HudLayer l, double a);
  // One line for the rviz config ("1101111111;0.80,0.80,..."); parse() leaves *this unchanged on a malformed text.
  std::string serialize() const;
  bool parse(const std::string& text);
};

struct RingPoint {
  double x = 0.0, y = 0.0;  // px in the widget
  double range = 0.0;       // m
  bool valid = false;       // false: no return (beyond range_max or invalid): drawn at the ring's rim, faint
};
// The scan seen from above with the robot at (cx, cy), x ahead pointing up the screen, y (left) to the left:
// a reading r at bearing a lies at radius_px * min(r, display_range) / display_range.
std::vector<RingPoint> rangeRing(const std::vector<float>& ranges, double angle_min, double angle_increment,
                                 double range_min, double range_max, double display_range, double cx, double cy,
                                 double radius_px);

struct Line {
  double x0, y0, x1, y1;
};
// The horizon across a w x h image for a camera of vertical field of view fov_v (rad) looking ahead: pitch (rad,
// nose down positive, REP 103 about y) moves it up, roll (rad, about x, right side down positive) tilts it.
Line horizon(double roll, double pitch, double w, double h, double fov_v);
// 0 .. 1 of a battery between empty_v and full_v (clamped; NaN stays NaN).
double batteryFraction(double volts, double empty_v, double full_v);

}  // namespace rescue_gui
