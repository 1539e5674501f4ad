#include "forager/spherical_renderer.h"

#include <EGL/egl.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "batched_faces.h"
#include "fast_scene.h"
#include "forager/egl_context.h"
#include "forager/mujoco_util.h"

namespace forager {
namespace {

using Clock = std::chrono::steady_clock;

double MsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Largest atlas side we ask for, pixels (llvmpipe and NVIDIA allow 16384).
constexpr int kMaxAtlasSide = 16384;

float Dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string NameOf(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : "";
}

}  // namespace

// The OpenGL 3.0 entry points of layered faces, looked up through EGL (as glBindFramebuffer).
struct SphericalRenderer::LayerGl {
  PFNGLTEXIMAGE3DPROC tex_image_3d = nullptr;
  PFNGLFRAMEBUFFERTEXTURELAYERPROC framebuffer_texture_layer = nullptr;
  PFNGLGENFRAMEBUFFERSPROC gen_framebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers = nullptr;
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC check_framebuffer_status = nullptr;
  PFNGLGENRENDERBUFFERSPROC gen_renderbuffers = nullptr;
  PFNGLDELETERENDERBUFFERSPROC delete_renderbuffers = nullptr;
  PFNGLBINDRENDERBUFFERPROC bind_renderbuffer = nullptr;
  PFNGLRENDERBUFFERSTORAGEPROC renderbuffer_storage = nullptr;
  PFNGLFRAMEBUFFERRENDERBUFFERPROC framebuffer_renderbuffer = nullptr;

  template <typename F>
  static bool Get(const char* name, F* f) {
    *f = reinterpret_cast<F>(eglGetProcAddress(name));
    return *f != nullptr;
  }
  bool Load() {
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (version == nullptr || std::atoi(version) < 3) return false;
    return Get("glTexImage3D", &tex_image_3d) &&
           Get("glFramebufferTextureLayer", &framebuffer_texture_layer) &&
           Get("glGenFramebuffers", &gen_framebuffers) &&
           Get("glDeleteFramebuffers", &delete_framebuffers) &&
           Get("glBindFramebuffer", &bind_framebuffer) &&
           Get("glCheckFramebufferStatus", &check_framebuffer_status) &&
           Get("glGenRenderbuffers", &gen_renderbuffers) &&
           Get("glDeleteRenderbuffers", &delete_renderbuffers) &&
           Get("glBindRenderbuffer", &bind_renderbuffer) &&
           Get("glRenderbufferStorage", &renderbuffer_storage) &&
           Get("glFramebufferRenderbuffer", &framebuffer_renderbuffer);
  }
  int MaxLayers() const {
    GLint layers = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &layers);
    return layers;
  }
};

SphericalRenderer::SphericalRenderer(const CameraConfig& config, SphericalMap map)
    : config_(config), map_(std::move(map)) {
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  mjv_defaultOption(&opt_);
  // Rangefinder rays are a debugging aid, not part of the world: drawn (yellow by default) they
  // would be seen by every camera, e.g. as the Bupimo's yellow nest colour.
  opt_.flags[mjVIS_RANGEFINDER] = 0;
  mjv_defaultCamera(&cam_);
}

SphericalRenderer::~SphericalRenderer() {
  std::string ignored;
  if (egl_ && egl_->MakeCurrent(&ignored)) {
    batch_.reset();
    FreeLayers();
    if (context_made_) mjr_freeContext(&con_);
  }
  if (scene_made_) mjv_freeScene(&scn_);
}

const std::string& SphericalRenderer::context_description() const {
  return egl_->description();
}

SphericalMapConfig MapConfigOf(const CameraConfig& config) {
  SphericalMapConfig mc;
  mc.width = config.width;
  mc.height = config.height;
  mc.hfov_deg = config.hfov_deg;
  mc.vfov_deg = config.vfov_deg;
  mc.face_size = config.face_size;
  mc.mirror = config.mirror;
  mc.interpolation = config.interpolation;
  mc.crop = config.crop;
  mc.projection = config.projection;
  mc.doughnut = config.doughnut;
  return mc;
}

std::vector<int> CameraHiddenFor(const mjModel* m, const std::vector<std::string>& robots,
                                 const std::vector<std::string>& own_visible, int type) {
  std::vector<int> body_owner(m->nbody, -1);
  for (size_t k = 0; k < robots.size(); ++k) {
    const int body = mj_name2id(m, mjOBJ_BODY, robots[k].c_str());
    if (body > 0) body_owner[body] = static_cast<int>(k);
  }
  // Children inherit their parent's owner (bodies are ordered parents first).
  for (int b = 1; b < m->nbody; ++b) {
    if (body_owner[b] < 0 && m->body_parentid[b] > 0) body_owner[b] = body_owner[m->body_parentid[b]];
  }
  const int count = type == mjOBJ_SITE ? m->nsite : m->ngeom;
  std::vector<int> hidden(count, -1);
  for (int id = 0; id < count; ++id) {
    const int body = type == mjOBJ_SITE ? m->site_bodyid[id] : m->geom_bodyid[id];
    const std::string name = NameOf(m, type, id);
    int owner = body >= 0 ? body_owner[body] : -1;
    // A robot-named object outside the robot's body tree is its own too.
    for (size_t k = 0; owner < 0 && k < robots.size(); ++k) {
      if (name.rfind(robots[k] + "_", 0) == 0) owner = static_cast<int>(k);
    }
    for (const std::string& suffix : own_visible) {
      if (owner >= 0 && EndsWith(name, suffix)) owner = -1;
    }
    hidden[id] = owner;
  }
  return hidden;
}

