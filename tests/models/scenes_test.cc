// Tests of the MJCF scenes in models/: every scene compiles and steps without a warning, the
// thesis' dimensions and colours hold on the compiled model, and the SimBot drives and holds a
// puck the way the thesis' behaviours need (thesis 3.2, 5.1.3, 5.3).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "forager/drive.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Turns every MuJoCo warning into a test failure and every MuJoCo error into an exception (the
// default error handler would wait on stdin and exit).
class ModelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mju_user_error = [](const char* msg) { throw std::runtime_error(std::string(msg)); };
    mju_user_warning = [](const char* msg) { ADD_FAILURE() << "MuJoCo warning: " << msg; };
  }
  void TearDown() override {
    mju_user_error = nullptr;
    mju_user_warning = nullptr;
  }

  // Compiles a scene from the source tree; fails the test (returns null) on a compile error.
  static ModelPtr Load(const std::string& rel) {
    const std::string path = std::string(FORAGER_SOURCE_DIR) + "/" + rel;
    std::array<char, 1024> err{};
    ModelPtr m(mj_loadXML(path.c_str(), nullptr, err.data(), err.size()));
    EXPECT_NE(m, nullptr) << path << ": " << err.data();
    if (m) {
      EXPECT_STREQ(err.data(), "") << path << " compiled with a warning";
    }
    return m;
  }

  static int WarningCount(const mjData* d) {
    int n = 0;
    for (int i = 0; i < mjNWARNING; ++i) n += d->warning[i].number;
    return n;
  }
};

// --- Small helpers over the compiled model. ---------------------------------------------------

int GeomId(const mjModel* m, const std::string& name) {
  return mj_name2id(m, mjOBJ_GEOM, name.c_str());
}
int BodyId(const mjModel* m, const std::string& name) {
  return mj_name2id(m, mjOBJ_BODY, name.c_str());
}

// Full size (not half size) of a box geom along its own axes.
std::array<double, 3> BoxSize(const mjModel* m, int g) {
  return {2 * m->geom_size[3 * g], 2 * m->geom_size[3 * g + 1], 2 * m->geom_size[3 * g + 2]};
}

// The same three numbers, sorted, for orientation-free comparisons.
std::array<double, 3> Sorted(std::array<double, 3> a) {
  std::sort(a.begin(), a.end());
  return a;
}

// HSV hue in degrees of a geom's material colour.
double Hue(const float* rgba) {
  const double r = rgba[0], g = rgba[1], b = rgba[2];
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx - mn < 1e-9) return -1;  // grey: no hue
  double h;
  if (mx == r) {
    h = 60 * std::fmod((g - b) / (mx - mn), 6.0);
  } else if (mx == g) {
    h = 60 * ((b - r) / (mx - mn) + 2);
  } else {
    h = 60 * ((r - g) / (mx - mn) + 4);
  }
  return h < 0 ? h + 360 : h;
}
const float* GeomRgba(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  return mat >= 0 ? m->mat_rgba + 4 * mat : m->geom_rgba + 4 * g;
}
double GeomHue(const mjModel* m, int g) { return Hue(GeomRgba(m, g)); }
double GeomValue(const mjModel* m, int g) {
  const float* c = GeomRgba(m, g);
  return std::max({c[0], c[1], c[2]});
}
double GeomSaturation(const mjModel* m, int g) {
  const float* c = GeomRgba(m, g);
  const double mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]});
  return mx > 0 ? (mx - mn) / mx : 0;
}

// Angular distance between two hues in degrees.
double HueDistance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 360 - d);
}

int CountBodies(const mjModel* m, const std::string& prefix) {
  int n = 0;
  while (BodyId(m, prefix + std::to_string(n)) >= 0) ++n;
  return n;
}
std::string PuckName(int j) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "puck_%02d", j);
  return buf;
}

// The geom puck j touches with: its hull where the scene gives one, else its cylinder.
int ContactGeom(const mjModel* m, int j) {
  const int hull = GeomId(m, PuckName(j) + "_hull");
  return hull >= 0 ? hull : GeomId(m, PuckName(j));
}

// A geom's half height and whether it stands upright (its axis, or for a box one of its
// axes, vertical; a sphere always).
double HalfHeight(const mjModel* m, const mjData* d, int g, bool* upright) {
  const mjtNum* x = d->geom_xmat + 9 * g;  // row-major: column k is the geom's axis k
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      *upright = true;
      return s[0];
    case mjGEOM_CYLINDER:
      *upright = std::fabs(x[8]) > 1 - 1e-9;
      return s[1];
    case mjGEOM_BOX:
      for (int k = 0; k < 3; ++k) {
        if (std::fabs(x[6 + k]) > 1 - 1e-9) {
          *upright = true;
          return s[k];
        }
      }
      *upright = false;
      return 0;
    default:
      *upright = false;
      return 0;
  }
}

const mjtNum* Numeric(const mjModel* m, const std::string& key, int* size = nullptr) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, key.c_str());
  if (id < 0) return nullptr;
  if (size) *size = m->numeric_size[id];
  return m->numeric_data + m->numeric_adr[id];
}
std::string Text(const mjModel* m, const std::string& key) {
  const int id = mj_name2id(m, mjOBJ_TEXT, key.c_str());
  if (id < 0) return "";
  return std::string(m->text_data + m->text_adr[id]);
}

// Axis-aligned bounding box, in a body's frame, of every geom of that body's subtree.
std::array<double, 6> SubtreeBox(const mjModel* m, const mjData* d, int root) {
  std::array<double, 6> box = {1e9, 1e9, 1e9, -1e9, -1e9, -1e9};
  const mjtNum* rp = d->xpos + 3 * root;
  const mjtNum* rm = d->xmat + 9 * root;
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b != 0 && b != root) b = m->body_parentid[b];
    if (b != root) continue;
    const mjtNum* s = m->geom_size + 3 * g;
    mjtNum half[3];
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE:
        half[0] = half[1] = half[2] = s[0];
        break;
      case mjGEOM_CYLINDER:
        half[0] = half[1] = s[0];
        half[2] = s[1];
        break;
      case mjGEOM_CAPSULE:
        half[0] = half[1] = s[0];
        half[2] = s[1] + s[0];
        break;
      default:
        half[0] = s[0];
        half[1] = s[1];
        half[2] = s[2];
        break;
    }
    const mjtNum* gp = d->geom_xpos + 3 * g;
    const mjtNum* gm = d->geom_xmat + 9 * g;
    for (int c = 0; c < 8; ++c) {
      mjtNum local[3] = {(c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1],
                         (c & 4 ? 1 : -1) * half[2]};
      mjtNum world[3], rel[3], body[3];
      mju_rotVecMat(world, local, gm);
      mju_addTo3(world, gp);
      mju_sub3(rel, world, rp);
      mju_rotVecMatT(body, rel, rm);
      for (int k = 0; k < 3; ++k) {
        box[k] = std::min(box[k], body[k]);
        box[3 + k] = std::max(box[3 + k], body[k]);
      }
    }
  }
  return box;
}

const std::vector<std::string>& AllScenes() {
  static const std::vector<std::string> scenes = {"models/thesis_si.xml",
                                                  "models/thesis_hsi.xml",
                                                  "models/bupimo_si.xml",
                                                  "models/bupimo_hsi.xml",
                                                  "models/testing/single_forager.xml",
                                                  "models/testing/split.xml"};
  return scenes;
}

// --- Every scene compiles, steps a second cleanly and carries valid settings. ----------------

class ModelsSceneTest : public ModelsTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(ModelsSceneTest, CompilesAndStepsOneSecondWithoutWarnings) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  const int steps = static_cast<int>(std::lround(1.0 / m->opt.timestep));
  for (int i = 0; i < steps; ++i) mj_step(m.get(), d.get());
  EXPECT_EQ(WarningCount(d.get()), 0);
  for (int i = 0; i < m->nq; ++i) ASSERT_TRUE(std::isfinite(d->qpos[i])) << "qpos " << i;
  // Nothing moves by itself: robots and pucks stay where the scene put them.
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] != 0 || m->body_mocapid[b] >= 0) continue;
    const mjtNum* p0 = m->body_pos + 3 * b;
    const mjtNum* p1 = d->xpos + 3 * b;
    EXPECT_LT(std::hypot(p1[0] - p0[0], p1[1] - p0[1]), 0.005)
        << mj_id2name(m.get(), mjOBJ_BODY, b) << " drifted";
    EXPECT_NEAR(p1[2], p0[2], 0.005) << mj_id2name(m.get(), mjOBJ_BODY, b) << " sank or rose";
  }
}

