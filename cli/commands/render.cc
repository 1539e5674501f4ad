// forager render SCENE --robot NAME|INDEX [--time S] --out view.png [--faces]
//
// Steps the scene's physics to time S with zero controls, renders every camera robot's
// spherical image once (as a control tick would) and writes one robot's image as PNG; with
// --faces also the face atlas (every robot's cube-face windows as rendered) beside it, as
// <out>_faces.png.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command.h"
#include "options.h"
#include "forager/install_paths.h"
#include "forager/mujoco_util.h"
#include "forager/scene_config.h"
#include "forager/spherical_renderer.h"

namespace forager::cli {
namespace {

struct RenderArgs {
  std::string scene;
  std::string robot;
  double time = 0;
  std::string out;
  bool faces = false;
  int face_size = 0;
  bool bilinear = false;
};

// Writes an RGB8 buffer as PNG; throws on failure.
void WritePng(const std::string& path, const uint8_t* rgb, int width, int height) {
  cv::Mat view(height, width, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    throw BadInput(path + ": " + e.what());
  }
  if (!ok) throw BadInput(path + ": cannot write the PNG (does the folder exist?)");
}

std::string FacesPath(const std::string& out) {
  const size_t dot = out.rfind('.');
  const size_t slash = out.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return out + "_faces.png";
  }
  return out.substr(0, dot) + "_faces" + out.substr(dot);
}

int Render(const RenderArgs& a) {
  CheckOutFile("--out", a.out);
  InstallMujocoHandlers();
  std::string error;
  ModelPtr m = LoadModel(a.scene, &error);
  if (!m) throw BadInput(error);
  SceneConfig sc;
  if (!ReadSceneConfig(m.get(), a.scene, &sc, &error)) throw BadInput(error);
  if (sc.robots.empty()) throw BadInput(a.scene + ": no camera robot in the scene");

  // The robot, by name or by index among the camera robots.
  int which = -1;
  for (size_t i = 0; i < sc.robots.size(); ++i) {
    if (sc.robots[i].name == a.robot) which = static_cast<int>(i);
  }
  if (which < 0 && !a.robot.empty() &&
      a.robot.find_first_not_of("0123456789") == std::string::npos) {
    const int index = std::stoi(a.robot);
    if (index < static_cast<int>(sc.robots.size())) which = index;
  }
  if (which < 0) {
    std::string names;
    for (const auto& r : sc.robots) names += (names.empty() ? "" : ", ") + r.name;
    throw BadInput("--robot: no camera robot '" + a.robot + "' in " + a.scene + " (have " +
                   names + ", or an index 0.." + std::to_string(sc.robots.size() - 1) + ")");
  }
  if (!(a.time >= 0)) throw BadInput("--time must be >= 0 seconds");

  // Physics to the requested time, motors idle.
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  while (d->time < a.time) {
    mju_zero(d->ctrl, m->nu);
    mj_step(m.get(), d.get());
  }
  mj_forward(m.get(), d.get());

  CameraConfig cam = SceneCameraConfig(sc);
  if (a.face_size > 0) cam.face_size = a.face_size;
  if (a.bilinear) cam.interpolation = Interpolation::kBilinear;
  std::vector<std::string> names;
  for (const auto& r : sc.robots) names.push_back(r.name);
  auto renderer = SphericalRenderer::Create(m.get(), names, cam, &error);
  if (!renderer) throw BadInput(a.scene + ": camera: " + error);
  if (!renderer->Render(m.get(), d.get(), &error)) throw std::runtime_error(error);

  WritePng(a.out, renderer->Image(which), renderer->width(), renderer->height());
  std::printf("%s: %s at t = %.3f s, %d x %d px -> %s\n", a.scene.c_str(),
              sc.robots[which].name.c_str(), d->time, renderer->width(), renderer->height(),
              a.out.c_str());
  if (a.faces) {
    const std::string path = FacesPath(a.out);
    const std::vector<uint8_t> atlas = renderer->FaceAtlas();
    WritePng(path, atlas.data(), renderer->atlas_width(), renderer->atlas_height());
    int tx, ty;
    renderer->AtlasTileOrigin(which, &tx, &ty);
    std::printf("face atlas %d x %d px -> %s (%s's tile at x %d, y %d; faces:",
                renderer->atlas_width(), renderer->atlas_height(), path.c_str(),
                sc.robots[which].name.c_str(), tx, ty);
    for (const FaceWindow& w : renderer->map().faces()) {
      std::printf(" %s %dx%d", CubeFaceName(w.face), w.width, w.height);
    }
    std::printf(")\n");
  }
  return kExitOk;
}

Registrar reg("render", "Write one robot's spherical camera image as PNG",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<RenderArgs>();
                sub.add_option("scene", a->scene, "MJCF scene file")->required();
                sub.add_option("--robot", a->robot, "camera robot: body name or index")
                    ->required();
                sub.add_option("--time", a->time, "simulated seconds to step first (motors idle)")
                    ->capture_default_str();
                sub.add_option("--out", a->out, "PNG file to write")->required();
                sub.add_flag("--faces", a->faces,
                             "also write the face atlas as <out>_faces.png");
                sub.add_option("--face-size", a->face_size,
                               "override the scene's cube-face size, pixels")
                    ->check(CLI::PositiveNumber);
                sub.add_flag("--bilinear", a->bilinear, "bilinear instead of nearest sampling");
                return [a]() {
                  a->scene = FindScene(a->scene);  // an installed scene from any folder
                  return Render(*a);
                };
              });

}  // namespace
}  // namespace forager::cli