std::vector<double> CameraGeomRanges(const mjModel* m, const CameraConfig& config) {
  std::vector<double> ranges(m->ngeom, config.far);
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = NameOf(m, mjOBJ_GEOM, g);
    for (const SightingRange& s : config.sighting) {
      if (!NameMatchesPattern(name, s.pattern)) continue;
      ranges[g] = std::min(s.range, config.far);
      break;
    }
  }
  return ranges;
}

std::unique_ptr<SphericalRenderer> SphericalRenderer::Create(
    const mjModel* m, const std::vector<std::string>& robots, const CameraConfig& config,
    std::string* error) {
  // Configuration.
  SphericalMapConfig mc = MapConfigOf(config);
  std::string problem;
  auto map = SphericalMap::Create(mc, &problem);
  if (!map) {
    *error = problem;
    return nullptr;
  }
  if (!(config.near > 0) || !(config.far > config.near)) {
    std::ostringstream msg;
    msg << "camera near must be > 0 and far > near (metres), got near " << config.near
        << ", far " << config.far;
    *error = msg.str();
    return nullptr;
  }
  if (config.mesh_slices < 3 || config.mesh_stacks < 2) {
    // MuJoCo 2.2.2 draws nothing of a sphere or a cylinder with one stack.
    std::ostringstream msg;
    msg << "camera tessellation must be >= 3 slices and >= 2 stacks, got " << config.mesh_slices
        << " slices, " << config.mesh_stacks << " stacks";
    *error = msg.str();
    return nullptr;
  }
  if (!m) {
    *error = "no model";
    return nullptr;
  }
  if (robots.empty()) {
    *error = "no camera robots to render";
    return nullptr;
  }

  std::unique_ptr<SphericalRenderer> r(new SphericalRenderer(config, std::move(*map)));

  // Robots: each needs its eye site; its body tree decides which geoms are its own.
  for (size_t k = 0; k < robots.size(); ++k) {
    Robot robot;
    robot.name = robots[k];
    const std::string eye = robots[k] + "_eye";
    robot.eye_site = mj_name2id(m, mjOBJ_SITE, eye.c_str());
    if (robot.eye_site < 0) {
      *error = "robot '" + robots[k] + "' has no eye site '" + eye + "'";
      return nullptr;
    }
    r->robots_.push_back(robot);
  }
  r->geom_hidden_for_ = CameraHiddenFor(m, robots, config.own_visible, mjOBJ_GEOM);
  r->site_hidden_for_ = CameraHiddenFor(m, robots, config.own_visible, mjOBJ_SITE);
  const std::vector<double> ranges = CameraGeomRanges(m, config);
  r->geom_far_.assign(ranges.begin(), ranges.end());

  // Mesa frees and reallocates a large block at the top of the heap on every mjr_render; with
  // glibc's default trim threshold that block goes back to the kernel each time and comes back
  // as fresh zeroed pages: 0.4 ms of page faults a face on llvmpipe, 5x the cost of an empty
  // face. Keeping freed memory in the process removes it.
  if (config.keep_freed_memory) mallopt(M_TRIM_THRESHOLD, 512 << 20);
  if (config.single_thread_raster) setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);

  // EGL, then MuJoCo's render context on a copy of the model whose offscreen buffer is the
  // atlas (and, in fast mode, without multisampling and with coarse built-in meshes).
  // The thread's one context, not a new one per renderer: llvmpipe does not give back the
  // code it compiled for a destroyed context (egl_context.h).
  r->egl_ = EglContext::ForThisThread(&problem);
  if (!r->egl_ || !r->egl_->MakeCurrent(&problem)) {
    *error = "EGL: " + problem;
    return nullptr;
  }
  const int n = static_cast<int>(robots.size());

  // Layered faces need texture arrays (OpenGL 3.0) and no multisampling (fast mode).
  r->gl_ = std::make_unique<LayerGl>();
  if (config.layered && config.fast && r->gl_->Load() &&
      r->gl_->MaxLayers() >= n * static_cast<int>(r->map_.faces().size())) {
    mc.stack_faces = true;
    auto stacked = SphericalMap::Create(mc, &problem);
    if (!stacked) {
      *error = problem;
      return nullptr;
    }
    r->map_ = std::move(*stacked);
    r->layered_ = true;
  }

  // Atlas: robots' tiles in a grid about as wide as tall, rows a multiple of 4 bytes wide; with
  // layered faces one column of tiles (the texture array read back).
  const int tw = r->map_.tile_width(), th = r->map_.tile_height();
  int per_row = std::clamp(static_cast<int>(std::ceil(std::sqrt(double(n) * th / tw))), 1, n);
  per_row = std::max(1, std::min(per_row, kMaxAtlasSide / tw));
  if (r->layered_) per_row = 1;
  const int rows = (n + per_row - 1) / per_row;
  // (A texture array's BGRA rows are whole 4-byte words already.)
  r->atlas_width_ = r->layered_ ? tw : (per_row * tw + 3) / 4 * 4;
  r->atlas_height_ = rows * th;
  if (tw > kMaxAtlasSide || (!r->layered_ && r->atlas_height_ > kMaxAtlasSide)) {
    std::ostringstream msg;
    msg << "the faces of " << n << " robots need a " << per_row * tw << " x " << r->atlas_height_
        << " px buffer, more than " << kMaxAtlasSide << " px a side: lower camera face_size";
    *error = msg.str();
    return nullptr;
  }
  for (int k = 0; k < n; ++k) {
    r->robots_[k].tile_x = (k % per_row) * tw;
    r->robots_[k].tile_y = (k / per_row) * th;
  }

  mjModel* copy = mj_copyModel(nullptr, m);
  if (!copy) {
    *error = "mj_copyModel failed";
    return nullptr;
  }
  // Layered: MuJoCo's own offscreen buffer only needs to exist (faces go to the layers).
  const int faces_per_robot = static_cast<int>(r->map_.faces().size());
  r->slot_width_ = tw;
  r->slot_height_ = th / std::max(1, r->layered_ ? faces_per_robot : 1);
  copy->vis.global.offwidth = r->layered_ ? r->slot_width_ : r->atlas_width_;
  copy->vis.global.offheight = r->layered_ ? r->slot_height_ : r->atlas_height_;
  if (config.fast) {
    copy->vis.quality.offsamples = 0;
    copy->vis.quality.shadowsize = 0;
    copy->vis.quality.numslices = std::min(copy->vis.quality.numslices, config.mesh_slices);
    copy->vis.quality.numstacks = std::min(copy->vis.quality.numstacks, config.mesh_stacks);
    copy->vis.quality.numquads = 1;
    // A plane's display list is a grid of quads spaced geom_size[2] apart (a 7 m floor with a
    // 5 cm grid is 19600 quads: 6 ms a face on llvmpipe). Unlit by spot lights and untextured
    // or texture-generated, a plane looks the same as a few large quads.
    for (int g = 0; g < copy->ngeom; ++g) {
      mjtNum* size = copy->geom_size + 3 * g;
      if (copy->geom_type[g] == mjGEOM_PLANE && size[0] > 0 && size[1] > 0) {
        size[2] = std::max(size[2], std::max(size[0], size[1]));
      }
    }
  }
  mjr_makeContext(copy, &r->con_, mjFONTSCALE_100);
  if (config.batched && config.fast) {
    // The batched renderer's meshes are MuJoCo's at the render context's tessellation.
    r->batch_ = BatchedFaces::Create(copy->vis.quality.numslices, copy->vis.quality.numstacks,
                                     BatchedFaces::PlaneGridsOf(copy), &r->batched_note_);
    if (!r->batch_) r->batched_note_ = "batched faces unavailable: " + r->batched_note_;
  } else if (config.batched) {
    r->batched_note_ = "batched faces need the camera's fast mode";
  }
  mj_deleteModel(copy);
  r->context_made_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r->con_);
  if (r->con_.currentBuffer != mjFB_OFFSCREEN) {
    *error = "MuJoCo's offscreen framebuffer is not available (mjr_setBuffer(mjFB_OFFSCREEN))";
    return nullptr;
  }
  if (!r->layered_ &&
      (r->con_.offWidth < r->atlas_width_ || r->con_.offHeight < r->atlas_height_)) {
    std::ostringstream msg;
    msg << "offscreen buffer is " << r->con_.offWidth << " x " << r->con_.offHeight
        << " px, the faces need " << r->atlas_width_ << " x " << r->atlas_height_;
    *error = msg.str();
    return nullptr;
  }

  // One abstract scene for the whole swarm, sized for every geom and site plus decor.
  const int maxgeom = 2 * (m->ngeom + m->nsite) + 1000;
  mjv_makeScene(m, &r->scn_, maxgeom);
  r->scene_made_ = true;
  r->face_geoms_.resize(maxgeom);
  r->face_index_.resize(maxgeom);
  r->bounds_.resize(maxgeom);
  mjv_defaultFreeCamera(m, &r->cam_);
  if (config.fast) SetFastSceneFlags(&r->scn_);
  r->scn_.stereo = mjSTEREO_NONE;
  r->scn_.enabletransform = 0;

  // Readback: without multisampling the faces are in MuJoCo's offscreen framebuffer itself,
  // read as GL_BGRA, llvmpipe's own layout (0.13 ms for the thesis HSI atlas against 0.29 ms
  // for mjr_readPixels' GL_RGB, which Mesa converts pixel by pixel); with multisampling
  // mjr_readPixels resolves it first.
  r->bind_framebuffer_ = reinterpret_cast<void (*)(unsigned, unsigned)>(
      eglGetProcAddress("glBindFramebuffer"));
  r->atlas_bpp_ = (r->con_.offSamples == 0 && r->bind_framebuffer_) ? 4 : 3;
  if (r->layered_) {
    r->layers_ = n * faces_per_robot;
    if (r->atlas_bpp_ != 4 || !r->MakeLayers(&problem)) {
      *error = "layered faces: " + (problem.empty() ? "no BGRA readback" : problem) +
               " (CameraConfig::layered = false renders into one framebuffer)";
      return nullptr;
    }
  }
  // Layered faces are read back as RGBA, an RGBA8 texture's own layout on llvmpipe (as GL_BGRA
  // the readback converts every pixel: callgrind, 30 % more instructions).
  r->map_.SetAtlasStride(r->atlas_width_, /*rows_bottom_up=*/true,
                         r->atlas_bpp_ == 3  ? TilePixels::kRGB8
                         : r->layered_      ? TilePixels::kRGBA8
                                            : TilePixels::kBGRA8);
  r->atlas_.assign(static_cast<size_t>(r->atlas_width_) * r->atlas_height_ * r->atlas_bpp_, 0);
  r->images_.assign(n, std::vector<uint8_t>(static_cast<size_t>(config.width) * config.height * 3));
  return r;
}

