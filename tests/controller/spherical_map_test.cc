// Tests of the cube-to-sphere map (controller/include/forager/spherical_map.h): face geometry,
// output-pixel geometry (mirroring, seam), face windows, and Remap() over synthetic tiles
// painted from directions, so no renderer is needed.
#include "forager/spherical_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Eigen::Vector3d Dir(double az_deg, double el_deg) {
  return Eigen::Vector3d(std::cos(el_deg * kDeg) * std::cos(az_deg * kDeg),
                         std::cos(el_deg * kDeg) * std::sin(az_deg * kDeg),
                         std::sin(el_deg * kDeg));
}

// Paints a tile for `map`: every window pixel gets the colour `paint` gives the direction
// through its centre. Returns the tile, RGB8, top-down, stride = tile width.
std::vector<uint8_t> PaintTile(const SphericalMap& map,
                               const std::function<void(const Eigen::Vector3d&, uint8_t*)>& paint) {
  std::vector<uint8_t> tile(static_cast<size_t>(map.tile_width()) * map.tile_height() * 3, 0);
  const int n = map.config().face_size;
  for (const FaceWindow& w : map.faces()) {
    for (int y = 0; y < w.height; ++y) {
      for (int x = 0; x < w.width; ++x) {
        const double fx = -1.0 + 2.0 * (w.x0 + x + 0.5) / n;
        const double fy = 1.0 - 2.0 * (w.y0 + y + 0.5) / n;
        uint8_t* px =
            tile.data() + 3 * (static_cast<size_t>(w.tile_y + y) * map.tile_width() + w.tile_x + x);
        paint(FaceToDirection(w.face, fx, fy), px);
      }
    }
  }
  return tile;
}

// Centroid of the output pixels whose red channel is set; false when there are none. Columns
// are unwrapped around `near_col` so a blob across the seam has one centroid.
bool RedCentroid(const std::vector<uint8_t>& img, int width, int height, double near_col,
                 double* col, double* row, int* count) {
  double sc = 0, sr = 0;
  int k = 0;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      if (img[3 * (static_cast<size_t>(r) * width + c)] < 128) continue;
      double cc = c + 0.5;
      if (cc - near_col > width / 2.0) cc -= width;
      if (near_col - cc > width / 2.0) cc += width;
      sc += cc, sr += r + 0.5, ++k;
    }
  }
  *count = k;
  if (k == 0) return false;
  *col = sc / k;
  *row = sr / k;
  return true;
}

TEST(CubeFaceTest, FramesAreRightHandedAndOrthonormal) {
  for (int f = 0; f < kNumCubeFaces; ++f) {
    const FaceFrame fr = CubeFaceFrame(static_cast<CubeFace>(f));
    EXPECT_NEAR(fr.forward.norm(), 1, 1e-12);
    EXPECT_NEAR(fr.up.norm(), 1, 1e-12);
    EXPECT_NEAR(fr.forward.dot(fr.up), 0, 1e-12);
    EXPECT_TRUE(fr.right.isApprox(fr.forward.cross(fr.up)));
  }
  // Looking forwards, the image's right is the robot's right (-y).
  EXPECT_TRUE(CubeFaceFrame(CubeFace::kFront).right.isApprox(-Eigen::Vector3d::UnitY()));
}

TEST(CubeFaceTest, DirectionToFaceRoundTrips) {
  for (double az = -180; az < 180; az += 7.5) {
    for (double el = -85; el <= 85; el += 8.5) {
      const Eigen::Vector3d d = Dir(az, el);
      const FacePoint p = DirectionToFace(d);
      EXPECT_LE(std::abs(p.x), 1.0);
      EXPECT_LE(std::abs(p.y), 1.0);
      EXPECT_TRUE(FaceToDirection(p.face, p.x, p.y).isApprox(d, 1e-9)) << az << " " << el;
    }
  }
  EXPECT_EQ(DirectionToFace(Dir(0, 0)).face, CubeFace::kFront);
  EXPECT_EQ(DirectionToFace(Dir(90, 0)).face, CubeFace::kLeft);
  EXPECT_EQ(DirectionToFace(Dir(180, 0)).face, CubeFace::kBack);
  EXPECT_EQ(DirectionToFace(Dir(-90, 0)).face, CubeFace::kRight);
  EXPECT_EQ(DirectionToFace(Dir(0, 80)).face, CubeFace::kUp);
  EXPECT_EQ(DirectionToFace(Dir(0, -80)).face, CubeFace::kDown);
  // On the front face, something to the left and above lands left of and above the centre.
  const FacePoint p = DirectionToFace(Dir(20, 10));
  EXPECT_LT(p.x, 0);
  EXPECT_GT(p.y, 0);
}