// Robots and pucks move in the plane (models/README.md "Physics"): three joints each, no free
// joint, a floor that nothing touches, and 10 ms steps. The scenery that is seen and never
// touched stands in one body without joints, 'arena', at the origin (models/generate.py
// static_scenery()), leaving only the fences in the world body.
TEST_P(ModelsSceneTest, PhysicsIsPlanarAndCheap) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->opt.timestep, 0.01, 1e-12);
  for (int j = 0; j < m->njnt; ++j) {
    EXPECT_NE(m->jnt_type[j], mjJNT_FREE) << mj_id2name(m.get(), mjOBJ_JOINT, j);
    EXPECT_NE(m->jnt_type[j], mjJNT_BALL) << mj_id2name(m.get(), mjOBJ_JOINT, j);
  }
  const int arena = BodyId(m.get(), "arena");
  ASSERT_GE(arena, 0);
  EXPECT_EQ(m->body_parentid[arena], 0);
  EXPECT_EQ(m->body_jntnum[arena], 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->body_pos[3 * arena + k], 0) << k;
  EXPECT_EQ(m->body_quat[4 * arena], 1);
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    if (m->geom_bodyid[g] == arena) {
      EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0) << name << " is only seen";
    } else if (m->geom_bodyid[g] == 0) {
      EXPECT_EQ(name.rfind("fence_", 0), 0u) << name << " belongs in the arena body";
    }
  }
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] != 0 || b == arena) continue;
    const std::string name = mj_id2name(m.get(), mjOBJ_BODY, b);
    ASSERT_EQ(m->body_jntnum[b], 3) << name;
    const int j = m->body_jntadr[b];
    EXPECT_EQ(m->jnt_type[j], mjJNT_SLIDE) << name;
    EXPECT_EQ(m->jnt_type[j + 1], mjJNT_SLIDE) << name;
    EXPECT_EQ(m->jnt_type[j + 2], mjJNT_HINGE) << name;
    EXPECT_EQ(mj_id2name(m.get(), mjOBJ_JOINT, j), name + "_x");
  }
  const int floor = GeomId(m.get(), "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m->geom_contype[floor] | m->geom_conaffinity[floor], 0) << "nothing touches the floor";
}

// The walls are seen, never touched: four planes at their innermost faces are what robots and
// pucks meet (models/generate.py fence()). That is exact because nothing in play is beyond a
// wall and every geom that touches is an upright box or cylinder, or a sphere, whose height
// overlaps the innermost wall's: it meets that wall where it meets the plane.
TEST_P(ModelsSceneTest, WallsAreTouchedAtTheirInnerFacesByFencePlanes) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  double lowest_wall = 1e9;
  for (const char* side : {"north", "south", "east", "west"}) {
    SCOPED_TRACE(side);
    const int axis = (side[0] == 'n' || side[0] == 's') ? 1 : 0;
    const double sign = (side[0] == 'n' || side[0] == 'e') ? 1 : -1;
    double inner = 1e9, height = 0;
    for (const char* kind : {"wall_", "bar_", "frame_"}) {
      const int g = GeomId(m.get(), std::string(kind) + side);
      if (g < 0) continue;
      EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0) << kind << " is only seen";
      if (kind[0] == 'f') continue;  // the Bupimo's frame stands outside its walls
      const double face = sign * d->geom_xpos[3 * g + axis] - m->geom_size[3 * g + axis];
      if (face < inner) {
        inner = face;
        height = d->geom_xpos[3 * g + 2] + m->geom_size[3 * g + 2];
      }
    }
    ASSERT_LT(inner, 1e9) << "no wall";
    lowest_wall = std::min(lowest_wall, height);
    const int fence = GeomId(m.get(), std::string("fence_") + side);
    ASSERT_GE(fence, 0);
    EXPECT_EQ(m->geom_type[fence], mjGEOM_PLANE);
    EXPECT_GE(m->geom_group[fence], 3) << "not drawn";
    EXPECT_NE(m->geom_contype[fence] | m->geom_conaffinity[fence], 0);
    EXPECT_NEAR(sign * d->geom_xpos[3 * fence + axis], inner, 1e-9) << "at the innermost face";
    const mjtNum* xm = d->geom_xmat + 9 * fence;
    const double normal[3] = {xm[2], xm[5], xm[8]};
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(normal[k], k == axis ? -sign : 0.0, 1e-9) << "facing into the arena, " << k;
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (!(m->geom_contype[g] | m->geom_conaffinity[g])) continue;
    const std::string name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    if (name.rfind("fence_", 0) == 0) continue;
    SCOPED_TRACE(name);
    EXPECT_NE(m->geom_bodyid[g], 0) << "in the world body only the fences touch";
    bool upright = false;
    const double half = HalfHeight(m.get(), d.get(), g, &upright);
    EXPECT_TRUE(upright);
    EXPECT_LT(d->geom_xpos[3 * g + 2] - half, lowest_wall) << "reaches below the walls' top";
    EXPECT_GT(d->geom_xpos[3 * g + 2] + half, 0) << "above the floor";
  }
}

// A SimBot-world puck touches as the sphere of its radius at its centre, the drawn cylinder
// touching nothing (models/generate.py puck()): in the plane that is the cylinder's own contact
// wherever what it meets is upright and spans the puck's mid-height, which every touching
// robot geom does. The Bupimo's pucks touch as cylinders (its gripper flap is a plate above
// their middle). Either way, the pucks out of play, beyond the fences, touch nothing.
TEST_P(ModelsSceneTest, APuckTouchesAsTheCircleOfItsCylinder) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  const int east = GeomId(m.get(), "fence_east"), north = GeomId(m.get(), "fence_north");
  ASSERT_GE(east, 0);
  ASSERT_GE(north, 0);
  int in_play = 0;
  for (int j = 0; BodyId(m.get(), PuckName(j)) >= 0; ++j) {
    SCOPED_TRACE(PuckName(j));
    const int b = BodyId(m.get(), PuckName(j));
    const int cyl = GeomId(m.get(), PuckName(j));
    const int hull = GeomId(m.get(), PuckName(j) + "_hull");
    ASSERT_EQ(m->geom_type[cyl], mjGEOM_CYLINDER);
    EXPECT_LT(m->geom_group[cyl], 3) << "drawn";
    EXPECT_NEAR(m->body_mass[b], 0.02, 1e-12);
    const bool bupimo = GetParam().find("bupimo") != std::string::npos;
    EXPECT_EQ(hull >= 0, !bupimo);
    const int touching = ContactGeom(m.get(), j);
    if (hull >= 0) {
      EXPECT_EQ(m->geom_bodyid[hull], b);
      EXPECT_EQ(m->geom_type[hull], mjGEOM_SPHERE);
      EXPECT_EQ(m->geom_size[3 * hull], m->geom_size[3 * cyl]) << "the cylinder's radius";
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(d->geom_xpos[3 * hull + k], d->geom_xpos[3 * cyl + k]) << "its centre";
      }
      EXPECT_GE(m->geom_group[hull], 3) << "not drawn";
      EXPECT_EQ(m->geom_contype[cyl] | m->geom_conaffinity[cyl], 0) << "only the hull touches";
      // Every touching geom of a robot spans the puck's mid-height and stands upright.
      const double mid = d->geom_xpos[3 * cyl + 2];
      for (int g = 0; g < m->ngeom; ++g) {
        const int gb = m->geom_bodyid[g];
        if (gb == 0 || !(m->geom_contype[g] | m->geom_conaffinity[g])) continue;
        const std::string body = mj_id2name(m.get(), mjOBJ_BODY, gb);
        if (body.rfind("puck_", 0) == 0) continue;
        bool upright = false;
        const double half = HalfHeight(m.get(), d.get(), g, &upright);
        EXPECT_TRUE(upright) << mj_id2name(m.get(), mjOBJ_GEOM, g);
        EXPECT_LT(d->geom_xpos[3 * g + 2] - half, mid) << mj_id2name(m.get(), mjOBJ_GEOM, g);
        EXPECT_GT(d->geom_xpos[3 * g + 2] + half, mid) << mj_id2name(m.get(), mjOBJ_GEOM, g);
      }
    }
    const mjtNum* p = d->xpos + 3 * b;
    const bool inside = std::fabs(p[0]) < d->geom_xpos[3 * east] &&
                        std::fabs(p[1]) < d->geom_xpos[3 * north + 1];
    EXPECT_EQ((m->geom_contype[touching] | m->geom_conaffinity[touching]) != 0, inside)
        << "in play touches, out of play does not";
    in_play += inside;
  }
  EXPECT_GT(in_play, 0);
}

TEST_P(ModelsSceneTest, RenderingIsCheapAndColoursDoNotDependOnPose) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->vis.quality.shadowsize, 0);
  EXPECT_EQ(m->vis.quality.offsamples, 0);
  EXPECT_LE(m->vis.quality.numslices, 16);
  EXPECT_LE(m->vis.quality.numstacks, 8);
  EXPECT_EQ(m->nlight, 0) << "lights make colours depend on pose";
  // No skybox or other texture, except the Bupimo arena's wall markers (AprilTag 16h5 over a
  // colour band, thesis Figure 5.10): 2d textures, each on the marker material of its name.
  for (int t = 0; t < m->ntex; ++t) {
    const std::string name = mj_id2name(m.get(), mjOBJ_TEXTURE, t);
    EXPECT_TRUE(name == "nest_marker" || name == "source_marker") << "texture " << name;
    EXPECT_EQ(m->tex_type[t], mjTEXTURE_2D) << name;
  }
  EXPECT_EQ(m->vis.headlight.active, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(m->vis.headlight.specular[k], 0.0f);
    // Ambient plus diffuse never saturates a channel, so the hue never shifts.
    EXPECT_LE(m->vis.headlight.ambient[k] + m->vis.headlight.diffuse[k], 1.0f + 1e-6f);
    EXPECT_GE(m->vis.headlight.ambient[k], 0.5f);
  }
  for (int i = 0; i < m->nmat; ++i) {
    EXPECT_EQ(m->mat_reflectance[i], 0.0f) << mj_id2name(m.get(), mjOBJ_MATERIAL, i);
    EXPECT_EQ(m->mat_specular[i], 0.0f) << mj_id2name(m.get(), mjOBJ_MATERIAL, i);
  }
  // The near plane clips the robot's own camera housing but nothing a robot must see.
  const double znear = m->vis.map.znear * m->stat.extent;
  EXPECT_GT(znear, 0.015);
  EXPECT_LT(znear, 0.05);
}