bool SphericalRenderer::MakeLayers(std::string* error) {
  while (glGetError() != GL_NO_ERROR) continue;
  glGenTextures(1, &layer_texture_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, layer_texture_);
  gl_->tex_image_3d(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, slot_width_, slot_height_, layers_, 0,
                    GL_BGRA, GL_UNSIGNED_BYTE, nullptr);
  glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
  gl_->gen_renderbuffers(1, &layer_depth_);
  gl_->bind_renderbuffer(GL_RENDERBUFFER, layer_depth_);
  gl_->renderbuffer_storage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, slot_width_, slot_height_);
  gl_->gen_framebuffers(1, &layer_fbo_);
  gl_->bind_framebuffer(GL_FRAMEBUFFER, layer_fbo_);
  gl_->framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                layer_depth_);
  gl_->framebuffer_texture_layer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, layer_texture_, 0, 0);
  const GLenum status = gl_->check_framebuffer_status(GL_FRAMEBUFFER);
  const GLenum e = glGetError();
  gl_->bind_framebuffer(GL_FRAMEBUFFER, con_.offFBO);
  if (status != GL_FRAMEBUFFER_COMPLETE || e != GL_NO_ERROR) {
    std::ostringstream msg;
    msg << "a " << slot_width_ << " x " << slot_height_ << " x " << layers_
        << " texture array framebuffer is not usable (status 0x" << std::hex << status
        << ", GL error 0x" << e << ")";
    *error = msg.str();
    return false;
  }
  return true;
}