TEST(OutputGeometryTest, MirroredLikeVrep) {
  SphericalMapConfig c;  // 512 x 256, 360 x 60, mirrored
  double col, row;
  // Forwards at the centre column, the horizon at the middle row.
  ASSERT_TRUE(DirectionToOutputPixel(c, Dir(0, 0), &col, &row));
  EXPECT_NEAR(col, 256, 1e-9);
  EXPECT_NEAR(row, 128, 1e-9);
  // The robot's right (azimuth -90) on the image's left, its left on the image's right.
  ASSERT_TRUE(DirectionToOutputPixel(c, Dir(-90, 0), &col, &row));
  EXPECT_NEAR(col, 128, 1e-9);
  ASSERT_TRUE(DirectionToOutputPixel(c, Dir(90, 0), &col, &row));
  EXPECT_NEAR(col, 384, 1e-9);
  // Up is the top.
  ASSERT_TRUE(DirectionToOutputPixel(c, Dir(0, 15), &col, &row));
  EXPECT_NEAR(row, 64, 1e-9);
  // Outside the vertical field of view.
  EXPECT_FALSE(DirectionToOutputPixel(c, Dir(0, 31), &col, &row));
  EXPECT_FALSE(DirectionToOutputPixel(c, Dir(0, -31), &col, &row));
  // Not mirrored: the other way round.
  c.mirror = false;
  ASSERT_TRUE(DirectionToOutputPixel(c, Dir(-90, 0), &col, &row));
  EXPECT_NEAR(col, 384, 1e-9);
}

TEST(OutputGeometryTest, PixelDirectionInvertsPixelOfDirection) {
  SphericalMapConfig c;
  c.hfov_deg = 270;
  c.vfov_deg = 100;
  c.width = 300;
  c.height = 111;
  for (double col = 0.5; col < c.width; col += 13) {
    for (double row = 0.5; row < c.height; row += 7) {
      double cc, rr;
      ASSERT_TRUE(DirectionToOutputPixel(c, OutputPixelDirection(c, col, row), &cc, &rr));
      EXPECT_NEAR(cc, col, 1e-9);
      EXPECT_NEAR(rr, row, 1e-9);
    }
  }
  // Outside a 270-degree horizontal field of view.
  double cc, rr;
  EXPECT_FALSE(DirectionToOutputPixel(c, Dir(180, 0), &cc, &rr));
}

TEST(SphericalMapTest, SixtyDegreesNeedsOnlyTheSideFaces) {
  auto map = SphericalMap::Create(SphericalMapConfig{}, nullptr);
  ASSERT_TRUE(map);
  const auto& req = map->RequiredFaces();
  EXPECT_TRUE(req[static_cast<int>(CubeFace::kFront)]);
  EXPECT_TRUE(req[static_cast<int>(CubeFace::kLeft)]);
  EXPECT_TRUE(req[static_cast<int>(CubeFace::kBack)]);
  EXPECT_TRUE(req[static_cast<int>(CubeFace::kRight)]);
  EXPECT_FALSE(req[static_cast<int>(CubeFace::kUp)]);
  EXPECT_FALSE(req[static_cast<int>(CubeFace::kDown)]);
  ASSERT_EQ(map->faces().size(), 4u);
  // Full width, but only the rows up to tan(30)/cos(45) = 0.816 above and below the centre.
  const double edge = std::tan(30 * kDeg) / std::cos(45 * kDeg);
  for (const FaceWindow& w : map->faces()) {
    EXPECT_EQ(w.width, 128);
    EXPECT_EQ(w.x0, 0);
    EXPECT_NEAR(w.top, edge, 2.0 / 128 + 1e-9);
    EXPECT_NEAR(w.bottom, -edge, 2.0 / 128 + 1e-9);
    EXPECT_LT(w.height, 128 * 0.85);
    EXPECT_EQ(w.left, -1);
    EXPECT_EQ(w.right, 1);
  }
  EXPECT_EQ(map->tile_width(), 4 * 128);
  EXPECT_EQ(map->tile_height(), map->faces()[0].height);
}

