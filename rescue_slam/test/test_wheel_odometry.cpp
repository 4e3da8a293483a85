// Wheel odometry: distance from the mean wheel travel, rotation from the IMU or the wheels, corrupt samples dropped.
#include <cmath>

#include <gtest/gtest.h>

#include "rescue_slam/wheel_odometry.h"

using rescue_slam::WheelIncrement;
using rescue_slam::WheelOdometry;

TEST(WheelOdometry, MeanTravelAndImuRotation) {
  WheelOdometry o;
  WheelIncrement inc;
  o.imuYaw(0.0, 0.10);
  EXPECT_EQ(o.encoders(0.0, {0, 0, 0, 0}, 1000.0, &inc), WheelOdometry::Result::FIRST);
  o.imuYaw(0.05, 0.12);
  ASSERT_EQ(o.encoders(0.05, {10, 12, 10, 16}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_NEAR(inc.d, 0.012, 1e-12);  // (10 + 12 + 10 + 16) / 4 ticks at 1000 ticks/m
  EXPECT_NEAR(inc.alpha, 0.02, 1e-12);
  EXPECT_TRUE(inc.rotation_from_imu);
  EXPECT_NEAR(inc.covariance(0, 0), 0.012 * 0.00816 * 0.00816, 1e-15);
}

TEST(WheelOdometry, RotationFromTheWheelsWhenTheImuIsStale) {
  WheelOdometry o;
  WheelIncrement inc;
  o.imuYaw(0.0, 0.0);
  o.encoders(0.0, {0, 0, 0, 0}, 1000.0, &inc);
  // No IMU message for 1 s: right wheels travelled 36 mm more than the left ones over a 0.36 m base -> 0.1 rad.
  ASSERT_EQ(o.encoders(1.0, {100, 136, 100, 136}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_FALSE(inc.rotation_from_imu);
  EXPECT_NEAR(inc.alpha, 0.1, 1e-12);
  EXPECT_GT(inc.covariance(1, 1), 10.0 * rescue_slam::motionCovariance(inc.d, inc.alpha, o.options().noise)(1, 1));
}

TEST(WheelOdometry, CounterWrapIsASmallStep) {
  WheelOdometry o;
  WheelIncrement inc;
  const int32_t near_max = 2147483640;
  o.encoders(0.0, {near_max, near_max, near_max, near_max}, 1000.0, &inc);
  const int32_t wrapped = static_cast<int32_t>(static_cast<uint32_t>(near_max) + 20u);  // 2147483660 wraps negative
  ASSERT_EQ(o.encoders(0.05, {wrapped, wrapped, wrapped, wrapped}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_NEAR(inc.d, 0.020, 1e-12);
}

TEST(WheelOdometry, DropsJumpsAndBadStampsAndKeepsGoing) {
  WheelOdometry o;
  WheelIncrement inc;
  o.encoders(0.0, {0, 0, 0, 0}, 1000.0, &inc);
  // 1 m in 50 ms is 20 m/s: a corrupt frame. It must not move the reference.
  EXPECT_EQ(o.encoders(0.05, {1000, 0, 0, 0}, 1000.0, &inc), WheelOdometry::Result::REJECTED_JUMP);
  EXPECT_EQ(o.encoders(0.05, {1, 1, 1, 1}, 0.0, &inc), WheelOdometry::Result::REJECTED_TIME);
  EXPECT_EQ(o.encoders(-1.0, {1, 1, 1, 1}, 1000.0, &inc), WheelOdometry::Result::REJECTED_TIME);  // older than the last
  ASSERT_EQ(o.encoders(0.10, {20, 20, 20, 20}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_NEAR(inc.d, 0.020, 1e-12);
  o.imuYaw(0.10, std::nan(""));  // ignored
  ASSERT_EQ(o.encoders(0.15, {40, 40, 40, 40}, 1000.0, &inc), WheelOdometry::Result::OK);
}

TEST(WheelOdometry, PairsEncodersWithTheYawAtTheirOwnStamp) {
  // The IMU turns at 1 rad/s; its samples arrive before and after the encoder samples, in any order of topics.
  WheelOdometry o;
  WheelIncrement inc;
  for (int k = 0; k <= 20; ++k) o.imuYaw(0.01 * k, 0.01 * k);
  o.encoders(0.025, {0, 0, 0, 0}, 1000.0, &inc);
  ASSERT_EQ(o.encoders(0.175, {10, 10, 10, 10}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_TRUE(inc.rotation_from_imu);
  EXPECT_NEAR(inc.alpha, 0.15, 1e-9);  // interpolated at 0.025 and 0.175 s, not the latest sample
  // Across +-pi the interpolation works on the unwrapped yaw.
  WheelOdometry w;
  w.imuYaw(0.0, M_PI - 0.01);
  w.imuYaw(0.02, -M_PI + 0.01);
  w.encoders(0.0, {0, 0, 0, 0}, 1000.0, &inc);
  ASSERT_EQ(w.encoders(0.01, {1, 1, 1, 1}, 1000.0, &inc), WheelOdometry::Result::OK);
  EXPECT_NEAR(inc.alpha, 0.01, 1e-9);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
