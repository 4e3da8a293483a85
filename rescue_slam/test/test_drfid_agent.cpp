// The DRFID agent's read-merge-write state machine against tags held in memory: what a visit writes, what the
// agent learns only after its write, failed reads and writes, damaged and foreign images, giving up, a second
// agent learning through the tag, the radio exchange and the local correction.
#include <map>

#include <gtest/gtest.h>

#include "rescue_slam/drfid_agent.h"

using namespace rescue_slam;

namespace {

// Tags as a reader would see them: uid -> memory.
struct Tags {
  std::map<std::string, std::vector<uint8_t>> memory;
  std::vector<uint8_t>& operator[](const std::string& uid) {
    auto& m = memory[uid];
    if (m.empty()) m.assign(256, 0);
    return m;
  }
};

DrfidOwnEdge edge(const std::string& from, const std::string& to, double t, double dx, double dy = 0.0) {
  DrfidOwnEdge e;
  e.from_uid = from;
  e.to_uid = to;
  e.t_to = t;
  e.d = Eigen::Vector3d(dx, dy, 0.0);
  e.covariance = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  return e;
}

// One whole visit with the tag's I/O succeeding or failing as told. Returns true if the agent committed.
bool visit(DrfidAgent& a, Tags& tags, const std::string& uid, bool read_ok = true, bool write_ok = true) {
  auto v = a.beginVisit(uid);
  if (!v) return false;
  std::string why;
  auto bytes = a.afterRead(*v, read_ok, tags[uid], &why);
  if (!bytes) return false;
  if (write_ok) tags[uid] = *bytes;
  return a.afterWrite(*v, write_ok);
}

const std::string kA1 = "E0070000000000A1", kA2 = "E0070000000000A2";

DrfidAgentOptions options(const std::string& name, double x, double y, double yaw) {
  DrfidAgentOptions o;
  o.agent = name;
  o.start = Eigen::Vector3d(x, y, yaw);
  return o;
}

}  // namespace

TEST(DrfidAgent, AVisitWritesTheManagedEntryAndCommitsOnlyAfterTheWrite) {
  Tags tags;
  DrfidAgent a(options("zerg1", 0.0, 0.0, M_PI / 2));  // facing north
  ASSERT_TRUE(a.addEdge(edge("start/zerg1", kA1, 10.0, 2.0)));
  EXPECT_TRUE(a.detected(kA1, 10.1));
  auto v = a.beginVisit(kA1);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->read_length, 256);
  EXPECT_FALSE(a.beginVisit(kA1)) << "a second visit of the same tag while one is under way";
  std::string why;
  auto bytes = a.afterRead(*v, true, tags[kA1], &why);
  ASSERT_TRUE(bytes);
  EXPECT_TRUE(a.graph().entries().empty()) << "nothing is the agent's before the tag holds it";
  // The image holds one managed entry, north-aligned: 2 m ahead of a north-facing start is 2 m north.
  const auto image = decodeDrfid(*bytes, drfidKey(kA1), &why);
  ASSERT_TRUE(image) << why;
  ASSERT_EQ(image->entries.size(), 1u);
  EXPECT_TRUE(image->managed[0]);
  EXPECT_EQ(image->entries[0].from, drfidKey("start/zerg1"));
  EXPECT_NEAR(image->entries[0].d.x(), 0.0, 0.01);
  EXPECT_NEAR(image->entries[0].d.y(), 2.0, 0.01);
  EXPECT_EQ(image->counter, 1);
  tags[kA1] = *bytes;
  ASSERT_TRUE(a.afterWrite(*v, true));
  EXPECT_EQ(a.graph().entries().size(), 1u);
  EXPECT_FALSE(a.pending(kA1));
  EXPECT_EQ(a.stats().writes, 1u);
  // The local correction places the tag 2 m north of the start.
  ASSERT_TRUE(a.corrected().count(drfidKey(kA1)));
  EXPECT_NEAR(a.corrected().at(drfidKey(kA1)).y(), 2.0, 0.01);
  EXPECT_EQ(a.uidOf(drfidKey(kA1)), kA1);
}