TEST(SphericalMapTest, WideVerticalFieldNeedsTopAndBottomFaces) {
  SphericalMapConfig c;
  c.vfov_deg = 120;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  for (bool r : map->RequiredFaces()) EXPECT_TRUE(r);
  EXPECT_EQ(map->faces().size(), 6u);

  // 100 degrees: elevation 50 passes the up face only near the face diagonals... still needed.
  c.vfov_deg = 100;
  map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  EXPECT_TRUE(map->RequiredFaces()[static_cast<int>(CubeFace::kUp)]);
}

TEST(SphericalMapTest, NarrowFieldNeedsOnlyTheFrontFace) {
  SphericalMapConfig c;
  c.width = 128;
  c.height = 64;
  c.hfov_deg = 80;
  c.vfov_deg = 40;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  ASSERT_EQ(map->faces().size(), 1u);
  const FaceWindow& w = map->faces()[0];
  EXPECT_EQ(w.face, CubeFace::kFront);
  // The window is cropped on all four sides.
  EXPECT_GT(w.x0, 0);
  EXPECT_LT(w.x0 + w.width, 128);
  EXPECT_NEAR(w.right, std::tan(40 * kDeg), 2.0 / 128 + 1e-9);
}

TEST(SphericalMapTest, OutputSizeFollowsConfiguration) {
  SphericalMapConfig c;
  c.width = 300;
  c.height = 50;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  auto tile = PaintTile(*map, [](const Eigen::Vector3d&, uint8_t* px) { px[0] = px[1] = 7; });
  std::vector<uint8_t> out(300 * 50 * 3 + 3, 99);
  map->Remap(tile.data(), out.data());
  for (size_t i = 0; i < 300 * 50 * 3; i += 3) ASSERT_EQ(out[i], 7);
  EXPECT_EQ(out[300 * 50 * 3], 99);  // nothing written past the image
}

// The golden geometry of the pure part: a patch painted around a direction shows at the pixel
// DirectionToOutputPixel() names, on both sides, at the seam and across face edges.
class GoldenPatchTest : public ::testing::TestWithParam<std::tuple<double, double, bool>> {};

TEST_P(GoldenPatchTest, PatchAppearsWhereExpected) {
  const auto [az, el, bilinear] = GetParam();
  SphericalMapConfig c;
  c.interpolation = bilinear ? Interpolation::kBilinear : Interpolation::kNearest;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  const Eigen::Vector3d target = Dir(az, el);
  auto tile = PaintTile(*map, [&](const Eigen::Vector3d& d, uint8_t* px) {
    px[0] = d.dot(target) > std::cos(4 * kDeg) ? 255 : 0;
  });
  std::vector<uint8_t> out(static_cast<size_t>(c.width) * c.height * 3);
  map->Remap(tile.data(), out.data());
  double want_col, want_row;
  ASSERT_TRUE(DirectionToOutputPixel(c, target, &want_col, &want_row));
  double col, row;
  int count;
  ASSERT_TRUE(RedCentroid(out, c.width, c.height, want_col, &col, &row, &count));
  EXPECT_NEAR(col, want_col, 1.0);
  EXPECT_NEAR(row, want_row, 1.0);
  EXPECT_GT(count, 20);
}

INSTANTIATE_TEST_SUITE_P(
    Directions, GoldenPatchTest,
    ::testing::Combine(::testing::Values(0.0, 30.0, -30.0, 45.0, -45.0, 90.0, -90.0, 135.0,
                                         180.0, -170.0),
                       ::testing::Values(0.0, 12.0, -20.0), ::testing::Bool()));

TEST(SphericalMapTest, HorizonBandHasNoSeamGap) {
  auto map = SphericalMap::Create(SphericalMapConfig{}, nullptr);
  ASSERT_TRUE(map);
  // A band 2 degrees either side of the horizon, all the way round.
  auto tile = PaintTile(*map, [](const Eigen::Vector3d& d, uint8_t* px) {
    px[0] = std::abs(std::asin(d.normalized().z())) < 2 * kDeg ? 255 : 0;
  });
  std::vector<uint8_t> out(512 * 256 * 3);
  map->Remap(tile.data(), out.data());
  for (int col = 0; col < 512; ++col) {
    int rows = 0;
    for (int row = 0; row < 256; ++row) rows += out[3 * (row * 512 + col)] > 128;
    // 4 degrees at 256 / 60 px per degree: 17 rows, give or take a face pixel.
    EXPECT_GE(rows, 14) << "column " << col;
    EXPECT_LE(rows, 21) << "column " << col;
  }
}

