// The thesis' sighting ranges, end to end through the renderer and the vision: in the V-REP
// arena (5.3.1.1) the flat nest and source markers are seen from 100 to 150 cm, the beacons'
// markers from 150 to 175 cm; in the lab arena (5.3.2.1) the Bupimos see the nest and source
// markers on the walls from about 50 cm. Detected in most poses nearer, in none farther.
#include "forager/marker_sweep.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "forager/mujoco_util.h"
#include "forager/scene_config.h"

namespace forager {
namespace {

TEST(MarkerSweepTest, FlatMarkersAndBeaconsAreSeenWithinTheThesisRangesAndNeverBeyond) {
  InstallMujocoHandlers();
  const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/thesis_hsi.xml";
  std::string error;
  ModelPtr m = LoadModel(scene, &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), scene, &c, &error)) << error;
  MarkerSweepOptions o;
  o.distances = {0.5, 0.75, 1.0, 1.25, 1.5, 1.6, 1.85, 2.0, 2.5, 3.0};
  o.distance_offsets = {0.0};  // 8 directions x 2 marker turns
  std::vector<MarkerSighting> sightings;
  ASSERT_TRUE(SweepMarkers(m.get(), c, o, &sightings, &error)) << error;
  ASSERT_EQ(sightings.size(), 4u) << "nest, source, two beacons";
  for (const MarkerSighting& s : sightings) {
    const bool beacon = s.marker.rfind("beacon_", 0) == 0;
    const double sure = beacon ? 1.5 : 1.0, never = beacon ? 1.75 : 1.5;
    std::printf("%-8s (%s):", s.marker.c_str(), s.colour.c_str());
    for (size_t k = 0; k < s.distances.size(); ++k) {
      std::printf(" %.2f m %d/%d", s.distances[k], s.seen[k], s.poses[k]);
      // Beyond 2.44 m from the centre a marker straight along an axis lies beyond a fence.
      EXPECT_EQ(s.poses[k], s.distances[k] < 2.44 ? 16 : 8)
          << s.marker << " at " << s.distances[k] << " m";
      if (s.distances[k] <= sure) {
        EXPECT_GE(4 * s.seen[k], 3 * s.poses[k]) << s.marker << " at " << s.distances[k] << " m";
      } else if (s.distances[k] > never) {
        EXPECT_EQ(s.seen[k], 0) << s.marker << " at " << s.distances[k] << " m";
      }
    }
    std::printf("\n");
  }
}

// The Bupimo's wall markers stay on their walls and the robot stands in front of them, in the
// arena: 8 directions x 2 angles off the marker's normal. The hand-held beacons' range is not
// in the thesis: printed only (and the arena leaves room for them only within 0.89 m of the
// centre along the axes, 1.26 m along the diagonals).
TEST(MarkerSweepTest, BupimosSeeTheWallMarkersFromAbout50cmAndNeverBeyond) {
  InstallMujocoHandlers();
  const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/bupimo_hsi.xml";
  std::string error;
  ModelPtr m = LoadModel(scene, &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), scene, &c, &error)) << error;
  MarkerSweepOptions o;
  o.distances = {0.2, 0.3, 0.4, 0.45, 0.55, 0.6, 0.75, 1.0, 1.5, 1.75};
  o.distance_offsets = {0.0};
  std::vector<MarkerSighting> sightings;
  ASSERT_TRUE(SweepMarkers(m.get(), c, o, &sightings, &error)) << error;
  ASSERT_EQ(sightings.size(), 4u) << "nest, source, two beacons";
  for (const MarkerSighting& s : sightings) {
    const bool wall = s.marker == "nest" || s.marker == "source";
    EXPECT_EQ(s.hung, wall) << s.marker;
    std::printf("%-8s (%s):", s.marker.c_str(), s.colour.c_str());
    for (size_t k = 0; k < s.distances.size(); ++k) {
      std::printf(" %.2f m %d/%d", s.distances[k], s.seen[k], s.poses[k]);
      if (!wall) {
        // Round the robot at the centre, 0.89 m along an axis is the last pose inside.
        EXPECT_EQ(s.poses[k], s.distances[k] < 0.89   ? 16
                              : s.distances[k] < 1.26 ? 8
                                                      : 0)
            << s.marker << " at " << s.distances[k] << " m";
        continue;
      }
      // In front of the wall the robot fits at every distance (30 degrees off the normal at
      // 1.75 m leaves 6.5 cm to the side wall).
      EXPECT_EQ(s.poses[k], 16) << s.marker << " at " << s.distances[k] << " m";
      if (s.distances[k] <= 0.4) {
        EXPECT_GE(4 * s.seen[k], 3 * s.poses[k]) << s.marker << " at " << s.distances[k] << " m";
      } else if (s.distances[k] >= 0.55) {
        EXPECT_EQ(s.seen[k], 0) << s.marker << " at " << s.distances[k] << " m";
      }
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace forager