TEST(DrfidAgent, FailedReadsAndWritesLeaveTheEdgePendingAndNothingMerged) {
  Tags tags;
  DrfidAgent a(options("zerg1", 0, 0, 0));
  a.addEdge(edge("start/zerg1", kA1, 10.0, 1.0));
  EXPECT_FALSE(visit(a, tags, kA1, false));  // read fails
  EXPECT_TRUE(a.pending(kA1));
  EXPECT_EQ(a.stats().read_retries, 1u);
  EXPECT_FALSE(visit(a, tags, kA1, true, false));  // write fails: the tag keeps its old (blank) image
  EXPECT_TRUE(a.pending(kA1));
  EXPECT_EQ(a.stats().write_retries, 1u);
  EXPECT_TRUE(a.graph().entries().empty());
  EXPECT_EQ(tags[kA1], std::vector<uint8_t>(256, 0));
  EXPECT_TRUE(visit(a, tags, kA1));  // the next pass succeeds
  EXPECT_EQ(a.graph().entries().size(), 1u);
}

TEST(DrfidAgent, ADamagedImageIsRewrittenAForeignOneLeftAlone) {
  Tags tags;
  DrfidAgent a(options("zerg1", 0, 0, 0));
  // A valid image of another tag (copied memory) is not ours to overwrite: the edge is not written there.
  DrfidTagImage other;
  other.tag = drfidKey(kA2);
  tags[kA1] = encodeDrfid(other, 256);
  const auto foreign = tags[kA1];
  a.addEdge(edge("start/zerg1", kA1, 10.0, 1.0));
  EXPECT_FALSE(visit(a, tags, kA1));
  EXPECT_EQ(tags[kA1], foreign);
  EXPECT_FALSE(a.pending(kA1));
  EXPECT_EQ(a.stats().foreign_skipped, 1u);
  EXPECT_EQ(a.stats().kept_unwritten, 1u);  // in the agent's own graph, on no tag
  // A damaged image of this tag (CRC) is rewritten with what the agent knows.
  DrfidTagImage own;
  own.tag = drfidKey(kA2);
  tags[kA2] = encodeDrfid(own, 256);
  tags[kA2][4] ^= 0x40;  // the counter: covered by the CRC
  a.addEdge(edge(kA1, kA2, 20.0, 1.0));
  EXPECT_TRUE(visit(a, tags, kA2));
  std::string why;
  EXPECT_TRUE(decodeDrfid(tags[kA2], drfidKey(kA2), &why)) << why;
  EXPECT_EQ(a.stats().rejected_images, 2u);
}

TEST(DrfidAgent, PendingEdgesOfOtherTagsAreGivenUpAfterTheirTime) {
  DrfidAgent a(options("zerg1", 0, 0, 0));
  a.addEdge(edge("start/zerg1", kA1, 10.0, 1.0));
  std::vector<std::string> given_up;
  EXPECT_FALSE(a.detected(kA2, 12.0, &given_up));  // within give_up_after (3 s)
  EXPECT_TRUE(given_up.empty());
  EXPECT_TRUE(a.detected(kA1, 12.5, &given_up));  // its own tag again: still pending
  EXPECT_FALSE(a.detected(kA2, 13.5, &given_up));
  ASSERT_EQ(given_up.size(), 1u);
  EXPECT_EQ(given_up[0], kA1);
  EXPECT_FALSE(a.pending(kA1));
  EXPECT_EQ(a.stats().given_up, 1u);
  // The agent's own measurement is not lost with the write: the edge is in its graph, and its tag placed.
  EXPECT_EQ(a.stats().kept_unwritten, 1u);
  ASSERT_EQ(a.graph().entries().size(), 1u);
  EXPECT_EQ(a.graph().entries()[0].to, drfidKey(kA1));
  EXPECT_TRUE(a.corrected().count(drfidKey(kA1)));
  EXPECT_FALSE(a.addEdge(edge("start/zerg1", kA1, std::nan(""), std::nan(""))));
}