TEST_P(ModelsSceneTest, SettingsUseOnlyKnownKeysAndRequiredOnesArePresent) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  // forager_camera_doughnut and forager_pixy are optional (the Bupimo scenes), so they are
  // checked only where present.
  std::vector<std::string> numerics = {"forager_pucks_to_forage", "forager_pucks_total",
                                             "forager_pucks_at_source", "forager_source_radius",
                                             "forager_nest_radius",     "forager_control_hz",
                                             "forager_camera",          "forager_camera_far"};
  for (const auto& key : numerics) EXPECT_NE(Numeric(m.get(), key), nullptr) << key;
  int camera_size = 0;
  Numeric(m.get(), "forager_camera", &camera_size);
  EXPECT_EQ(camera_size, 5);
  for (const auto& key : {"forager_profile", "forager_params", "forager_operator"}) {
    EXPECT_NE(Text(m.get(), key), "") << key;
  }
  int doughnut_size = 0;
  if (Numeric(m.get(), "forager_camera_doughnut", &doughnut_size) != nullptr) {
    EXPECT_EQ(doughnut_size, 6);
    numerics.push_back("forager_camera_doughnut");
  }
  int pixy_size = 0;
  if (Numeric(m.get(), "forager_pixy", &pixy_size) != nullptr) {
    EXPECT_EQ(pixy_size, 4);
    EXPECT_EQ(Text(m.get(), "forager_profile"), "bupimo") << "a Pixy is the Bupimo's";
    numerics.push_back("forager_pixy");
  }
  for (int i = 0; i < m->nnumeric; ++i) {
    const std::string name = mj_id2name(m.get(), mjOBJ_NUMERIC, i);
    // A robot's drive (forager/drive.h): `<robot>_drive`, one per robot body.
    const std::string drive = "_drive";
    if (name.size() > drive.size() &&
        name.compare(name.size() - drive.size(), drive.size(), drive) == 0) {
      EXPECT_GE(BodyId(m.get(), name.substr(0, name.size() - drive.size())), 0)
          << name << " names no robot";
      continue;
    }
    EXPECT_NE(std::find(numerics.begin(), numerics.end(), name), numerics.end()) << name;
  }
  for (int i = 0; i < m->ntext; ++i) {
    const std::string name = mj_id2name(m.get(), mjOBJ_TEXT, i);
    if (name.rfind("forager_priority_", 0) == 0) {
      EXPECT_GE(BodyId(m.get(), name.substr(17)), 0) << name << " names no robot";
      const std::string list = Text(m.get(), name);
      EXPECT_TRUE(list == "green,cyan" || list == "cyan,green") << name << " = " << list;
    } else if (name == "forager_beacon_contacts") {
      // Only the Bupimo HSI scene's beacons are held (models/generate.py).
      EXPECT_EQ(GetParam(), std::string("models/bupimo_hsi.xml")) << name;
      EXPECT_EQ(Text(m.get(), name), "held");
    } else {
      EXPECT_TRUE(name == "forager_profile" || name == "forager_params" ||
                  name == "forager_operator" || name == "forager_camera_sighting")
          << name;
    }
  }
  const std::string profile = Text(m.get(), "forager_profile");
  EXPECT_TRUE(profile == "simbot" || profile == "bupimo") << profile;
  EXPECT_NE(Text(m.get(), "forager_params").find("params/" + profile + ".json"), std::string::npos);
  // Pucks: as many in the scene as the source holds, the right number in play.
  const int total = static_cast<int>(*Numeric(m.get(), "forager_pucks_total"));
  EXPECT_EQ(CountBodies(m.get(), "puck_"), 0) << "puck names have two digits";
  int pucks = 0;
  while (BodyId(m.get(), PuckName(pucks)) >= 0) ++pucks;
  EXPECT_EQ(pucks, total);
  EXPECT_LE(*Numeric(m.get(), "forager_pucks_to_forage"), total);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  const int source = GeomId(m.get(), "source_marker");
  const int nest = GeomId(m.get(), "nest_marker");
  ASSERT_GE(source, 0);
  ASSERT_GE(nest, 0);
  const double radius = *Numeric(m.get(), "forager_source_radius");
  int in_play = 0;
  for (int j = 0; j < pucks; ++j) {
    const mjtNum* p = d->xpos + 3 * BodyId(m.get(), PuckName(j));
    const mjtNum* s = d->geom_xpos + 3 * source;
    if (std::hypot(p[0] - s[0], p[1] - s[1]) <= radius) ++in_play;
  }
  EXPECT_EQ(in_play, static_cast<int>(*Numeric(m.get(), "forager_pucks_at_source")));
}

INSTANTIATE_TEST_SUITE_P(AllScenes, ModelsSceneTest, ::testing::ValuesIn(AllScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param.substr(7);  // drop "models/"
                           s = s.substr(0, s.size() - 4);
                           std::replace(s.begin(), s.end(), '/', '_');
                           return s;
                         });

// --- The thesis arena (5.3.1.1). ---------------------------------------------------------------

class ModelsThesisTest : public ModelsTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(ModelsThesisTest, ArenaWallsAndBarHaveTheThesisSizes) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  for (const char* side : {"north", "south", "east", "west"}) {
    const int wall = GeomId(m.get(), std::string("wall_") + side);
    const int bar = GeomId(m.get(), std::string("bar_") + side);
    ASSERT_GE(wall, 0) << side;
    ASSERT_GE(bar, 0) << side;
    const int axis = (side[0] == 'n' || side[0] == 's') ? 1 : 0;
    const double sign = (side[0] == 'n' || side[0] == 'e') ? 1 : -1;
    // Inner faces: the wall's at 2.5 m from the centre (a 5 m floor), the bar just inside.
    const double wall_inner = sign * m->geom_pos[3 * wall + axis] - m->geom_size[3 * wall + axis];
    const double bar_inner = sign * m->geom_pos[3 * bar + axis] - m->geom_size[3 * bar + axis];
    EXPECT_NEAR(wall_inner, 2.5, 1e-9) << side;
    EXPECT_LT(bar_inner, wall_inner) << side;
    EXPECT_GT(bar_inner, 2.5 - 0.02) << side;
    // Heights: wall 10 cm, bar 5 cm, both standing on the floor.
    EXPECT_NEAR(BoxSize(m.get(), wall)[2], 0.10, 1e-9) << side;
    EXPECT_NEAR(m->geom_pos[3 * wall + 2], 0.05, 1e-9) << side;
    EXPECT_NEAR(BoxSize(m.get(), bar)[2], 0.05, 1e-9) << side;
    EXPECT_NEAR(m->geom_pos[3 * bar + 2], 0.025, 1e-9) << side;
    // The bar runs the full length of its wall.
    EXPECT_GE(2 * m->geom_size[3 * bar + (1 - axis)], 5.0 - 0.021) << side;
    EXPECT_NEAR(HueDistance(GeomHue(m.get(), bar), 240), 0, 10) << "bar is blue";
    EXPECT_LT(GeomSaturation(m.get(), wall), 0.2) << "wall is not an obstacle colour";
  }
}

TEST_P(ModelsThesisTest, NestAndSourceMarkersLieFlatAtTheirDistancesFromTheWalls) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  const int nest = GeomId(m.get(), "nest_marker");
  const int source = GeomId(m.get(), "source_marker");
  ASSERT_GE(nest, 0);
  ASSERT_GE(source, 0);
  for (int g : {nest, source}) {
    const auto size = Sorted(BoxSize(m.get(), g));
    EXPECT_NEAR(size[1], 0.05, 1e-9);
    EXPECT_NEAR(size[2], 0.05, 1e-9);
    // 1 cm thick (ours, as the beacons' markers): seen from the thesis' 100-150 cm.
    EXPECT_NEAR(size[0], 0.01, 1e-9) << "flat, 1 cm";
    EXPECT_NEAR(m->geom_pos[3 * g + 2], size[0] / 2, 1e-9) << "on the floor";
    EXPECT_NEAR(BoxSize(m.get(), g)[2], size[0], 1e-12) << "lying, not standing";
    EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0) << "robots drive over it";
  }
  // The nest is 25 cm from the east wall, the source 50 cm from the opposite (west) wall.
  EXPECT_NEAR(2.5 - m->geom_pos[3 * nest], 0.25, 0.02);
  EXPECT_NEAR(m->geom_pos[3 * source] + 2.5, 0.50, 0.02);
  EXPECT_NEAR(HueDistance(GeomHue(m.get(), nest), 60), 0, 8) << "yellow";
  const double purple = GeomHue(m.get(), source);
  EXPECT_GE(purple, 265);
  EXPECT_LE(purple, 300);
}

