#include "forager/pixy_camera.h"

#include <GL/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "fast_scene.h"
#include "forager/egl_context.h"

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

PixyOptions PixyOptionsOf(const SceneConfig& c) {
  PixyOptions o;
  o.hfov_deg = c.pixy_hfov_deg;
  o.vfov_deg = c.pixy_vfov_deg;
  o.rows = c.pixy_rows;
  o.signature = c.pixy_signature;
  o.far = c.camera_far;
  return o;
}

std::unique_ptr<PixyCamera> PixyCamera::Create(const mjModel* m, const std::vector<int>& sites,
                                               const PixyOptions& options, std::string* error) {
  if (!(options.hfov_deg > 0 && options.hfov_deg < 170) ||
      !(options.vfov_deg > 0 && options.vfov_deg < 170) || options.rows < 8 ||
      !(options.near > 0) || !(options.far > options.near)) {
    std::ostringstream msg;
    msg << "Pixy: fields of view must lie in (0, 170) degrees, rows >= 8 and 0 < near < far; got "
        << options.hfov_deg << " x " << options.vfov_deg << " degrees, " << options.rows
        << " rows, near " << options.near << ", far " << options.far;
    *error = msg.str();
    return nullptr;
  }
  for (int s : sites) {
    if (s < 0 || s >= m->nsite) {
      *error = "Pixy: no site #" + std::to_string(s);
      return nullptr;
    }
  }
  std::unique_ptr<PixyCamera> p(new PixyCamera());
  p->options_ = options;
  p->sites_ = sites;
  const double aspect =
      std::tan(options.hfov_deg * kPi / 360) / std::tan(options.vfov_deg * kPi / 360);
  p->columns_ = std::max(1, static_cast<int>(std::lround(options.rows * aspect)));
  mjv_defaultScene(&p->scn_);
  mjr_defaultContext(&p->con_);
  mjv_defaultOption(&p->opt_);
  p->opt_.flags[mjVIS_RANGEFINDER] = 0;  // rays are a debugging aid (SphericalRenderer)
  mjv_defaultCamera(&p->cam_);

  std::string problem;
  p->egl_ = EglContext::ForThisThread(&problem);
  if (!p->egl_ || !p->egl_->MakeCurrent(&problem)) {
    *error = "Pixy: EGL: " + problem;
    return nullptr;
  }
  // MuJoCo's render context on a copy of the model whose offscreen buffer holds every view side
  // by side, without multisampling or shadows.
  mjModel* copy = mj_copyModel(nullptr, m);
  if (!copy) {
    *error = "Pixy: mj_copyModel failed";
    return nullptr;
  }
  const int n = std::max(1, static_cast<int>(sites.size()));
  copy->vis.global.offwidth = n * p->columns_;
  copy->vis.global.offheight = options.rows;
  copy->vis.quality.offsamples = 0;
  copy->vis.quality.shadowsize = 0;
  mjr_makeContext(copy, &p->con_, mjFONTSCALE_100);
  mj_deleteModel(copy);
  p->context_made_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &p->con_);
  if (p->con_.currentBuffer != mjFB_OFFSCREEN || p->con_.offWidth < n * p->columns_ ||
      p->con_.offHeight < options.rows) {
    *error = "Pixy: MuJoCo's offscreen framebuffer is not available at " +
             std::to_string(n * p->columns_) + " x " + std::to_string(options.rows) + " px";
    return nullptr;
  }
  mjv_makeScene(m, &p->scn_, 2 * (m->ngeom + m->nsite) + 1000);
  p->scene_made_ = true;
  SetFastSceneFlags(&p->scn_);
  p->scn_.stereo = mjSTEREO_NONE;
  p->scn_.enabletransform = 0;
  p->strip_.assign(static_cast<size_t>(n) * p->columns_ * options.rows * 3, 0);
  p->images_.assign(sites.size(),
                    std::vector<uint8_t>(static_cast<size_t>(p->columns_) * options.rows * 3, 0));
  p->blocks_.assign(sites.size(), {});
  return p;
}

PixyCamera::~PixyCamera() {
  std::string ignored;
  if (egl_ && egl_->MakeCurrent(&ignored)) {
    if (context_made_) mjr_freeContext(&con_);
  }
  if (scene_made_) mjv_freeScene(&scn_);
}