void SphericalRenderer::FreeLayers() {
  if (!gl_ || !layered_) return;
  if (layer_fbo_) gl_->delete_framebuffers(1, &layer_fbo_);
  if (layer_depth_) gl_->delete_renderbuffers(1, &layer_depth_);
  if (layer_texture_) glDeleteTextures(1, &layer_texture_);
  layer_fbo_ = layer_depth_ = layer_texture_ = 0;
}

void SphericalRenderer::AtlasTileOrigin(int i, int* x, int* y) const {
  *x = robots_[i].tile_x;
  *y = robots_[i].tile_y;
}

std::vector<uint8_t> SphericalRenderer::FaceAtlas() const {
  std::vector<uint8_t> out(static_cast<size_t>(atlas_width_) * atlas_height_ * 3);
  for (int y = 0; y < atlas_height_; ++y) {
    const uint8_t* src =
        atlas_.data() + static_cast<size_t>(atlas_height_ - 1 - y) * atlas_width_ * atlas_bpp_;
    uint8_t* dst = out.data() + static_cast<size_t>(y) * atlas_width_ * 3;
    for (int x = 0; x < atlas_width_; ++x, src += atlas_bpp_, dst += 3) {
      const bool bgra = atlas_bpp_ == 4 && !layered_;
      dst[0] = src[bgra ? 2 : 0];
      dst[1] = src[1];
      dst[2] = src[bgra ? 0 : 2];
    }
  }
  return out;
}

