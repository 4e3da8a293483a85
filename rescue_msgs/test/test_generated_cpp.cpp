// Every generated rescue_msgs C++ type compiles and survives a serialisation round trip.
#include "all_messages.h"
#include "filled_messages.h"

namespace {
// A message with a value of its own in every field survives serialisation: the copy equals it field by field and
// serialises to the same bytes, which differ from a default message's.
template <class M>
void expectFilledRoundTrip(const char* name) {
  namespace ser = ros::serialization;
  M m;
  filled::Filler f;
  filled::fill(m, f);
  const uint32_t n = ser::serializationLength(m);
  std::vector<uint8_t> a(n);
  ser::OStream oa(a.data(), n);
  ser::serialize(oa, m);
  M copy;
  ser::IStream in(a.data(), n);
  ser::deserialize(in, copy);
  EXPECT_TRUE(copy == m) << name << ": a field changed in the round trip";
  std::vector<uint8_t> b(ser::serializationLength(copy));
  ser::OStream ob(b.data(), b.size());
  ser::serialize(ob, copy);
  EXPECT_EQ(a, b) << name;
  const M d;
  std::vector<uint8_t> z(ser::serializationLength(d));
  ser::OStream oz(z.data(), z.size());
  ser::serialize(oz, d);
  if (f.count() > 0) EXPECT_NE(a, z) << name << ": filled looks like default";
}
}  // namespace

TEST(GeneratedCpp, EveryFieldOfEveryTypeSurvivesARoundTrip) {
#define RESCUE_CHECK_FILLED(T) expectFilledRoundTrip<T>(#T);
  FILLED_MESSAGE_TYPES(RESCUE_CHECK_FILLED)
#undef RESCUE_CHECK_FILLED
}

TEST(GeneratedCpp, EveryMessageRoundTrips) { checkAllMessagesRoundTrip(); }

TEST(GeneratedCpp, FilledEdgeRoundTripsWithValues) {
  rescue_msgs::RfidEdge e;
  e.agent = "zerg1";
  e.from_uid = "E0040100A1B2C3D4";
  e.to_uid = "E0040100A1B2C3D5";
  e.displacement.x = 1.5;
  e.displacement.theta = -0.25;
  e.covariance[4] = 0.01;
  e.kind = rescue_msgs::RfidEdge::LOOP;
  namespace ser = ros::serialization;
  const uint32_t n = ser::serializationLength(e);
  std::vector<uint8_t> buf(n);
  ser::OStream out(buf.data(), n);
  ser::serialize(out, e);
  rescue_msgs::RfidEdge back;
  ser::IStream in(buf.data(), n);
  ser::deserialize(in, back);
  EXPECT_EQ(back.to_uid, e.to_uid);
  EXPECT_DOUBLE_EQ(back.displacement.theta, -0.25);
  EXPECT_DOUBLE_EQ(back.covariance[4], 0.01);
  EXPECT_EQ(back.kind, rescue_msgs::RfidEdge::LOOP);
}

TEST(GeneratedCpp, ServicesHaveRequestAndResponse) {
  rescue_msgs::DeployTag srv;
  srv.response.remaining = 7;
  EXPECT_TRUE(roundTrips(srv.response));
  EXPECT_STREQ(ros::service_traits::datatype<rescue_msgs::DeployTag>(), "rescue_msgs/DeployTag");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