TEST(SphericalMapTest, BottomUpAtlasGivesTheSameImage) {
  for (auto interp : {Interpolation::kNearest, Interpolation::kBilinear}) {
    SphericalMapConfig c;
    c.interpolation = interp;
    auto map = SphericalMap::Create(c, nullptr);
    ASSERT_TRUE(map);
    auto tile = PaintTile(*map, [](const Eigen::Vector3d& d, uint8_t* px) {
      px[0] = static_cast<uint8_t>(127 + 127 * d.x());
      px[1] = static_cast<uint8_t>(127 + 127 * d.y());
      px[2] = static_cast<uint8_t>(127 + 127 * d.z());
    });
    std::vector<uint8_t> want(512 * 256 * 3), got(512 * 256 * 3);
    map->Remap(tile.data(), want.data());

    // Place the tile at (ox, oy) from the top-left of a wider atlas stored bottom-up.
    const int aw = map->tile_width() + 40, ah = map->tile_height() + 30, ox = 17, oy = 11;
    std::vector<uint8_t> atlas(static_cast<size_t>(aw) * ah * 3, 0);
    for (int y = 0; y < map->tile_height(); ++y) {
      const int mem_row = ah - 1 - (oy + y);
      std::copy_n(tile.data() + 3 * static_cast<size_t>(y) * map->tile_width(),
                  3 * map->tile_width(), atlas.data() + 3 * (static_cast<size_t>(mem_row) * aw + ox));
    }
    map->SetAtlasStride(aw, true);
    map->Remap(atlas.data() + 3 * (static_cast<size_t>(ah - 1 - oy) * aw + ox), got.data());
    EXPECT_EQ(want, got);
  }
}

// Faces stacked in slots (the layout of a renderer drawing each face into its own layer of a
// texture array) give the image of faces side by side, for both projections.
TEST(SphericalMapTest, StackedFacesGiveTheSameImageAsFacesSideBySide) {
  SphericalMapConfig equirect;
  SphericalMapConfig doughnut;
  doughnut.projection = Projection::kDoughnut;
  doughnut.width = 256;
  doughnut.height = 192;
  doughnut.doughnut = DoughnutGeometry{127.5, 95.5, 25, 92, -50, 10, true};
  doughnut.face_size = 128;
  for (SphericalMapConfig c : {equirect, doughnut}) {
    auto side = SphericalMap::Create(c, nullptr);
    c.stack_faces = true;
    auto stacked = SphericalMap::Create(c, nullptr);
    ASSERT_TRUE(side && stacked);
    ASSERT_EQ(side->faces().size(), stacked->faces().size());
    int slot_h = 0;
    for (const FaceWindow& w : stacked->faces()) slot_h = std::max(slot_h, w.height);
    for (size_t j = 0; j < stacked->faces().size(); ++j) {
      const FaceWindow& w = stacked->faces()[j];
      EXPECT_EQ(w.tile_x, 0);
      EXPECT_EQ(w.tile_y + w.height, static_cast<int>(j + 1) * slot_h) << "bottom-aligned";
      EXPECT_EQ(w.width, side->faces()[j].width);
      EXPECT_EQ(w.height, side->faces()[j].height);
    }
    EXPECT_EQ(stacked->tile_height(), static_cast<int>(stacked->faces().size()) * slot_h);
    const auto paint = [](const Eigen::Vector3d& d, uint8_t* px) {
      px[0] = static_cast<uint8_t>(127 + 127 * d.x());
      px[1] = static_cast<uint8_t>(127 + 127 * d.y());
      px[2] = static_cast<uint8_t>(127 + 127 * d.z());
    };
    const auto a = PaintTile(*side, paint);
    const auto b = PaintTile(*stacked, paint);
    std::vector<uint8_t> want(static_cast<size_t>(c.width) * c.height * 3);
    std::vector<uint8_t> got(want.size());
    side->Remap(a.data(), want.data());
    stacked->Remap(b.data(), got.data());
    EXPECT_EQ(want, got);
  }
}