void SphericalRenderer::ComputeBounds(const mjModel* m) {
  (void)m;
  for (int i = 0; i < scn_.ngeom; ++i) {
    const mjvGeom& g = scn_.geoms[i];
    Bound& b = bounds_[i];
    std::memcpy(b.c, g.pos, sizeof(b.c));
    b.box = false;
    b.infinite = false;
    b.ground = false;
    b.radius = 0;
    // The scene's sizes are the scale of MuJoCo's unit meshes: the half extents of a box,
    // a cylinder, a sphere or an ellipsoid.
    float half[3] = {g.size[0], g.size[1], g.size[2]};
    switch (g.type) {
      case mjGEOM_PLANE:
        b.infinite = true;
        // Facing up: its normal, the geom's z axis (column 2 of the row-major matrix), is +z.
        b.ground =
            g.mat[2] == 0 && g.mat[5] == 0 && g.mat[8] == 1 && !BatchedFaces::IsTransparent(g);
        b.radius = (g.size[0] > 0 && g.size[1] > 0) ? std::hypot(g.size[0], g.size[1])
                                                     : static_cast<float>(4 * config_.far);
        break;
      case mjGEOM_CAPSULE:
        half[2] += g.size[0];
        [[fallthrough]];
      case mjGEOM_BOX:
      case mjGEOM_CYLINDER:
      case mjGEOM_SPHERE:
      case mjGEOM_ELLIPSOID:
        b.box = true;
        for (int k = 0; k < 3; ++k) {
          // Column k of the row-major rotation: the geom's local axis k in the world.
          b.axis[k][0] = g.mat[k];
          b.axis[k][1] = g.mat[3 + k];
          b.axis[k][2] = g.mat[6 + k];
          b.half[k] = std::abs(half[k]);
        }
        b.radius = std::sqrt(b.half[0] * b.half[0] + b.half[1] * b.half[1] + b.half[2] * b.half[2]);
        break;
      default:
        // Meshes and height fields: the model's bounding sphere; decor: generous.
        b.radius = g.modelrbound > 0 ? g.modelrbound
                                     : std::abs(g.size[0]) + std::abs(g.size[1]) +
                                           2 * std::abs(g.size[2]);
        if (g.type == mjGEOM_HFIELD && !(g.modelrbound > 0)) b.infinite = true;
        break;
    }
    b.hidden_for = -1;
    b.far = static_cast<float>(config_.far);
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < static_cast<int>(geom_hidden_for_.size())) {
      b.hidden_for = geom_hidden_for_[g.objid];
      b.far = geom_far_[g.objid];
    } else if (g.objtype == mjOBJ_SITE && g.objid >= 0 &&
               g.objid < static_cast<int>(site_hidden_for_.size())) {
      b.hidden_for = site_hidden_for_[g.objid];
    }
  }
}

int SphericalRenderer::SelectGeoms(int robot, const float eye[3], const float rot[9],
                                   const FaceWindow& w, bool skip_ground, float* frustum_far,
                                   float* ground_z) {
  *ground_z = std::numeric_limits<float>::quiet_NaN();
  // The face's axes in the world: rot (row-major, columns = eye axes) times the face frame.
  const FaceFrame ff = CubeFaceFrame(w.face);
  float fw[3], rw[3], uw[3];
  for (int i = 0; i < 3; ++i) {
    fw[i] = rot[3 * i] * ff.forward.x() + rot[3 * i + 1] * ff.forward.y() + rot[3 * i + 2] * ff.forward.z();
    rw[i] = rot[3 * i] * ff.right.x() + rot[3 * i + 1] * ff.right.y() + rot[3 * i + 2] * ff.right.z();
    uw[i] = rot[3 * i] * ff.up.x() + rot[3 * i + 1] * ff.up.y() + rot[3 * i + 2] * ff.up.z();
  }
  // Side planes, inward normals in face coordinates (right, up, forward): n . p >= 0 inside.
  const float l = static_cast<float>(w.left), r = static_cast<float>(w.right);
  const float b = static_cast<float>(w.bottom), t = static_cast<float>(w.top);
  const float planes[4][3] = {{1, 0, -l}, {-1, 0, r}, {0, 1, -b}, {0, -1, t}};
  const float near = static_cast<float>(config_.near);

  int count = 0;
  float max_extent = 0;
  for (int i = 0; i < scn_.ngeom; ++i) {
    const Bound& g = bounds_[i];
    if (g.hidden_for == robot) continue;
    const float v[3] = {g.c[0] - eye[0], g.c[1] - eye[1], g.c[2] - eye[2]};
    const float dist = std::sqrt(Dot3(v, v));
    if (config_.cull && !g.infinite) {
      // Beyond `far`: the nearest point of the box (or sphere) is farther.
      float near_dist;
      if (g.box) {
        float d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const float e = std::max(std::abs(Dot3(v, g.axis[k])) - g.half[k], 0.0f);
          d2 += e * e;
        }
        near_dist = std::sqrt(d2);
      } else {
        near_dist = dist - g.radius;
      }
      if (near_dist > g.far) continue;

      // Outside the face's frustum: wholly behind one of its five planes.
      const float p[3] = {Dot3(v, rw), Dot3(v, uw), Dot3(v, fw)};
      float ax[3][3];  // box axes in face coordinates
      if (g.box) {
        for (int k = 0; k < 3; ++k) {
          ax[k][0] = Dot3(g.axis[k], rw);
          ax[k][1] = Dot3(g.axis[k], uw);
          ax[k][2] = Dot3(g.axis[k], fw);
        }
      }
      const auto extent = [&](const float* n) {
        if (!g.box) return g.radius * std::sqrt(Dot3(n, n));
        float e = 0;
        for (int k = 0; k < 3; ++k) e += g.half[k] * std::abs(Dot3(n, ax[k]));
        return e;
      };
      const float forward[3] = {0, 0, 1};
      bool outside = p[2] + extent(forward) < near;
      for (int k = 0; k < 4 && !outside; ++k) {
        outside = Dot3(planes[k], p) + extent(planes[k]) < 0;
      }
      if (outside) continue;
    }
    max_extent = std::max(max_extent, dist + g.radius);
    if (skip_ground && i == ground_index_ && eye[2] > g.c[2]) {
      *ground_z = g.c[2];
      continue;
    }
    face_index_[count] = i;
    if (!batched_frame_) face_geoms_[count] = scn_.geoms[i];  // mjr_render's copy
    ++count;
  }
  *frustum_far = std::max(max_extent, 2 * near);
  return count;
}