TEST_P(ModelsThesisTest, SixSimBotsStartAroundTheNest) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(CountBodies(m.get(), "simbot_"), 6);
  const int nest = GeomId(m.get(), "nest_marker");
  for (int i = 0; i < 6; ++i) {
    const int b = BodyId(m.get(), "simbot_" + std::to_string(i));
    const double dist = std::hypot(m->body_pos[3 * b] - m->geom_pos[3 * nest],
                                   m->body_pos[3 * b + 1] - m->geom_pos[3 * nest + 1]);
    EXPECT_LT(dist, 0.5) << i;
    EXPECT_GT(dist, 0.15) << i << " would sit on the nest";
  }
}

TEST_P(ModelsThesisTest, ThirtyRedPucksOfWhichThreeAreNearTheSourceAndTheRestOutOfPlay) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  const int source = GeomId(m.get(), "source_marker");
  int near = 0;
  for (int j = 0; j < 30; ++j) {
    const int b = BodyId(m.get(), PuckName(j));
    ASSERT_GE(b, 0) << j;
    const int g = GeomId(m.get(), PuckName(j));
    ASSERT_GE(g, 0) << j;
    EXPECT_NEAR(HueDistance(GeomHue(m.get(), g), 0), 0, 8) << "red";
    const double x = m->body_pos[3 * b], y = m->body_pos[3 * b + 1];
    const double dist = std::hypot(x - m->geom_pos[3 * source], y - m->geom_pos[3 * source + 1]);
    if (dist <= 0.75) {
      ++near;
    } else {
      EXPECT_GT(std::max(std::fabs(x), std::fabs(y)), 2.55 + 0.05) << j << " outside the walls";
    }
  }
  EXPECT_EQ(near, 3);
  EXPECT_EQ(BodyId(m.get(), PuckName(30)), -1);
}

TEST_P(ModelsThesisTest, SimBotHasTheThesisBodyGripperPropAndCamera) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  for (int i = 0; i < 6; ++i) {
    const std::string p = "simbot_" + std::to_string(i);
    const int chassis = GeomId(m.get(), p + "_chassis");
    const int left = GeomId(m.get(), p + "_left_gripper");
    const int right = GeomId(m.get(), p + "_right_gripper");
    const int prop = GeomId(m.get(), p + "_prop");
    const int orb = GeomId(m.get(), p + "_orb");
    const int eye = mj_name2id(m.get(), mjOBJ_SITE, (p + "_eye").c_str());
    ASSERT_TRUE(chassis >= 0 && left >= 0 && right >= 0 && prop >= 0 && orb >= 0 && eye >= 0);
    // Body 10 x 10 x 3 cm, blue.
    const auto body = BoxSize(m.get(), chassis);
    EXPECT_NEAR(body[0], 0.10, 1e-9);
    EXPECT_NEAR(body[1], 0.10, 1e-9);
    EXPECT_NEAR(body[2], 0.03, 1e-9);
    EXPECT_NEAR(HueDistance(GeomHue(m.get(), chassis), 240), 0, 10);
    // Gripper cuboids 7 x 1 x 3 cm, at the front, one each side.
    for (int g : {left, right}) {
      const auto size = BoxSize(m.get(), g);
      EXPECT_NEAR(size[0], 0.07, 1e-9);
      EXPECT_NEAR(size[1], 0.01, 1e-9);
      EXPECT_NEAR(size[2], 0.03, 1e-9);
      EXPECT_NEAR(m->geom_pos[3 * g] - m->geom_size[3 * g], 0.05, 1e-9) << "starts at the front";
    }
    EXPECT_GT(m->geom_pos[3 * left + 1], 0);
    EXPECT_LT(m->geom_pos[3 * right + 1], 0);
    // The prop sits between them at the chassis' front.
    const double gap = m->geom_pos[3 * left + 1] - m->geom_size[3 * left + 1] -
                       (m->geom_pos[3 * right + 1] + m->geom_size[3 * right + 1]);
    EXPECT_LE(2 * m->geom_size[3 * prop + 1], gap + 1e-9);
    EXPECT_NEAR(m->geom_pos[3 * prop] - m->geom_size[3 * prop], 0.05, 1e-9);
    EXPECT_LT(m->geom_pos[3 * prop] + m->geom_size[3 * prop], 0.05 + 0.07 - 0.04)
        << "a puck fits in front of the prop";
    // A puck fits between the cuboids with some clearance.
    const int puck = GeomId(m.get(), PuckName(0));
    EXPECT_GT(gap, 2 * m->geom_size[3 * puck]);
    EXPECT_LT(gap, 2 * m->geom_size[3 * puck] + 0.01);
    // A black orb on top; the eye site at its centre.
    EXPECT_EQ(m->geom_type[orb], mjGEOM_SPHERE);
    EXPECT_LT(GeomValue(m.get(), orb), 0.1) << "black";
    EXPECT_NEAR(m->geom_pos[3 * orb + 2] - m->geom_size[3 * orb],
                m->geom_pos[3 * chassis + 2] + m->geom_size[3 * chassis + 2], 1e-9)
        << "sits on the body";
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m->site_pos[3 * eye + k], m->geom_pos[3 * orb + k], 1e-12);
    }
    EXPECT_EQ(m->site_bodyid[eye], BodyId(m.get(), p));
  }
}

TEST_P(ModelsSceneTest, EveryGeomOfARobotStartsWithItsBodyName) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b != 0 && m->body_parentid[b] != 0) b = m->body_parentid[b];
    if (b == 0 || m->body_jntnum[b] == 0) continue;  // the world and the static scenery
    const std::string body = mj_id2name(m.get(), mjOBJ_BODY, b);
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    ASSERT_NE(name, nullptr) << "unnamed geom in " << body;
    EXPECT_EQ(std::string(name).rfind(body, 0), 0u) << name << " in " << body;
  }
}

INSTANTIATE_TEST_SUITE_P(Thesis, ModelsThesisTest,
                         ::testing::Values("models/thesis_si.xml", "models/thesis_hsi.xml"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param.find("hsi") != std::string::npos ? "hsi" : "si";
                         });

TEST_F(ModelsTest, ThesisSiHasNoBeaconsAndHsiHasGreenAndCyanBeaconBots) {
  ModelPtr si = Load("models/thesis_si.xml");
  ModelPtr hsi = Load("models/thesis_hsi.xml");
  ASSERT_TRUE(si && hsi);
  EXPECT_EQ(CountBodies(si.get(), "beacon_"), 0);
  ASSERT_EQ(CountBodies(hsi.get(), "beacon_"), 2);
  const double hues[2] = {120, 180};
  for (int i = 0; i < 2; ++i) {
    const std::string p = "beacon_" + std::to_string(i);
    const int marker = GeomId(hsi.get(), p + "_marker");
    const int chassis = GeomId(hsi.get(), p + "_chassis");
    ASSERT_GE(marker, 0);
    ASSERT_GE(chassis, 0);
    // A 5 x 7 x 1 cm marker lying flat on the SimBot's blue body.
    const auto size = BoxSize(hsi.get(), marker);
    EXPECT_NEAR(size[2], 0.01, 1e-9);
    EXPECT_NEAR(std::min(size[0], size[1]), 0.05, 1e-9);
    EXPECT_NEAR(std::max(size[0], size[1]), 0.07, 1e-9);
    EXPECT_NEAR(hsi->geom_pos[3 * marker + 2] - hsi->geom_size[3 * marker + 2],
                hsi->geom_pos[3 * chassis + 2] + hsi->geom_size[3 * chassis + 2], 1e-9);
    EXPECT_NEAR(HueDistance(GeomHue(hsi.get(), marker), hues[i]), 0, 8) << p;
    EXPECT_NEAR(HueDistance(GeomHue(hsi.get(), chassis), 240), 0, 10);
    const auto body = BoxSize(hsi.get(), chassis);
    EXPECT_NEAR(body[0], 0.10, 1e-9);
    EXPECT_NEAR(body[1], 0.10, 1e-9);
    EXPECT_NEAR(body[2], 0.03, 1e-9);
    // No gripper, no camera; two wheel motors.
    EXPECT_EQ(GeomId(hsi.get(), p + "_left_gripper"), -1);
    EXPECT_EQ(GeomId(hsi.get(), p + "_orb"), -1);
    EXPECT_EQ(mj_name2id(hsi.get(), mjOBJ_SITE, (p + "_eye").c_str()), -1);
    DriveSpec drive;
    std::string error;
    EXPECT_TRUE(FindDrive(hsi.get(), p, 0, 0, &drive, &error)) << error;
    EXPECT_GE(mj_name2id(hsi.get(), mjOBJ_JOINT, (p + "_yaw").c_str()), 0) << "planar";
  }
  // Half the swarm ranks green first, half cyan.
  int green_first = 0;
  for (int i = 0; i < 6; ++i) {
    const std::string list = Text(hsi.get(), "forager_priority_simbot_" + std::to_string(i));
    ASSERT_NE(list, "") << i;
    green_first += list == "green,cyan";
  }
  EXPECT_EQ(green_first, 3);
  EXPECT_EQ(Text(hsi.get(), "forager_operator"), "scripted");
}

// --- The Bupimo lab arena (5.3.2.1). -----------------------------------------------------------