TEST(DrfidAgent, ASecondAgentLearnsThroughTheTagAndCorrectsWithIt) {
  Tags tags;
  // The responder starts at (0, 0) facing east and walks 3 m to A1; the Zerg starts at (3, 4) facing south and
  // drives 4 m to A1, then 1 m on to A2 (east of A1 after a left turn).
  DrfidAgent responder(options("responder1", 0, 0, 0));
  DrfidAgent zerg(options("zerg1", 3, 4, -M_PI / 2));
  responder.addEdge(edge("start/responder1", kA1, 5.0, 3.0));
  ASSERT_TRUE(visit(responder, tags, kA1));
  zerg.addEdge(edge("start/zerg1", kA1, 8.0, 4.0));
  ASSERT_TRUE(visit(zerg, tags, kA1));
  // The Zerg now knows the responder's edge, which only the tag could have told it, and no entry twice.
  bool knows = false;
  for (const auto& e : zerg.graph().entries()) knows |= e.from == drfidKey("start/responder1");
  EXPECT_TRUE(knows);
  EXPECT_EQ(zerg.graph().entries().size(), 2u);
  EXPECT_NEAR(zerg.corrected().at(drfidKey(kA1)).x(), 3.0, 0.02);
  EXPECT_NEAR(zerg.corrected().at(drfidKey(kA1)).y(), 0.0, 0.02);
  // The responder's start, placed from the Zerg's start through the shared tag.
  EXPECT_NEAR(zerg.corrected().at(drfidKey("start/responder1")).x(), 0.0, 0.02);
  // The tag holds both managed entries.
  std::string why;
  const auto img = decodeDrfid(tags[kA1], drfidKey(kA1), &why);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->counter, 2);
  EXPECT_EQ(img->entries.size(), 2u);
}

TEST(DrfidAgent, RadioEntriesJoinByKeyOnce) {
  Tags tags;
  DrfidAgent a(options("zerg1", 0, 0, 0)), b(options("zerg2", 0, 1, 0));
  a.addEdge(edge("start/zerg1", kA1, 5.0, 2.0));
  ASSERT_TRUE(visit(a, tags, kA1));
  std::map<uint32_t, std::string> names{{drfidKey(kA1), kA1}};
  EXPECT_EQ(b.receive(a.graph().entries(), names), 1u);
  EXPECT_EQ(b.receive(a.graph().entries(), names), 0u);  // the same entries again add nothing
  EXPECT_EQ(b.stats().radio_entries, 1u);
  EXPECT_EQ(b.uidOf(drfidKey(kA1)), kA1);
  EXPECT_EQ(b.uidOf(drfidKey("start/zerg1"))[0], '*') << "known only by its key";
  DrfidEntry bad = a.graph().entries()[0];
  bad.counter = 9;
  bad.d.x() = std::nan("");
  EXPECT_EQ(b.receive({bad}, {}), 0u);
  EXPECT_EQ(DrfidAgent::keyOf(b.uidOf(drfidKey("start/zerg1"))), drfidKey("start/zerg1"));
}

TEST(DrfidAgent, WithoutTagMemoryTheEdgeGoesStraightIntoTheGraph) {
  DrfidAgentOptions o = options("zerg1", 0.0, 0.0, M_PI / 2);
  o.tag_memory = false;
  DrfidAgent a(o);
  EXPECT_FALSE(a.commitWithoutTag(kA1)) << "no edge of A1 waits yet";
  ASSERT_TRUE(a.addEdge(edge("start/zerg1", kA1, 10.0, 2.0)));
  ASSERT_TRUE(a.commitWithoutTag(kA1));
  ASSERT_EQ(a.graph().entries().size(), 1u);
  const DrfidEntry& e = a.graph().entries()[0];
  EXPECT_EQ(e.from, drfidKey("start/zerg1"));
  EXPECT_EQ(e.to, drfidKey(kA1));
  EXPECT_NEAR(e.d.y(), 2.0, 0.01) << "north-aligned as on a tag";
  EXPECT_FALSE(a.pending(kA1));
  EXPECT_EQ(a.stats().writes, 0u) << "nothing was written";
  ASSERT_TRUE(a.corrected().count(drfidKey(kA1)));
  EXPECT_NEAR(a.corrected().at(drfidKey(kA1)).y(), 2.0, 0.01);
  EXPECT_FALSE(a.commitWithoutTag(kA1)) << "committed once";
}