// The renderer reads its atlas back as BGRA or RGBA (no conversion in Mesa for a renderbuffer
// and a texture) or RGB. Each gives the image of the plain RGB tile, also when the tile ends the buffer (its top-right pixel is the
// buffer's last: the 4-byte copies must not read past it).
TEST(SphericalMapTest, AtlasFormatsGiveTheSameImageUpToTheBuffersEnd) {
  for (auto interp : {Interpolation::kNearest, Interpolation::kBilinear}) {
    for (auto format : {TilePixels::kRGB8, TilePixels::kBGRA8, TilePixels::kRGBA8}) {
      SphericalMapConfig c;
      c.interpolation = interp;
      auto map = SphericalMap::Create(c, nullptr);
      ASSERT_TRUE(map);
      auto tile = PaintTile(*map, [](const Eigen::Vector3d& d, uint8_t* px) {
        px[0] = static_cast<uint8_t>(127 + 127 * d.x());
        px[1] = static_cast<uint8_t>(127 + 127 * d.y());
        px[2] = static_cast<uint8_t>(127 + 127 * d.z());
      });
      std::vector<uint8_t> want(512 * 256 * 3), got(512 * 256 * 3, 7);
      map->Remap(tile.data(), want.data());

      const int bpp = format == TilePixels::kRGB8 ? 3 : 4;
      const int tw = map->tile_width(), th = map->tile_height();
      const int aw = tw + 5, ah = th, ox = 5;  // right edge; top row last in memory
      std::vector<uint8_t> atlas(static_cast<size_t>(aw) * ah * bpp, 0);
      for (int y = 0; y < th; ++y) {
        const size_t mem_row = static_cast<size_t>(ah - 1 - y);
        for (int x = 0; x < tw; ++x) {
          const uint8_t* src = tile.data() + 3 * (static_cast<size_t>(y) * tw + x);
          uint8_t* dst = atlas.data() + bpp * (mem_row * aw + ox + x);
          if (format == TilePixels::kBGRA8) {
            dst[0] = src[2], dst[1] = src[1], dst[2] = src[0], dst[3] = 255;
          } else if (format == TilePixels::kRGBA8) {
            dst[0] = src[0], dst[1] = src[1], dst[2] = src[2], dst[3] = 255;
          } else {
            dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
          }
        }
      }
      map->SetAtlasStride(aw, true, format);
      map->Remap(atlas.data() + bpp * (static_cast<size_t>(ah - 1) * aw + ox), got.data());
      EXPECT_EQ(want, got) << "bilinear " << (interp == Interpolation::kBilinear) << ", format "
                           << static_cast<int>(format);
    }
  }
}

TEST(SphericalMapTest, BilinearBlendsNeighboursAndKeepsFlatColours) {
  SphericalMapConfig c;
  c.interpolation = Interpolation::kBilinear;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  auto flat = PaintTile(*map, [](const Eigen::Vector3d&, uint8_t* px) {
    px[0] = 200, px[1] = 100, px[2] = 3;
  });
  std::vector<uint8_t> out(512 * 256 * 3);
  map->Remap(flat.data(), out.data());
  for (size_t i = 0; i < out.size(); i += 3) {
    ASSERT_EQ(out[i], 200);
    ASSERT_EQ(out[i + 1], 100);
    ASSERT_EQ(out[i + 2], 3);
  }
  // A vertical ramp over elevation comes out monotonic down every column.
  auto ramp = PaintTile(*map, [](const Eigen::Vector3d& d, uint8_t* px) {
    px[0] = static_cast<uint8_t>(std::clamp(127.5 + 250 * d.normalized().z(), 0.0, 255.0));
  });
  map->Remap(ramp.data(), out.data());
  for (int col = 0; col < 512; col += 17) {
    for (int row = 1; row < 256; ++row) {
      ASSERT_LE(out[3 * (row * 512 + col)], out[3 * ((row - 1) * 512 + col)] + 1)
          << col << " " << row;
    }
  }
}

TEST(SphericalMapTest, SourcePixelLiesInItsFaceWindow) {
  auto map = SphericalMap::Create(SphericalMapConfig{}, nullptr);
  ASSERT_TRUE(map);
  int x, y;
  // The centre column samples the front window, the first column the back window.
  map->SourcePixel(256, 128, &x, &y);
  EXPECT_GE(x, map->faces()[0].tile_x);
  EXPECT_LT(x, map->faces()[0].tile_x + map->faces()[0].width);
  map->SourcePixel(0, 128, &x, &y);
  EXPECT_GE(x, map->faces()[2].tile_x);
  EXPECT_LT(x, map->faces()[2].tile_x + map->faces()[2].width);
  EXPECT_EQ(map->faces()[2].face, CubeFace::kBack);
}