class ModelsBupimoTest : public ModelsTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(ModelsBupimoTest, ArenaIs188CentimetresWithBlackWallsInsideAWhiteFrame) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  for (const char* side : {"north", "south", "east", "west"}) {
    const int wall = GeomId(m.get(), std::string("wall_") + side);
    const int frame = GeomId(m.get(), std::string("frame_") + side);
    ASSERT_GE(wall, 0);
    ASSERT_GE(frame, 0);
    const int axis = (side[0] == 'n' || side[0] == 's') ? 1 : 0;
    const double sign = (side[0] == 'n' || side[0] == 'e') ? 1 : -1;
    EXPECT_NEAR(sign * m->geom_pos[3 * wall + axis] - m->geom_size[3 * wall + axis], 0.94, 1e-9);
    EXPECT_NEAR(BoxSize(m.get(), wall)[2], 0.155, 1e-9);
    EXPECT_NEAR(BoxSize(m.get(), frame)[2], 0.32, 1e-9);
    EXPECT_GT(sign * m->geom_pos[3 * frame + axis], sign * m->geom_pos[3 * wall + axis]);
    EXPECT_LT(GeomValue(m.get(), wall), 0.1) << "black";
    EXPECT_GT(GeomValue(m.get(), frame), 0.9) << "white";
    EXPECT_LT(GeomSaturation(m.get(), frame), 0.05) << "white";
  }
}

TEST_P(ModelsBupimoTest, NestAndSourceHangOnOppositeWalls) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  const int nest = GeomId(m.get(), "nest_marker");
  const int source = GeomId(m.get(), "source_marker");
  ASSERT_GE(nest, 0);
  ASSERT_GE(source, 0);
  // Half extents along the world axes (the markers are rotated so that their textured face
  // looks into the arena).
  const auto half = [&](int g) {
    mjtNum mat[9];
    mju_quat2Mat(mat, m->geom_quat + 4 * g);
    std::array<double, 3> h{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) h[i] += std::fabs(mat[3 * i + j]) * m->geom_size[3 * g + j];
    }
    return h;
  };
  EXPECT_NEAR(m->geom_pos[3 * nest] + half(nest)[0], 0.94, 1e-9) << "on the east wall";
  EXPECT_NEAR(m->geom_pos[3 * source] - half(source)[0], -0.94, 1e-9) << "west wall";
  for (int g : {nest, source}) {
    EXPECT_GT(m->geom_pos[3 * g + 2] - half(g)[2], 0.0) << "hangs, above floor";
    EXPECT_LE(m->geom_pos[3 * g + 2] + half(g)[2], 0.155 + 1e-9) << "on the wall";
  }
}

TEST_P(ModelsBupimoTest,
       FourBupimosOf17By10By19CentimetresWithGripperServoAndFourProximitySensors) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(CountBodies(m.get(), "bupimo_"), 4);
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  for (int i = 0; i < 4; ++i) {
    const std::string p = "bupimo_" + std::to_string(i);
    const auto box = SubtreeBox(m.get(), d.get(), BodyId(m.get(), p));
    EXPECT_NEAR(box[3] - box[0], 0.17, 0.005) << p << " length";
    EXPECT_NEAR(box[4] - box[1], 0.10, 0.005) << p << " width";
    EXPECT_NEAR(box[5] - box[2], 0.19, 0.005) << p << " height";
    EXPECT_NEAR(box[2], 0.0, 1e-3) << p << " stands on the floor";
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_NUMERIC, (p + "_drive").c_str()), 0) << p;
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_ACTUATOR, (p + "_gripper_servo").c_str()), 0) << p;
    for (int k = 0; k < 4; ++k) {
      const std::string name = p + "_proximity_" + std::to_string(k);
      const int s = mj_name2id(m.get(), mjOBJ_SENSOR, name.c_str());
      ASSERT_GE(s, 0) << name;
      EXPECT_EQ(m->sensor_type[s], mjSENS_RANGEFINDER);
    }
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, (p + "_eye").c_str()), 0);
  }
}

TEST_P(ModelsBupimoTest, TwentyGreenPucksTwoAtTheSource) {
  ModelPtr m = Load(GetParam());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(BodyId(m.get(), PuckName(20)), -1);
  int in_arena = 0;
  for (int j = 0; j < 20; ++j) {
    const int b = BodyId(m.get(), PuckName(j));
    ASSERT_GE(b, 0);
    EXPECT_NEAR(HueDistance(GeomHue(m.get(), GeomId(m.get(), PuckName(j))), 120), 0, 8);
    const double r = std::max(std::fabs(m->body_pos[3 * b]), std::fabs(m->body_pos[3 * b + 1]));
    if (r < 0.94) {
      ++in_arena;
    } else {
      EXPECT_GT(r, 1.0 + 0.05) << PuckName(j) << " parked outside the frame";
    }
  }
  EXPECT_EQ(in_arena, 2);
  EXPECT_EQ(*Numeric(m.get(), "forager_pucks_at_source"), 2);
}

INSTANTIATE_TEST_SUITE_P(Bupimo, ModelsBupimoTest,
                         ::testing::Values("models/bupimo_si.xml", "models/bupimo_hsi.xml"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param.find("hsi") != std::string::npos ? "hsi" : "si";
                         });

TEST_F(ModelsTest, BupimoHsiHasTwoMovableGreenAndCyanBeacons) {
  ModelPtr m = Load("models/bupimo_hsi.xml");
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(CountBodies(m.get(), "beacon_"), 2);
  DataPtr d(mj_makeData(m.get()));
  const double hues[2] = {120, 180};
  for (int i = 0; i < 2; ++i) {
    const std::string p = "beacon_" + std::to_string(i);
    const int marker = GeomId(m.get(), p + "_marker");
    ASSERT_GE(marker, 0);
    EXPECT_NEAR(HueDistance(GeomHue(m.get(), marker), hues[i]), 0, 8);
    EXPECT_GT(BoxSize(m.get(), marker)[2], 0.05) << "an upright panel";
    // Moved like a BeaconBot: a planar body with a differential drive.
    const int yaw = mj_name2id(m.get(), mjOBJ_JOINT, (p + "_yaw").c_str());
    ASSERT_GE(yaw, 0);
    EXPECT_EQ(m->jnt_type[yaw], mjJNT_HINGE);
  }
  // Both beacons drive 1 s forwards (west) at 0.1 m/s.
  DriveSpec drives[2];
  for (int i = 0; i < 2; ++i) {
    const std::string p = "beacon_" + std::to_string(i);
    std::string error;
    const int x = mj_name2id(m.get(), mjOBJ_JOINT, (p + "_x").c_str());
    ASSERT_TRUE(FindDrive(m.get(), p, m->jnt_qposadr[x], m->jnt_dofadr[x], &drives[i], &error))
        << error;
  }
  for (int k = 0; k < std::lround(1.0 / m->opt.timestep); ++k) {
    for (const DriveSpec& drive : drives) ApplyDrive(m.get(), d.get(), drive, 0.1, 0.1);
    mj_step(m.get(), d.get());
  }
  for (int i = 0; i < 2; ++i) {
    const int b = BodyId(m.get(), "beacon_" + std::to_string(i));
    EXPECT_NEAR(m->body_pos[3 * b] - d->xpos[3 * b], 0.1, 0.005);
  }
  int green_first = 0;
  for (int i = 0; i < 4; ++i) {
    green_first += Text(m.get(), "forager_priority_bupimo_" + std::to_string(i)) == "green,cyan";
  }
  EXPECT_EQ(green_first, 2);
}

TEST_F(ModelsTest, BupimoGripperServoClosesTheMouth) {
  ModelPtr m = Load("models/bupimo_si.xml");
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  const int servo = mj_name2id(m.get(), mjOBJ_ACTUATOR, "bupimo_0_gripper_servo");
  const int joint = mj_name2id(m.get(), mjOBJ_JOINT, "bupimo_0_gripper");
  ASSERT_GE(servo, 0);
  ASSERT_GE(joint, 0);
  d->ctrl[servo] = m->actuator_ctrlrange[2 * servo + 1];
  for (int i = 0; i < 250; ++i) mj_step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[m->jnt_qposadr[joint]], kPi / 2, 0.05);
  // Closed, the two front proximity sensors (Zumo order: 1 front-left, 2 front-right) see the
  // flap at the gripper's tips, farther than a held puck would be.
  for (const char* name : {"bupimo_0_proximity_1", "bupimo_0_proximity_2"}) {
    const int s = mj_name2id(m.get(), mjOBJ_SENSOR, name);
    ASSERT_GE(s, 0) << name;
    const double reading = d->sensordata[m->sensor_adr[s]];
    EXPECT_GT(reading, 0.05) << name;
    EXPECT_LT(reading, 0.09) << name;
  }
  d->ctrl[servo] = 0;
  for (int i = 0; i < 250; ++i) mj_step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[m->jnt_qposadr[joint]], 0, 0.05);
}

