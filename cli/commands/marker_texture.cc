// forager marker-texture --tag ID --band R,G,B --out FILE.png
//
// Writes the texture of one Bupimo-arena wall marker (thesis 4.6 and Figure 5.10: a colour band
// plus an AprilTag 16h5), as models/generate.py's Bupimo scenes use it on the nest and source
// markers (models/textures/). The tag comes from libapriltag's own 16h5 family
// (forager::RenderTag16h5), so the texture is the code the controller's detector decodes.
//
// Layout, 280 x 280 px for the 14 x 14 cm marker (20 px per cm): the tag's 8 x 8 cells of
// 26 px (its white ring included; the black square is 6 cells, 7.8 cm) centred across the top
// 210 px on white; the bottom 70 px (3.5 cm) are the colour band.
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "command.h"
#include "options.h"
#include "forager/apriltag_detector.h"

namespace forager::cli {
namespace {

constexpr int kSide = 280;     // px, the whole marker
constexpr int kBand = 70;      // px, the colour band at the bottom
constexpr int kCellPx = 26;    // px per tag cell

struct MarkerArgs {
  int tag = 0;
  std::string band;
  std::string out;
};

int WriteMarker(const MarkerArgs& a) {
  CheckOutFile("--out", a.out);
  int rgb[3];
  char extra;
  if (std::sscanf(a.band.c_str(), "%d,%d,%d%c", &rgb[0], &rgb[1], &rgb[2], &extra) != 3 ||
      rgb[0] < 0 || rgb[0] > 255 || rgb[1] < 0 || rgb[1] > 255 || rgb[2] < 0 || rgb[2] > 255) {
    throw BadInput("--band: expected R,G,B with each in 0..255, got '" + a.band + "'");
  }
  const cv::Mat tag = RenderTag16h5(a.tag, kCellPx, 0);
  if (tag.empty()) throw BadInput("--tag: expected a 16h5 id in 0..29, got " + std::to_string(a.tag));
  cv::Mat bgr(kSide, kSide, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat tag_bgr;
  cv::cvtColor(tag, tag_bgr, cv::COLOR_GRAY2BGR);
  const int x0 = (kSide - tag.cols) / 2;
  const int y0 = (kSide - kBand - tag.rows) / 2;
  tag_bgr.copyTo(bgr(cv::Rect(x0, y0, tag.cols, tag.rows)));
  bgr(cv::Rect(0, kSide - kBand, kSide, kBand)).setTo(cv::Scalar(rgb[2], rgb[1], rgb[0]));
  bool ok = false;
  try {
    ok = cv::imwrite(a.out, bgr);
  } catch (const cv::Exception& e) {
    throw BadInput(a.out + ": " + e.what());
  }
  if (!ok) throw BadInput(a.out + ": cannot write the PNG (does the folder exist?)");
  std::printf("tag16h5 id %d, band %d,%d,%d -> %s (%d x %d px)\n", a.tag, rgb[0], rgb[1], rgb[2],
              a.out.c_str(), kSide, kSide);
  return kExitOk;
}

Registrar reg("marker-texture",
              "Write a wall marker texture: AprilTag 16h5 over a colour band (Bupimo arena)",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<MarkerArgs>();
                sub.add_option("--tag", a->tag, "16h5 id, 0..29")->required();
                sub.add_option("--band", a->band, "band colour R,G,B (0..255)")->required();
                sub.add_option("--out", a->out, "PNG file to write")->required();
                return [a]() { return WriteMarker(*a); };
              });

}  // namespace
}  // namespace forager::cli