TEST(SphericalMapTest, BadConfigurationIsRefusedWithTheField) {
  struct Case {
    std::function<void(SphericalMapConfig*)> change;
    const char* field;
  };
  const std::vector<Case> cases = {
      {[](SphericalMapConfig* c) { c->width = 0; }, "width"},
      {[](SphericalMapConfig* c) { c->height = -4; }, "height"},
      {[](SphericalMapConfig* c) { c->hfov_deg = 361; }, "hfov"},
      {[](SphericalMapConfig* c) { c->hfov_deg = 0; }, "hfov"},
      {[](SphericalMapConfig* c) { c->vfov_deg = 180; }, "vfov"},
      {[](SphericalMapConfig* c) { c->vfov_deg = std::nan(""); }, "vfov"},
      {[](SphericalMapConfig* c) { c->face_size = 0; }, "face_size"},
  };
  for (const Case& k : cases) {
    SphericalMapConfig c;
    k.change(&c);
    std::string error;
    EXPECT_FALSE(SphericalMap::Create(c, &error));
    EXPECT_NE(error.find(k.field), std::string::npos) << error;
  }
}

// ---- The doughnut projection (the Bupimo's Bubblescope) and the controller's geometry ----

// The Bupimo's doughnut: 1024 x 768, centre (511.5, 383.5), radii 100 and 370 px, elevation
// -50 degrees at the inner radius to +10 at the outer.
SphericalMapConfig Doughnut(bool mirrored = false) {
  SphericalMapConfig c;
  c.projection = Projection::kDoughnut;
  c.width = 1024;
  c.height = 768;
  c.face_size = 64;  // small: the geometry does not depend on it
  c.doughnut.cx = 511.5;
  c.doughnut.cy = 383.5;
  c.doughnut.inner_radius = 100;
  c.doughnut.outer_radius = 370;
  c.doughnut.elev_inner_deg = -50;
  c.doughnut.elev_outer_deg = 10;
  c.doughnut.mirrored = mirrored;
  return c;
}

double WrapDeg(double a) {
  while (a > 180) a -= 360;
  while (a <= -180) a += 360;
  return a;
}

struct GoldenDoughnut {
  double az_deg, el_deg;  // direction, camera frame
  double col, row;        // where it appears, continuous output coordinates (centres at +0.5)
};

// Worked by hand from the definition: r = 100 + (el + 50) / 60 * 270, x = cx + r cos(az),
// y = cy - r sin(az) (controller pixels), col = x + 0.5, row = y + 0.5.
const GoldenDoughnut kGoldenDoughnut[] = {
    {0, -20, 747.0, 384.0},                 // ahead: right of the centre, r = 235
    {90, 10, 512.0, 14.0},                  // left, outer edge: straight up, r = 370
    {-90, -50, 512.0, 484.0},               // right, inner edge: straight down, r = 100
    {180, -35, 344.5, 384.0},               // behind: left of the centre, r = 167.5
    {45, -5, 725.8998, 170.1002},           // ahead-left, r = 302.5
    {-135, 0, 282.1903, 613.8097},          // behind-right, r = 325
};

TEST(DoughnutMapTest, GoldenDirectionsLandOnTheirPixels) {
  const SphericalMapConfig c = Doughnut();
  for (const GoldenDoughnut& g : kGoldenDoughnut) {
    double col, row;
    ASSERT_TRUE(DirectionToOutputPixel(c, Dir(g.az_deg, g.el_deg), &col, &row)) << g.az_deg;
    EXPECT_NEAR(col, g.col, 1e-3) << "az " << g.az_deg << " el " << g.el_deg;
    EXPECT_NEAR(row, g.row, 1e-3) << "az " << g.az_deg << " el " << g.el_deg;
    // And back: the pixel's own direction is the golden one.
    double az, el;
    OutputPixelAngles(c, col, row, &az, &el);
    EXPECT_NEAR(WrapDeg(az / kDeg - g.az_deg), 0, 1e-9);
    EXPECT_NEAR(el / kDeg, g.el_deg, 1e-9);
    EXPECT_TRUE(OutputPixelInView(c, col, row));
  }
}