mjvGLCamera SphericalRenderer::FaceCamera(const float eye[3], const float rot[9],
                                          const FaceWindow& w, float frustum_far) const {
  // At the eye, looking along the face's axis, frustum = its window.
  const FaceFrame ff = CubeFaceFrame(w.face);
  const float near = static_cast<float>(config_.near);
  mjvGLCamera cam;
  for (int i = 0; i < 3; ++i) {
    cam.pos[i] = eye[i];
    cam.forward[i] = static_cast<float>(rot[3 * i] * ff.forward.x() + rot[3 * i + 1] * ff.forward.y() +
                                        rot[3 * i + 2] * ff.forward.z());
    cam.up[i] = static_cast<float>(rot[3 * i] * ff.up.x() + rot[3 * i + 1] * ff.up.y() +
                                   rot[3 * i + 2] * ff.up.z());
  }
  cam.frustum_center = static_cast<float>(near * 0.5 * (w.left + w.right));
  cam.frustum_bottom = static_cast<float>(near * w.bottom);
  cam.frustum_top = static_cast<float>(near * w.top);
  cam.frustum_near = near;
  cam.frustum_far = frustum_far;
  return cam;
}

void SphericalRenderer::AimHeadlight(const mjvGLCamera& cam) {
  for (int i = 0; i < scn_.nlight; ++i) {
    if (!scn_.lights[i].headlight) continue;
    std::memcpy(scn_.lights[i].pos, cam.pos, sizeof(cam.pos));
    std::memcpy(scn_.lights[i].dir, cam.forward, sizeof(cam.forward));
  }
}

bool SphericalRenderer::CalibrateGround(const mjvGeom& ground, const mjvGLCamera& cam,
                                        const mjrRect& viewport, std::string* error) {
  // The ground alone, seen by a horizontal face (headlight already aimed): the bottom row of
  // the face lies on it.
  mjvGeom* const geoms = scn_.geoms;
  const int ngeom = scn_.ngeom;
  mjvGeom one = ground;
  scn_.geoms = &one;
  scn_.ngeom = 1;
  scn_.camera[0] = cam;
  scn_.camera[1] = cam;
  mjr_render(viewport, &scn_, &con_);
  scn_.geoms = geoms;
  scn_.ngeom = ngeom;
  uint8_t px[4] = {0, 0, 0, 0};
  while (glGetError() != GL_NO_ERROR) continue;
  bind_framebuffer_(GL_READ_FRAMEBUFFER, con_.offFBO);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(viewport.left + viewport.width / 2, viewport.bottom, 1, 1, GL_BGRA,
               GL_UNSIGNED_BYTE, px);
  if (glGetError() != GL_NO_ERROR || px[3] != 255) {
    *error = "the ground plane does not cover the bottom row of a horizontal face (ground "
             "colour calibration)";
    return false;
  }
  std::memcpy(ground_bgra_, px, 4);
  ground_calibrated_ = true;
  return true;
}