bool PixyCamera::Sense(const mjModel* m, mjData* d, std::string* error) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!egl_->MakeCurrent(error)) return false;
  mjv_updateScene(m, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) {
    *error = "Pixy: MuJoCo's offscreen framebuffer is no longer current";
    return false;
  }
  const int w = columns_, h = options_.rows;
  const float near = static_cast<float>(options_.near);
  const float half_v = near * static_cast<float>(std::tan(options_.vfov_deg * kPi / 360));
  for (size_t i = 0; i < sites_.size(); ++i) {
    // At the site, looking along its x axis, its z axis up (site_xmat is row-major: column k
    // is the site's axis k in the world).
    const mjtNum* pos = d->site_xpos + 3 * sites_[i];
    const mjtNum* mat = d->site_xmat + 9 * sites_[i];
    mjvGLCamera cam;
    for (int k = 0; k < 3; ++k) {
      cam.pos[k] = static_cast<float>(pos[k]);
      cam.forward[k] = static_cast<float>(mat[3 * k]);
      cam.up[k] = static_cast<float>(mat[3 * k + 2]);
    }
    // mjr_render takes the frustum's width from the viewport: columns / rows of its height.
    cam.frustum_center = 0;
    cam.frustum_bottom = -half_v;
    cam.frustum_top = half_v;
    cam.frustum_near = near;
    cam.frustum_far = static_cast<float>(options_.far);
    scn_.camera[0] = cam;
    scn_.camera[1] = cam;
    for (int l = 0; l < scn_.nlight; ++l) {
      if (!scn_.lights[l].headlight) continue;
      std::copy(cam.pos, cam.pos + 3, scn_.lights[l].pos);
      std::copy(cam.forward, cam.forward + 3, scn_.lights[l].dir);
    }
    mjr_render(mjrRect{static_cast<int>(i) * w, 0, w, h}, &scn_, &con_);
  }
  const int n = static_cast<int>(sites_.size());
  if (n > 0) mjr_readPixels(strip_.data(), nullptr, mjrRect{0, 0, n * w, h}, &con_);
  for (int i = 0; i < n; ++i) {
    // The strip's rows run bottom-up; the view's top-down.
    for (int y = 0; y < h; ++y) {
      const uint8_t* src = strip_.data() + (static_cast<size_t>(h - 1 - y) * n * w + i * w) * 3;
      std::copy(src, src + static_cast<size_t>(w) * 3,
                images_[i].data() + static_cast<size_t>(y) * w * 3);
    }
    FindBlocks(i);
  }
  last_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

void PixyCamera::FindBlocks(int i) {
  const int w = columns_, h = options_.rows;
  const cv::Mat rgb(h, w, CV_8UC3, images_[i].data());
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  cv::Mat mask(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const uint8_t* px = hsv.ptr<uint8_t>(y);
    uint8_t* out = mask.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x, px += 3) {
      out[x] = options_.colour.Contains(px[0], px[1], px[2]) ? 255 : 0;
    }
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  std::vector<std::pair<int, forager_pixy_block>> found;  // (pixels, block)
  const double sx = static_cast<double>(FORAGER_PIXY_FRAME_WIDTH) / w;
  const double sy = static_cast<double>(FORAGER_PIXY_FRAME_HEIGHT) / h;
  for (int k = 1; k < count; ++k) {  // label 0 is the background
    const int pixels = stats.at<int>(k, cv::CC_STAT_AREA);
    if (pixels < kMinBlockPixels) continue;
    const int left = stats.at<int>(k, cv::CC_STAT_LEFT), top = stats.at<int>(k, cv::CC_STAT_TOP);
    const int bw = stats.at<int>(k, cv::CC_STAT_WIDTH), bh = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    forager_pixy_block b{};
    b.signature = options_.signature;
    b.x = static_cast<int32_t>(std::lround((left + 0.5 * bw) * sx));
    b.y = static_cast<int32_t>(std::lround((top + 0.5 * bh) * sy));
    b.width = static_cast<int32_t>(std::lround(bw * sx));
    b.height = static_cast<int32_t>(std::lround(bh * sy));
    found.push_back({pixels, b});
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  blocks_[i].clear();
  for (const auto& f : found) {
    if (blocks_[i].size() == FORAGER_MAX_PIXY_BLOCKS) break;
    blocks_[i].push_back(f.second);
  }
}

}  // namespace forager