// The controller computes a detection's bearing from its pixel with forager::Geometry
// (profile.h). Fed the camera's own geometry, that bearing is the true azimuth, for every
// golden direction and for a sweep, mirrored or not; and Geometry::Usable is the annulus.
TEST(DoughnutMapTest, ControllerBearingEqualsTrueAzimuth) {
  for (bool mirrored : {false, true}) {
    const SphericalMapConfig c = Doughnut(mirrored);
    const Geometry g = CameraGeometry(c, ProfileKind::kBupimo);
    EXPECT_EQ(g.projection, Projection::kDoughnut);
    EXPECT_EQ(g.width, 1024);
    EXPECT_EQ(g.height, 768);
    for (double az = -179; az <= 180; az += 7) {
      for (double el = -49.5; el <= 9.5; el += 5.9) {
        double col, row;
        ASSERT_TRUE(DirectionToOutputPixel(c, Dir(az, el), &col, &row));
        // Controller pixels: the centre of output pixel (i, j) is (i, j).
        double bearing, distance;
        g.BearingDistance(col - 0.5, row - 0.5, &bearing, &distance);
        EXPECT_NEAR(WrapDeg(bearing / kDeg - az), 0, 1e-6)
            << "az " << az << " el " << el << " mirrored " << mirrored;
        const double r = c.doughnut.inner_radius + (el + 50) / 60 * (c.doughnut.outer_radius - c.doughnut.inner_radius);
        EXPECT_NEAR(distance, r / c.doughnut.outer_radius, 1e-9);
        EXPECT_TRUE(g.Usable(col - 0.5, row - 0.5));
      }
    }
    // Usable() and the map's own view agree on every pixel centre of a coarse grid.
    for (int row = 0; row < c.height; row += 9) {
      for (int col = 0; col < c.width; col += 9) {
        EXPECT_EQ(g.Usable(col, row), OutputPixelInView(c, col + 0.5, row + 0.5))
            << col << ", " << row;
      }
    }
  }
  // Unmirrored, the robot's left (bearing +90 degrees) is the image's top.
  double col, row;
  ASSERT_TRUE(DirectionToOutputPixel(Doughnut(), Dir(90, -20), &col, &row));
  EXPECT_LT(row, 383.5);
  ASSERT_TRUE(DirectionToOutputPixel(Doughnut(true), Dir(90, -20), &col, &row));
  EXPECT_GT(row, 383.5);
}

// Farther ground points appear farther out, so the controller's "distance" grows with range
// (thesis Figure 4.16), for an eye 17 cm above the floor (the Bupimo's Bubblescope).
TEST(DoughnutMapTest, ImageDistanceGrowsWithGroundRange) {
  const SphericalMapConfig c = Doughnut();
  const Geometry g = CameraGeometry(c, ProfileKind::kBupimo);
  double last = -1;
  for (double range = 0.15; range <= 3.0; range += 0.05) {
    const Eigen::Vector3d to_ground(range * std::cos(0.3), range * std::sin(0.3), -0.17);
    double col, row;
    ASSERT_TRUE(DirectionToOutputPixel(c, to_ground, &col, &row)) << range;
    double bearing, distance;
    g.BearingDistance(col - 0.5, row - 0.5, &bearing, &distance);
    EXPECT_GT(distance, last) << range;
    EXPECT_NEAR(bearing, 0.3, 1e-9);
    last = distance;
  }
  // Closer than the inner radius's elevation (-50 degrees: 14 cm) the floor is out of view.
  EXPECT_FALSE(OutputPixelInView(c, 511.5 + 50 + 0.5, 383.5 + 0.5));
  double col, row;
  EXPECT_FALSE(DirectionToOutputPixel(c, Eigen::Vector3d(0.10, 0, -0.17), &col, &row));
  EXPECT_FALSE(DirectionToOutputPixel(c, Dir(0, 11), &col, &row));
}

TEST(DoughnutMapTest, FacesFollowTheElevationRange) {
  struct Case {
    double lo, hi;
    bool up, down;
  };
  // A side face reaches +-45 degrees at its centre column and +-35.26 at its corners.
  for (const Case& k : {Case{-30, 20, false, false}, Case{-50, 10, false, true},
                        Case{-20, 60, true, false}, Case{-70, 70, true, true}}) {
    SphericalMapConfig c = Doughnut();
    c.doughnut.elev_inner_deg = k.lo;
    c.doughnut.elev_outer_deg = k.hi;
    std::string error;
    auto map = SphericalMap::Create(c, &error);
    ASSERT_TRUE(map) << error;
    const auto& req = map->RequiredFaces();
    EXPECT_EQ(req[static_cast<int>(CubeFace::kUp)], k.up) << k.lo << ".." << k.hi;
    EXPECT_EQ(req[static_cast<int>(CubeFace::kDown)], k.down) << k.lo << ".." << k.hi;
    for (CubeFace f : {CubeFace::kFront, CubeFace::kLeft, CubeFace::kBack, CubeFace::kRight}) {
      EXPECT_TRUE(req[static_cast<int>(f)]) << CubeFaceName(f);
    }
  }
}

