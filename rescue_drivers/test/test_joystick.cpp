// Joystick records and the teleop mapping: byte layout by hand, initial-state events, out-of-range numbers ignored,
// axis scaling and clipping, dead zone, the dead-man button, the Lurker's relay mix and flippers; the drivers'
// reconnection back-off.
#include <gtest/gtest.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/joystick.h"

using namespace rescue_drivers::joystick;

TEST(Joystick, RecordLayoutAndState) {
  // time 0x01020304 ms, value -2 (0xFFFE), axis with the init bit, number 3.
  const uint8_t b[8] = {0x04, 0x03, 0x02, 0x01, 0xFE, 0xFF, 0x82, 0x03};
  const Event e = decode(b);
  EXPECT_EQ(e.time_ms, 0x01020304u);
  EXPECT_EQ(e.value, -2);
  EXPECT_EQ(e.type, 0x82);
  EXPECT_EQ(e.number, 3);
  uint8_t back[8];
  encode(e, back);
  EXPECT_TRUE(std::equal(b, b + 8, back));
  State s;
  ASSERT_TRUE(apply(e, &s));
  ASSERT_EQ(s.axes.size(), 4u);
  EXPECT_NEAR(s.axes[3], -2.0 / 32767, 1e-9);
  Event full{0, -32768, kAxis, 0};
  apply(full, &s);
  EXPECT_FLOAT_EQ(s.axes[0], -1.0f);
  EXPECT_TRUE(apply(Event{0, 1, kButton, 5}, &s));
  EXPECT_EQ(s.buttons.at(5), 1);
  EXPECT_FALSE(apply(Event{0, 1, kButton, 200}, &s)) << "a button number beyond the pad's is ignored";
  EXPECT_FALSE(apply(Event{0, 1, 0x04, 1}, &s)) << "not a button or an axis";
}

TEST(Joystick, TeleopNeedsTheDeadman) {
  TeleopOptions o;
  State s;
  apply(Event{0, 32767, kAxis, o.axis_linear}, &s);
  apply(Event{0, 1, kButton, o.flipper_front_up}, &s);
  TeleopCommand c = teleop(s, o);
  EXPECT_FALSE(c.active);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.front_flipper, 0) << "nothing moves without the dead man";
  apply(Event{0, 1, kButton, o.deadman_button}, &s);
  c = teleop(s, o);
  EXPECT_TRUE(c.active);
  EXPECT_NEAR(c.linear, o.scale_linear, 1e-9);
  EXPECT_EQ(c.left_track, 1);
  EXPECT_EQ(c.right_track, 1);
  EXPECT_EQ(c.front_flipper, 1);
  // A small deflection inside the dead zone is nothing; just past it, the command starts from zero.
  apply(Event{0, static_cast<int16_t>(0.05 * 32767), kAxis, o.axis_linear}, &s);
  EXPECT_EQ(teleop(s, o).linear, 0.0);
  apply(Event{0, static_cast<int16_t>(0.55 * 32767), kAxis, o.axis_linear}, &s);
  EXPECT_NEAR(teleop(s, o).linear, o.scale_linear * 0.5, 1e-3);
  // Turning on the spot: the tracks run opposite.
  apply(Event{0, 0, kAxis, o.axis_linear}, &s);
  apply(Event{0, 32767, kAxis, o.axis_angular}, &s);
  c = teleop(s, o);
  EXPECT_EQ(c.left_track, -1);
  EXPECT_EQ(c.right_track, 1);
  EXPECT_NEAR(c.angular, o.scale_angular, 1e-9);
  apply(Event{0, 0, kButton, o.deadman_button}, &s);
  c = teleop(s, o);
  EXPECT_FALSE(c.active);
  EXPECT_EQ(c.left_track, 0);
  EXPECT_EQ(c.angular, 0.0);
}

TEST(Backoff, DoublesUpToTheMaximumAndResets) {
  rescue_drivers::Backoff b(0.2, 1.0);
  EXPECT_DOUBLE_EQ(b.delay(), 0.2);
  b.grow();
  EXPECT_DOUBLE_EQ(b.delay(), 0.4);
  b.wait([] { return false; });  // returns at once when told to stop, and still grows
  EXPECT_DOUBLE_EQ(b.delay(), 0.8);
  b.grow();
  EXPECT_DOUBLE_EQ(b.delay(), 1.0);
  b.reset();
  EXPECT_DOUBLE_EQ(b.delay(), 0.2);
}