TEST_F(ModelsTest, BupimoFrontProximitySensorsTellAHeldPuck) {
  ModelPtr m = Load("models/bupimo_si.xml");
  ASSERT_NE(m, nullptr);
  DataPtr d(mj_makeData(m.get()));
  const int left = mj_name2id(m.get(), mjOBJ_SENSOR, "bupimo_0_proximity_1");
  const int right = mj_name2id(m.get(), mjOBJ_SENSOR, "bupimo_0_proximity_2");
  ASSERT_TRUE(left >= 0 && right >= 0);
  auto reading = [&](int s) { return d->sensordata[m->sensor_adr[s]]; };
  mj_forward(m.get(), d.get());
  // Nothing in the gripper (flap open): nothing within 2.5 cm, where the plugin's reading
  // 6 (1 - distance / 0.3) passes the controller's 5.5.
  for (int s : {left, right}) EXPECT_TRUE(reading(s) < 0 || reading(s) > 0.025);
  // A puck against the base's front, between the arms.
  const int body = BodyId(m.get(), "bupimo_0");
  const int puck = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "puck_00_x")];
  const double yaw = std::atan2(d->xmat[9 * body + 3], d->xmat[9 * body]);
  const double ahead = 0.05 + 0.02 + 0.001;
  d->qpos[puck] = d->xpos[3 * body] + ahead * std::cos(yaw);
  d->qpos[puck + 1] = d->xpos[3 * body + 1] + ahead * std::sin(yaw);
  mj_forward(m.get(), d.get());
  for (int s : {left, right}) {
    EXPECT_GE(reading(s), 0);
    EXPECT_LT(reading(s), 0.025);
  }
}

// --- The SimBot's drive and its hold on a puck (thesis 5.1.3). --------------------------------

// The controller's own speeds (models/params/simbot.json, the file the scenes load): the turns
// whose puck-keeping the thesis states (5.1.3.1) are tested at these and at faster speeds.
struct ControllerSpeeds {
  double forward = 0, turn = 0, hard_turn = 0, hard_turn_ratio = 0;
};

ControllerSpeeds ReadControllerSpeeds() {
  std::ifstream in(std::string(FORAGER_SOURCE_DIR) + "/models/params/simbot.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& b = j.at("behaviour");
  return {b.at("forward_speed").get<double>(), b.at("turn_speed").get<double>(),
          b.at("hard_turn_speed").get<double>(), b.at("hard_turn_ratio").get<double>()};
}

class ModelsSimBotDriveTest : public ModelsTest {
 protected:
  void SetUp() override {
    ModelsTest::SetUp();
    m_ = Load("models/testing/single_forager.xml");
    ASSERT_NE(m_, nullptr);
    d_.reset(mj_makeData(m_.get()));
    body_ = BodyId(m_.get(), "simbot_0");
    const int x = mj_name2id(m_.get(), mjOBJ_JOINT, "simbot_0_x");
    qpos_ = m_->jnt_qposadr[x];
    std::string error;
    ASSERT_TRUE(FindDrive(m_.get(), "simbot_0", qpos_, m_->jnt_dofadr[x], &drive_, &error))
        << error;
    ASSERT_GE(body_, 0);
    // Clear the floor: every puck out of play, far away in a row (beyond the fences, so
    // touching nothing, as the world parks a puck), until a test places it.
    for (int j = 0; BodyId(m_.get(), PuckName(j)) >= 0; ++j) {
      const int g = ContactGeom(m_.get(), j);
      contact_bits_.push_back({m_->geom_contype[g], m_->geom_conaffinity[g]});
      m_->geom_contype[g] = m_->geom_conaffinity[g] = 0;
      PlacePuck(j, 5.0 + 0.2 * j, 5.0);
    }
  }

  // qpos of the planar joints is the world pose itself (their refs are the scene's pose).
  void PlaceRobot(double x, double y, double yaw) {
    d_->qpos[qpos_] = x;
    d_->qpos[qpos_ + 1] = y;
    d_->qpos[qpos_ + 2] = yaw;
    mj_forward(m_.get(), d_.get());
  }
  void PlacePuck(int j, double x, double y) {
    if (std::max(std::fabs(x), std::fabs(y)) < 2.5) {  // in play: it touches again
      const int g = ContactGeom(m_.get(), j);
      m_->geom_contype[g] = contact_bits_[j][0];
      m_->geom_conaffinity[g] = contact_bits_[j][1];
    }
    const int jnt = mj_name2id(m_.get(), mjOBJ_JOINT, (PuckName(j) + "_x").c_str());
    d_->qpos[m_->jnt_qposadr[jnt]] = x;
    d_->qpos[m_->jnt_qposadr[jnt] + 1] = y;
    mj_forward(m_.get(), d_.get());
  }
  const mjtNum* PuckPos(int j) const { return d_->xpos + 3 * BodyId(m_.get(), PuckName(j)); }
  // Puts puck j against the prop, between the gripper cuboids.
  void PlacePuckInGripper(int j) {
    const int prop = GeomId(m_.get(), "simbot_0_prop");
    const int puck = GeomId(m_.get(), PuckName(j));
    const double ahead =
        m_->geom_pos[3 * prop] + m_->geom_size[3 * prop] + m_->geom_size[3 * puck] + 0.001;
    const mjtNum* p = d_->xpos + 3 * body_;
    const double yaw = Yaw();
    PlacePuck(j, p[0] + ahead * std::cos(yaw), p[1] + ahead * std::sin(yaw));
  }
  // The puck's centre in the robot's frame (x forwards, y left).
  std::array<double, 2> PuckInRobot(int j) const {
    const mjtNum* p = PuckPos(j);
    const mjtNum* r = d_->xpos + 3 * body_;
    const double yaw = Yaw();
    const double dx = p[0] - r[0], dy = p[1] - r[1];
    return {std::cos(yaw) * dx + std::sin(yaw) * dy, -std::sin(yaw) * dx + std::cos(yaw) * dy};
  }
  bool PuckInGripper(int j) const {
    const auto p = PuckInRobot(j);
    const int tip = GeomId(m_.get(), "simbot_0_left_gripper");
    const double tip_x = m_->geom_pos[3 * tip] + m_->geom_size[3 * tip];
    return p[0] > 0.05 && p[0] < tip_x && std::fabs(p[1]) < 0.025;
  }
  std::string Where(int j) const {
    const auto p = PuckInRobot(j);
    return "puck at (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ") in the robot's frame";
  }
  double Yaw() const {
    const mjtNum* mat = d_->xmat + 9 * body_;
    return std::atan2(mat[3], mat[0]);
  }
  // Wheel surface speeds, m/s, which the drive follows every step (forager/drive.h).
  void Drive(double left_mps, double right_mps) { wheels_ = {left_mps, right_mps}; }
  // Runs `seconds`, adding the heading's change to *turned (unwrapped) when given.
  void Run(double seconds, double* turned = nullptr) {
    const int n = static_cast<int>(std::lround(seconds / m_->opt.timestep));
    double last = Yaw();
    for (int i = 0; i < n; ++i) {
      ApplyDrive(m_.get(), d_.get(), drive_, wheels_[0], wheels_[1]);
      mj_step(m_.get(), d_.get());
      if (turned) {
        double step = Yaw() - last;
        if (step > kPi) step -= 2 * kPi;
        if (step < -kPi) step += 2 * kPi;
        *turned += step;
        last = Yaw();
      }
    }
  }
  // Stops the wheels and lets the robot come to rest.
  void StopAndSettle(double* turned = nullptr) {
    Drive(0, 0);
    Run(0.3, turned);
  }

  ModelPtr m_;
  DataPtr d_;
  int body_ = -1, qpos_ = -1;
  DriveSpec drive_;
  std::array<double, 2> wheels_ = {0, 0};
  std::vector<std::array<int, 2>> contact_bits_;  // each puck's, as the scene gives them
};

TEST_F(ModelsSimBotDriveTest, PlanarRobotWithTractionLimitedDriveServos) {
  // Three joints in the plane, no free joint, nothing touching the floor.
  for (const char* suffix : {"_x", "_y", "_yaw"}) {
    const int j = mj_name2id(m_.get(), mjOBJ_JOINT, (std::string("simbot_0") + suffix).c_str());
    ASSERT_GE(j, 0) << suffix;
    EXPECT_EQ(m_->jnt_type[j], suffix[1] == 'y' && suffix[2] == 'a' ? mjJNT_HINGE : mjJNT_SLIDE);
  }
  const int floor = GeomId(m_.get(), "floor");
  EXPECT_EQ(m_->geom_contype[floor] | m_->geom_conaffinity[floor], 0);
  EXPECT_NEAR(drive_.track, 0.08, 1e-9) << "the Zumo's 8 cm";
  const double weight = m_->body_subtreemass[body_] * 9.81;
  // The servos are the plugin's (forager/drive.h): no MuJoCo actuator, whose dense moment row
  // would cost nv numbers per step.
  EXPECT_EQ(m_->nu, 0);
  // Settles in one 10 ms step: h kv / inertia = 1 (explicit Euler is stable below 2).
  EXPECT_NEAR(m_->opt.timestep * drive_.kv_linear / m_->body_subtreemass[body_], 1.0, 1e-3);
  EXPECT_NEAR(m_->opt.timestep * drive_.kv_yaw / m_->body_inertia[3 * body_ + 2], 1.0, 1e-3);
  // Twice the cruising speed, traction-limited: the robot's weight (times half the track).
  EXPECT_NEAR(drive_.speed_max, 0.30, 1e-9);
  EXPECT_NEAR(drive_.yaw_rate_max, 2 * 0.30 / 0.08, 1e-9);
  EXPECT_NEAR(drive_.force_max, weight, 1e-3);
  EXPECT_NEAR(drive_.torque_max, weight * 0.04, 1e-4);
}

