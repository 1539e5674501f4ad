// The thesis' sighting ranges (5.3.1.1), end to end through the renderer and the vision: the
// flat nest and source markers are seen from 100 to 150 cm, the beacons' markers from 150 to
// 175 cm. Detected in most poses nearer, in none farther.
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
      std::printf(" %.2f m %d/%d", s.distances[k], s.seen[k], s.poses);
      if (s.distances[k] <= sure) {
        EXPECT_GE(4 * s.seen[k], 3 * s.poses) << s.marker << " at " << s.distances[k] << " m";
      } else if (s.distances[k] > never) {
        EXPECT_EQ(s.seen[k], 0) << s.marker << " at " << s.distances[k] << " m";
      }
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace forager