// Remap over a tile painted from directions: a red patch at a golden direction appears at its
// golden pixel, its controller bearing is the patch's azimuth, and outside the annulus the
// image is black even where the tile is white.
TEST(DoughnutMapTest, RemappedPatchSitsAtItsGoldenPixelAndOutsideIsBlack) {
  SphericalMapConfig c = Doughnut();
  c.face_size = 256;
  auto map = SphericalMap::Create(c, nullptr);
  ASSERT_TRUE(map);
  const Geometry g = CameraGeometry(c, ProfileKind::kBupimo);
  for (const GoldenDoughnut& gd : kGoldenDoughnut) {
    if (gd.el_deg <= -47 || gd.el_deg >= 7) continue;  // patch would be cut by the annulus
    const Eigen::Vector3d target = Dir(gd.az_deg, gd.el_deg);
    auto tile = PaintTile(*map, [&](const Eigen::Vector3d& d, uint8_t* px) {
      const bool red = d.dot(target) > std::cos(2 * kDeg);
      px[0] = 255;
      px[1] = px[2] = red ? 0 : 255;
    });
    std::vector<uint8_t> out(static_cast<size_t>(c.width) * c.height * 3, 7);
    map->Remap(tile.data(), out.data());
    double sc = 0, sr = 0;
    int k = 0, white_outside = 0;
    for (int row = 0; row < c.height; ++row) {
      for (int col = 0; col < c.width; ++col) {
        const uint8_t* px = out.data() + 3 * (static_cast<size_t>(row) * c.width + col);
        if (!OutputPixelInView(c, col + 0.5, row + 0.5)) {
          white_outside += px[0] != 0 || px[1] != 0 || px[2] != 0;
          continue;
        }
        if (px[0] == 255 && px[1] == 0) sc += col + 0.5, sr += row + 0.5, ++k;
      }
    }
    EXPECT_EQ(white_outside, 0);
    ASSERT_GT(k, 20) << gd.az_deg;
    // The patch's centroid (a disc warped by the projection) lies within a pixel or two.
    EXPECT_NEAR(sc / k, gd.col, 2.0) << "az " << gd.az_deg << " el " << gd.el_deg;
    EXPECT_NEAR(sr / k, gd.row, 2.0) << "az " << gd.az_deg << " el " << gd.el_deg;
    double bearing, distance;
    g.BearingDistance(sc / k - 0.5, sr / k - 0.5, &bearing, &distance);
    EXPECT_NEAR(WrapDeg(bearing / kDeg - gd.az_deg), 0, 0.5);
    int tx, ty;
    map->SourcePixel(0, 0, &tx, &ty);
    EXPECT_EQ(tx, -1);
  }
}

TEST(DoughnutMapTest, BadDoughnutIsRefusedWithTheField) {
  struct Case {
    std::function<void(SphericalMapConfig*)> change;
    const char* field;
  };
  const std::vector<Case> cases = {
      {[](SphericalMapConfig* c) { c->doughnut.outer_radius = 100; }, "radii"},
      {[](SphericalMapConfig* c) { c->doughnut.inner_radius = -1; }, "radii"},
      {[](SphericalMapConfig* c) { c->doughnut.elev_outer_deg = -60; }, "elevations"},
      {[](SphericalMapConfig* c) { c->doughnut.elev_inner_deg = -90; }, "elevations"},
      {[](SphericalMapConfig* c) { c->doughnut.cx = std::nan(""); }, "centre"},
      {[](SphericalMapConfig* c) { c->doughnut.cx = 5000; }, "outside the image"},
  };
  for (const Case& k : cases) {
    SphericalMapConfig c = Doughnut();
    k.change(&c);
    std::string error;
    EXPECT_FALSE(SphericalMap::Create(c, &error));
    EXPECT_NE(error.find(k.field), std::string::npos) << error;
  }
  // hfov and vfov do not apply to the doughnut.
  SphericalMapConfig c = Doughnut();
  c.vfov_deg = 0;
  EXPECT_TRUE(SphericalMap::Create(c, nullptr));
}

}  // namespace
}  // namespace forager