// The drive's servos are MuJoCo velocity actuators computed by the plugin (forager/drive.h):
// the same robot driven through ApplyDrive and through three `velocity` actuators with the
// same gains and ranges follows the same states bit for bit, through a saturated start,
// targets beyond the speed limits, a hard turn and pushing a puck.
TEST(DriveTest, TheDriveIsMuJoCosVelocityServoBitForBit) {
  const auto scene = [](bool actuators) {
    std::string s = R"(<mujoco>
  <compiler autolimits="true"/>
  <option timestep="0.01" cone="pyramidal"/>
  <custom><numeric name="simbot_0_drive" data="26.5 0.0519347 2.59965 0.103986 0.3 7.5"/></custom>
  <worldbody>
    <body name="simbot_0">
      <joint name="simbot_0_x" type="slide" axis="1 0 0"/>
      <joint name="simbot_0_y" type="slide" axis="0 1 0"/>
      <joint name="simbot_0_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0.02" mass="0.265" diaginertia="0.0003 0.0003 0.000519347"/>
      <geom type="box" size="0.05 0.05 0.015" pos="0 0 0.02" contype="1" conaffinity="1"/>
      <site name="simbot_0_left_wheel_contact" pos="0 0.04 0"/>
      <site name="simbot_0_right_wheel_contact" pos="0 -0.04 0"/>
    </body>
    <body name="puck" pos="0.3 0.02 0">
      <joint name="puck_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="puck_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="puck_yaw" type="hinge" axis="0 0 1" damping="0.0001"/>
      <geom type="cylinder" size="0.02 0.01" pos="0 0 0.02" mass="0.05"/>
    </body>
  </worldbody>)";
    if (actuators) {
      s += R"(
  <actuator>
    <velocity joint="simbot_0_x" kv="26.5" ctrlrange="-0.3 0.3" forcerange="-2.59965 2.59965"/>
    <velocity joint="simbot_0_y" kv="26.5" ctrlrange="-0.3 0.3" forcerange="-2.59965 2.59965"/>
    <velocity joint="simbot_0_yaw" kv="0.0519347" ctrlrange="-7.5 7.5"
        forcerange="-0.103986 0.103986"/>
  </actuator>)";
    }
    return s + "\n</mujoco>\n";
  };
  ModelPtr ours, theirs;
  for (bool actuators : {false, true}) {
    const std::string path =
        ::testing::TempDir() + (actuators ? "drive_actuators.xml" : "drive_ours.xml");
    std::ofstream(path) << scene(actuators);
    char error[1000] = "";
    (actuators ? theirs : ours).reset(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
    ASSERT_NE(actuators ? theirs : ours, nullptr) << error;
  }
  ASSERT_EQ(ours->nu, 0);
  ASSERT_EQ(theirs->nu, 3);
  DriveSpec drive;
  std::string error;
  ASSERT_TRUE(FindDrive(ours.get(), "simbot_0", 0, 0, &drive, &error)) << error;
  DataPtr a(mj_makeData(ours.get())), b(mj_makeData(theirs.get()));
  // Wheel speeds (m/s) and for how many steps: a start that saturates the force, targets beyond
  // the speed limit, on into the puck and pushing it, a hard avoidance turn with it, a spin.
  const struct { double left, right; int steps; } legs[] = {
      {0.3, 0.3, 50}, {0.6, 0.6, 20}, {0.15, 0.15, 150}, {0.15, -0.1, 80}, {-0.4, 0.5, 30}};
  int step = 0, touching = 0;
  for (const auto& leg : legs) {
    for (int k = 0; k < leg.steps; ++k, ++step) {
      ApplyDrive(ours.get(), a.get(), drive, leg.left, leg.right);
      const double v = 0.5 * (leg.left + leg.right), w = (leg.right - leg.left) / drive.track;
      const double heading = b->qpos[2] + 0.5 * w * theirs->opt.timestep;
      b->ctrl[0] = v * std::cos(heading);
      b->ctrl[1] = v * std::sin(heading);
      b->ctrl[2] = w;
      mj_step(ours.get(), a.get());
      mj_step(theirs.get(), b.get());
      touching += a->ncon > 0;
      for (int i = 0; i < ours->nq; ++i) {
        ASSERT_EQ(a->qpos[i], b->qpos[i]) << "qpos " << i << " at step " << step;
        ASSERT_EQ(a->qvel[i], b->qvel[i]) << "qvel " << i << " at step " << step;
      }
    }
  }
  // The puck was pushed: the runs met contacts, not only free driving.
  EXPECT_GT(touching, 50);
  EXPECT_GT(std::abs(a->qpos[3]) + std::abs(a->qpos[4]), 0.1);
}

TEST_F(ModelsSimBotDriveTest, DrivesStraightWithinOnePercent) {
  for (double speed : {0.15, 0.30}) {
    SCOPED_TRACE(speed);
    PlaceRobot(-0.85, -0.7, 0);
    Drive(speed, speed);
    const double seconds = 1.5 / speed * 0.6;  // 0.9 m
    Run(seconds);
    StopAndSettle();
    const double dx = d_->xpos[3 * body_] + 0.85, dy = d_->xpos[3 * body_ + 1] + 0.7;
    const double commanded = speed * seconds;
    std::printf("%.2f m/s for %.2f s: %.4f m (commanded %.4f, %.2f %% error), drift %.5f m\n",
                speed, seconds, dx, commanded, 100 * (dx - commanded) / commanded, dy);
    EXPECT_NEAR(dx, commanded, 0.01 * commanded);
    EXPECT_LT(std::fabs(dy), 0.001) << "straight";
    EXPECT_LT(std::fabs(Yaw()), 0.001) << "heading held";
  }
}

TEST_F(ModelsSimBotDriveTest, OneWheelTurnOf360DegreesWithinTwoDegreesAboutTheStoppedWheel) {
  const double track = 0.08;  // wheels at y = +-0.04 (models/README.md)
  for (double speed : {ReadControllerSpeeds().turn, 0.15, 0.30}) {
    for (int direction : {+1, -1}) {
      SCOPED_TRACE(std::to_string(speed) + (direction > 0 ? " left" : " right"));
      PlaceRobot(0.0, 0.0, 0.0);
      // The stopped wheel's contact point: the pivot of a one-wheel turn.
      const double pivot_y = direction > 0 ? 0.04 : -0.04;
      direction > 0 ? Drive(0, speed) : Drive(speed, 0);
      const double seconds = 2 * kPi * track / speed;
      double turned = 0;
      Run(seconds, &turned);
      StopAndSettle(&turned);
      std::printf("one-wheel turn at %.2f m/s: %.3f deg (commanded %+.0f)\n", speed,
                  turned * 180 / kPi, direction * 360.0);
      EXPECT_NEAR(turned * 180 / kPi, direction * 360.0, 2.0);
      const double yaw = Yaw();
      const double px = d_->xpos[3 * body_] - std::sin(yaw) * pivot_y;
      const double py = d_->xpos[3 * body_ + 1] + std::cos(yaw) * pivot_y;
      EXPECT_LT(std::hypot(px, py - pivot_y), 0.005) << "the stopped wheel stayed put";
    }
  }
}

// Thesis 5.1.3.1: a one-wheel turn keeps the puck, and so does the hard avoidance turn (one
// wheel at a speed, the other two thirds of it backwards). 20 turns of 1 s each, alternating,
// at the controller's speeds and at faster ones: one-wheel turns up to the wheels' top speed,
// hard turns up to twice the controller's (models/README.md: at 0.3 m/s a hard turn, which the
// controller never drives, throws the puck out).
class ModelsSimBotHoldTest : public ModelsSimBotDriveTest,
                             public ::testing::WithParamInterface<std::tuple<bool, double>> {};

TEST_P(ModelsSimBotHoldTest, KeepsAHeldPuckThroughTwentyTurns) {
  const bool hard = std::get<0>(GetParam());
  const ControllerSpeeds c = ReadControllerSpeeds();
  const double speed = std::get<1>(GetParam()) * (hard ? c.hard_turn : c.turn);
  PlaceRobot(0.0, 0.0, 0.0);
  PlacePuckInGripper(0);
  Run(0.2);
  ASSERT_TRUE(PuckInGripper(0)) << Where(0);
  double turned = 0;
  for (int k = 0; k < 20; ++k) {
    const double a = speed, b = hard ? -c.hard_turn_ratio * speed : 0.0;
    k % 2 == 0 ? Drive(a, b) : Drive(b, a);
    Run(1.0, &turned);
    ASSERT_TRUE(PuckInGripper(0)) << "lost in turn " << k + 1 << " at " << speed << " m/s, "
                                  << Where(0);
  }
  StopAndSettle();
  EXPECT_TRUE(PuckInGripper(0)) << Where(0);
}