bool SphericalRenderer::Render(const mjModel* m, mjData* d, std::string* error) {
  if (!egl_->MakeCurrent(error)) return false;
  timing_ = RenderTiming{};
  const auto t0 = Clock::now();

  // 1. One abstract scene for the whole swarm.
  mjv_updateScene(m, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  const auto t1 = Clock::now();
  timing_.geoms_in_scene = scn_.ngeom;

  // 2. Every face of every robot into its window of the atlas; only the camera and the geom
  //    list change between faces.
  ComputeBounds(m);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) {
    *error = "MuJoCo's offscreen framebuffer is no longer current";
    return false;
  }
  if (layered_) gl_->bind_framebuffer(GL_FRAMEBUFFER, layer_fbo_);
  mjvGeom* const all_geoms = scn_.geoms;
  const int all_ngeom = scn_.ngeom;
  ground_fills_.clear();
  // The ground is left out only where the fill can reproduce it: a BGRA readback (its alpha
  // tells background from geoms), one ground plane, no transparent geom anywhere (it would be
  // blended over the missing ground).
  bool may_skip_ground = config_.ground_as_background && atlas_bpp_ == 4;
  int grounds = 0;
  for (int i = 0; i < all_ngeom && may_skip_ground; ++i) {
    grounds += bounds_[i].ground;
    may_skip_ground = !BatchedFaces::IsTransparent(all_geoms[i]);
  }
  // And it must look uniform: untextured, lit only by directional lights (the headlight),
  // without specular highlights.
  for (int i = 0; i < all_ngeom && may_skip_ground; ++i) {
    if (!bounds_[i].ground) continue;
    ground_index_ = i;
    const mjvGeom& g = all_geoms[i];
    may_skip_ground = g.texid < 0;
    for (int l = 0; l < scn_.nlight && may_skip_ground; ++l) {
      const mjvLight& light = scn_.lights[l];
      const bool shiny = g.specular > 0 && (light.specular[0] > 0 || light.specular[1] > 0 ||
                                            light.specular[2] > 0);
      may_skip_ground = light.directional && !shiny;
    }
  }
  may_skip_ground = may_skip_ground && grounds == 1;
  if (may_skip_ground && !ground_calibrated_) {
    // Once: the ground's colour, drawn alone into MuJoCo's own offscreen buffer by the first
    // horizontal face of the first robot.
    const Robot& robot = robots_[0];
    float eye[3], rot[9];
    for (int i = 0; i < 3; ++i) eye[i] = static_cast<float>(d->site_xpos[3 * robot.eye_site + i]);
    for (int i = 0; i < 9; ++i) rot[i] = static_cast<float>(d->site_xmat[9 * robot.eye_site + i]);
    const FaceWindow* face = nullptr;
    for (const FaceWindow& w : map_.faces()) {
      const FaceFrame ff = CubeFaceFrame(w.face);
      const float forward_z = rot[6] * ff.forward.x() + rot[7] * ff.forward.y() +
                              rot[8] * ff.forward.z();
      if (std::abs(forward_z) < 1e-5f && face == nullptr) face = &w;
    }
    const Bound& g = bounds_[ground_index_];
    if (face != nullptr && eye[2] > g.c[2]) {
      const float v[3] = {g.c[0] - eye[0], g.c[1] - eye[1], g.c[2] - eye[2]};
      const mjvGLCamera cam = FaceCamera(eye, rot, *face, std::sqrt(Dot3(v, v)) + g.radius);
      AimHeadlight(cam);
      if (layered_) gl_->bind_framebuffer(GL_FRAMEBUFFER, con_.offFBO);
      if (!CalibrateGround(all_geoms[ground_index_], cam,
                           mjrRect{0, 0, face->width, face->height}, error)) {
        return false;
      }
      if (layered_) gl_->bind_framebuffer(GL_FRAMEBUFFER, layer_fbo_);
    }
  }
  may_skip_ground = may_skip_ground && ground_calibrated_;
  // The batched renderer draws the frame when it can draw everything in it.
  batched_fallback_.clear();
  bool batched = batch_ != nullptr;
  if (batched) {
    eyes_.resize(3 * robots_.size());
    for (int k = 0; k < num_robots(); ++k) {
      for (int i = 0; i < 3; ++i) {
        eyes_[3 * k + i] = static_cast<float>(d->site_xpos[3 * robots_[k].eye_site + i]);
      }
    }
    batched = batch_->Supported(scn_, con_, eyes_.data(), num_robots(), &batched_fallback_);
  }
  batched_frame_ = batched;
  if (batched) {
    batch_->Begin(scn_, con_);
    batch_layers_.clear();
  }
  for (int k = 0; k < num_robots(); ++k) {
    const Robot& robot = robots_[k];
    float eye[3], rot[9];
    for (int i = 0; i < 3; ++i) eye[i] = static_cast<float>(d->site_xpos[3 * robot.eye_site + i]);
    for (int i = 0; i < 9; ++i) rot[i] = static_cast<float>(d->site_xmat[9 * robot.eye_site + i]);
    for (const FaceWindow& w : map_.faces()) {
      // The geoms this face can see (all of them, less the robot's own body, without culling).
      scn_.geoms = all_geoms;
      scn_.ngeom = all_ngeom;
      // The face's camera: at the eye, looking along the face's axis, frustum = its window.
      const FaceFrame ff = CubeFaceFrame(w.face);
      const float forward_z = rot[6] * ff.forward.x() + rot[7] * ff.forward.y() +
                              rot[8] * ff.forward.z();
      const bool horizontal = std::abs(forward_z) < 1e-5f;
      float frustum_far, ground_z;
      const int count =
          SelectGeoms(k, eye, rot, w, may_skip_ground && horizontal, &frustum_far, &ground_z);
      scn_.geoms = face_geoms_.data();
      scn_.ngeom = config_.draw_geoms ? count : 0;
      timing_.geoms_drawn += count;
      const mjvGLCamera cam = FaceCamera(eye, rot, w, frustum_far);
      scn_.camera[0] = cam;
      scn_.camera[1] = cam;
      AimHeadlight(cam);

      // Window (tile-local, top-down) to OpenGL viewport (atlas, bottom-up), or to the face's
      // own layer, at its bottom left: robot k's face j in layer layers - 1 - (k faces + j), so
      // that the layers read back are the atlas of tiles stacked from the top.
      mjrRect viewport;
      viewport.width = w.width;
      viewport.height = w.height;
      int first_row;  // the viewport's bottom row in atlas_
      if (layered_) {
        const int layer = layers_ - 1 - (k * static_cast<int>(map_.faces().size()) +
                                         static_cast<int>(&w - map_.faces().data()));
        if (batched) {
          batch_layers_.push_back(layer);
        } else {
          gl_->framebuffer_texture_layer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, layer_texture_,
                                         0, layer);
        }
        viewport.left = 0;
        viewport.bottom = 0;
        first_row = layer * slot_height_;
      } else {
        viewport.left = robot.tile_x + w.tile_x;
        viewport.bottom = atlas_height_ - (robot.tile_y + w.tile_y + w.height);
        first_row = viewport.bottom;
      }
      if (!std::isnan(ground_z)) {
        // The ground lies at v = -h / x on the face's image plane (h: the eye's height above
        // it, x: depth along the face's axis) and is drawn up to the far plane, x = far: it
        // covers the rows whose centres lie below v = -h / far.
        const double v_edge = -(eye[2] - ground_z) / frustum_far;
        const double dv = (w.top - w.bottom) / w.height;
        const int rows =
            std::clamp(static_cast<int>(std::ceil((v_edge - w.bottom) / dv - 0.5)), 0, w.height);
        ground_fills_.push_back({first_row, viewport.left, viewport.width, rows});
        ++timing_.faces_ground_filled;
      }
      if (batched) {
        const float towards_light[3] = {-cam.forward[0], -cam.forward[1], -cam.forward[2]};
        batch_->AddFace(face_index_.data(), scn_.ngeom, cam, towards_light, viewport.width,
                        viewport.height, viewport.left, viewport.bottom);
      } else {
        mjr_render(viewport, &scn_, &con_);
      }
      ++timing_.faces;
    }
  }
  scn_.geoms = all_geoms;
  scn_.ngeom = all_ngeom;
  if (batched) {
    // Every face's draws at once: one upload of the frame's vertices and every face's
    // triangles, then per face its target, a clear and one draw.
    const bool drawn = batch_->Draw(
        !layered_,
        [&](int face) {
          if (layered_) {
            gl_->framebuffer_texture_layer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, layer_texture_,
                                           0, batch_layers_[face]);
          }
        },
        error);
    if (!drawn) return false;
    timing_.faces_batched = timing_.faces;
  }
  mjr_finish();
  const auto t2 = Clock::now();

  // 3. One readback for all faces.
  if (layered_) {
    while (glGetError() != GL_NO_ERROR) continue;
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glBindTexture(GL_TEXTURE_2D_ARRAY, layer_texture_);
    glGetTexImage(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA, GL_UNSIGNED_BYTE, atlas_.data());
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    gl_->bind_framebuffer(GL_FRAMEBUFFER, con_.offFBO);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
      *error = "glGetTexImage(GL_RGBA) of the face layers failed: GL error " + std::to_string(e);
      return false;
    }
  } else if (atlas_bpp_ == 4) {
    // Errors left by earlier calls are not the readback's.
    while (glGetError() != GL_NO_ERROR) continue;
    bind_framebuffer_(GL_READ_FRAMEBUFFER, con_.offFBO);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, atlas_width_, atlas_height_, GL_BGRA, GL_UNSIGNED_BYTE, atlas_.data());
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
      *error = "glReadPixels(GL_BGRA) of the face atlas failed: GL error " + std::to_string(e);
      return false;
    }
  } else {
    mjr_readPixels(atlas_.data(), nullptr, mjrRect{0, 0, atlas_width_, atlas_height_}, &con_);
  }
  // The ground that was left out: background pixels (alpha 0) of its rows take its colour.
  uint32_t ground;
  const uint8_t ground_px[4] = {ground_bgra_[layered_ ? 2 : 0], ground_bgra_[1],
                                ground_bgra_[layered_ ? 0 : 2], ground_bgra_[3]};
  std::memcpy(&ground, ground_px, 4);
  for (const GroundFill& f : ground_fills_) {
    for (int row = f.first_row; row < f.first_row + f.rows; ++row) {
      uint8_t* px = atlas_.data() + 4 * (static_cast<size_t>(row) * atlas_width_ + f.left);
      for (int x = 0; x < f.width; ++x, px += 4) {
        if (px[3] == 0) std::memcpy(px, &ground, 4);
      }
    }
  }
  const auto t3 = Clock::now();

  // 4. Resampling, one table lookup per output pixel.
  for (int k = 0; k < num_robots(); ++k) {
    const Robot& robot = robots_[k];
    const uint8_t* origin =
        atlas_.data() +
        atlas_bpp_ *
            (static_cast<size_t>(atlas_height_ - 1 - robot.tile_y) * atlas_width_ + robot.tile_x);
    map_.Remap(origin, images_[k].data());
  }
  const auto t4 = Clock::now();

  timing_.scene_update_ms = MsBetween(t0, t1);
  timing_.render_ms = MsBetween(t1, t2);
  timing_.readback_ms = MsBetween(t2, t3);
  timing_.resample_ms = MsBetween(t3, t4);
  return true;
}

}  // namespace forager