INSTANTIATE_TEST_SUITE_P(
    ControllerSpeedsAndFaster, ModelsSimBotHoldTest,
    ::testing::Values(std::make_tuple(false, 1.0), std::make_tuple(false, 0.30 / 0.08),
                      std::make_tuple(true, 1.0), std::make_tuple(true, 2.0)),
    [](const ::testing::TestParamInfo<std::tuple<bool, double>>& info) {
      return std::string(std::get<0>(info.param) ? "HardTurns" : "OneWheelTurns") + "At" +
             std::to_string(static_cast<int>(std::lround(std::get<1>(info.param) * 100))) +
             "PercentOfTheControllersSpeed";
    });

TEST_F(ModelsSimBotDriveTest, KeepsAHeldPuckWhenItHitsAWallAndTurnsAway) {
  // Towards the east bar at an angle, holding a puck; against the bar, then AVOID COLLISION's
  // hard turn away from it.
  const ControllerSpeeds c = ReadControllerSpeeds();
  for (double heading : {0.0, 0.5, -0.5}) {
    SCOPED_TRACE(heading);
    PlaceRobot(0.5, 0.0, heading);
    PlacePuckInGripper(0);
    Drive(c.forward, c.forward);
    Run(4.0);  // reaches the bar (inner face at x = 0.99) and pushes against it
    ASSERT_TRUE(PuckInGripper(0)) << Where(0);
    EXPECT_LT(PuckPos(0)[0] + 0.02, 0.99 + 0.002) << "not pushed into the bar";
    Drive(c.hard_turn, -c.hard_turn_ratio * c.hard_turn);
    Run(1.5);
    EXPECT_TRUE(PuckInGripper(0)) << Where(0);
    EXPECT_LT(PuckPos(0)[0] + 0.02, 0.99 + 0.002);
  }
}

// Contacts lie where the geometry says (a puck touches as its hull, the bar as its fence): two
// pucks pressed 3 mm into each other come to rest their two radii apart, and a puck pressed
// 3 mm into the bar comes to rest against its face, both within half a millimetre.
TEST_F(ModelsSimBotDriveTest, PucksRestAgainstEachOtherAndTheBarAtTheirRadius) {
  const double r = m_->geom_size[3 * GeomId(m_.get(), PuckName(0))];
  PlaceRobot(-0.6, 0.0, 0.0);
  PlacePuck(0, 0.0, 0.5);
  PlacePuck(1, 2 * r - 0.003, 0.5);
  PlacePuck(2, 0.99 - r + 0.003, -0.5);
  Run(1.0);
  EXPECT_NEAR(std::hypot(PuckPos(1)[0] - PuckPos(0)[0], PuckPos(1)[1] - PuckPos(0)[1]), 2 * r,
              5e-4);
  EXPECT_NEAR(PuckPos(1)[1], 0.5, 1e-6) << "pushed apart along the line of their centres";
  EXPECT_NEAR(PuckPos(2)[0] + r, 0.99, 5e-4);
  EXPECT_NEAR(PuckPos(2)[1], -0.5, 1e-6);
}

TEST_F(ModelsSimBotDriveTest, AWallStopsTheRobotAtItsTraction) {
  // Driving into the bar the robot stalls; it does not creep through or bounce.
  PlaceRobot(0.8, 0.0, 0.0);
  Drive(0.3, 0.3);
  Run(3.0);
  const double front = d_->xpos[3 * body_] + 0.12;  // gripper tips
  EXPECT_LT(front, 0.99 + 0.002);
  EXPECT_GT(front, 0.99 - 0.01);
  EXPECT_LT(std::fabs(d_->qvel[m_->jnt_dofadr[mj_name2id(m_.get(), mjOBJ_JOINT, "simbot_0_x")]]),
            1e-3);
}

TEST_F(ModelsSimBotDriveTest, DrivingIntoAPuckPutsItInTheGripper) {
  for (double off : {0.0, 0.01, -0.01}) {
    SCOPED_TRACE(off);
    PlaceRobot(0.0, 0.0, 0.0);
    PlacePuck(0, 0.3, off);  // up to 1 cm off the centre line
    Drive(0.15, 0.15);
    Run(2.0);
    EXPECT_TRUE(PuckInGripper(0)) << Where(0);
  }
}

TEST_F(ModelsSimBotDriveTest, BackingAwayLeavesThePuckBehind) {
  PlaceRobot(0.1, 0.0, 0);
  PlacePuckInGripper(0);
  Drive(0.15, 0.15);
  Run(1.0);  // push it along for a while first
  ASSERT_TRUE(PuckInGripper(0)) << Where(0);
  const double px = PuckPos(0)[0], py = PuckPos(0)[1];
  // Back up for 1.5 s, as the thesis' depositing behaviour does.
  Drive(-0.15, -0.15);
  Run(1.5);
  EXPECT_FALSE(PuckInGripper(0));
  EXPECT_GT(PuckInRobot(0)[0], 0.2) << "the robot backed away from it";
  EXPECT_LT(std::hypot(PuckPos(0)[0] - px, PuckPos(0)[1] - py), 0.01)
      << "the puck stayed where it was left";
}

// Two SimBots: the thesis' robots bump into each other; a held puck stays with its robot.
class ModelsTwoSimBotsTest : public ModelsTest {
 protected:
  void SetUp() override {
    ModelsTest::SetUp();
    m_ = Load("models/testing/split.xml");
    ASSERT_NE(m_, nullptr);
    d_.reset(mj_makeData(m_.get()));
    for (int j = 0; BodyId(m_.get(), PuckName(j)) >= 0; ++j) {
      const int jnt = mj_name2id(m_.get(), mjOBJ_JOINT, (PuckName(j) + "_x").c_str());
      d_->qpos[m_->jnt_qposadr[jnt]] = -1.0 + 0.2 * j;
      d_->qpos[m_->jnt_qposadr[jnt] + 1] = 2.0;
    }
  }
  int Q(int robot) const {
    return m_->jnt_qposadr[mj_name2id(
        m_.get(), mjOBJ_JOINT, ("simbot_" + std::to_string(robot) + "_x").c_str())];
  }
  void Place(int robot, double x, double y, double yaw) {
    d_->qpos[Q(robot)] = x;
    d_->qpos[Q(robot) + 1] = y;
    d_->qpos[Q(robot) + 2] = yaw;
  }
  void Drive(int robot, double l, double r) { wheels_[robot] = {l, r}; }
  // Puck 0's centre in robot's frame.
  std::array<double, 2> InRobot(int robot) const {
    const mjtNum* p = d_->xpos + 3 * BodyId(m_.get(), PuckName(0));
    const int b = BodyId(m_.get(), "simbot_" + std::to_string(robot));
    const double yaw = std::atan2(d_->xmat[9 * b + 3], d_->xmat[9 * b]);
    const double dx = p[0] - d_->xpos[3 * b], dy = p[1] - d_->xpos[3 * b + 1];
    return {std::cos(yaw) * dx + std::sin(yaw) * dy, -std::sin(yaw) * dx + std::cos(yaw) * dy};
  }
  bool Holds(int robot) const {
    const auto p = InRobot(robot);
    return p[0] > 0.05 && p[0] < 0.12 && std::fabs(p[1]) < 0.025;
  }
  void Run(double seconds) {
    DriveSpec drives[2];
    for (int k = 0; k < 2; ++k) {
      std::string error;
      // Hinges and slides only: a joint's qpos address is its dof address.
      ASSERT_TRUE(
          FindDrive(m_.get(), "simbot_" + std::to_string(k), Q(k), Q(k), &drives[k], &error));
    }
    const int n = static_cast<int>(std::lround(seconds / m_->opt.timestep));
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k) {
        ApplyDrive(m_.get(), d_.get(), drives[k], wheels_[k][0], wheels_[k][1]);
      }
      mj_step(m_.get(), d_.get());
    }
  }
  ModelPtr m_;
  DataPtr d_;
  std::array<double, 2> wheels_[2] = {{0, 0}, {0, 0}};
};

TEST_F(ModelsTwoSimBotsTest, AHeldPuckStaysWithItsRobotWhenAnotherRobotBumpsIntoIt) {
  // simbot_0 holds a puck and drives east at the cruising speed; simbot_1 drives into it from
  // the north (across its path), from behind, and into its front corner at 45 degrees.
  struct Bump {
    const char* what;
    double x, y, yaw;
  };
  for (const Bump& b : {Bump{"from the side", 0.35, 0.4, -kPi / 2}, Bump{"from behind", -0.4, 0.0, 0.0},
                        Bump{"into the front corner", 0.55, 0.35, -3 * kPi / 4}}) {
    SCOPED_TRACE(b.what);
    d_.reset(mj_makeData(m_.get()));
    SetUp();
    Place(0, 0.0, 0.0, 0.0);
    const int jnt = mj_name2id(m_.get(), mjOBJ_JOINT, (PuckName(0) + "_x").c_str());
    d_->qpos[m_->jnt_qposadr[jnt]] = 0.091;
    d_->qpos[m_->jnt_qposadr[jnt] + 1] = 0.0;
    Place(1, b.x, b.y, b.yaw);
    mj_forward(m_.get(), d_.get());
    ASSERT_TRUE(Holds(0));
    Drive(0, 0.15, 0.15);
    Drive(1, 0.3, 0.3);
    Run(3.0);
    EXPECT_TRUE(Holds(0)) << "puck at " << InRobot(0)[0] << ", " << InRobot(0)[1];
    EXPECT_FALSE(Holds(1));
  }
}

}  // namespace
}  // namespace forager
