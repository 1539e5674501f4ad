// The simulated 360-degree spherical camera of every camera robot in a MuJoCo scene (thesis
// 4.1: V-REP's spherical vision sensor): cube faces rendered offscreen through EGL, resampled
// into one equirectangular RGB8 image per robot by forager::SphericalMap.
//
// Per Render() (one control tick):
//   1. one mjv_updateScene for the whole swarm (all categories, one mjvScene);
//   2. per robot and per cube face that the map samples: only the camera changes (the eye
//      site's pose, a 90-degree face cropped to the rows and columns the map samples), and only
//      the geoms inside that face's frustum and within `far` are drawn; the robot's own orb and
//      chassis (everything of its own except `own_visible`) are left out of its own faces;
//   3. all faces of all robots go into one offscreen buffer, read back with one mjr_readPixels;
//   4. one table-lookup resampling per robot.
// Shadows, reflections, skybox, fog, haze and multisampling are off (`fast`); the scene's
// lights are used as they are, except that a headlight follows each face's camera.
//
// Thread-compatible: one thread at a time per instance. The instance owns its own EGL context
// (forager::EglContext), which Render() makes current on the calling thread.
#ifndef FORAGER_SPHERICAL_RENDERER_H_
#define FORAGER_SPHERICAL_RENDERER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "forager/spherical_map.h"

namespace forager {

class BatchedFaces;
class EglContext;

// A sighting range: the cameras draw geoms named like `pattern` (NameMatchesPattern) only
// within `range` m of the eye (nearest point of the geom), whatever `far` says. The scene's
// `forager_camera_sighting` (docs/CONVENTIONS.md).
struct SightingRange {
  std::string pattern;
  double range = 0;
};

// One spherical camera configuration, the same for every robot. The first five fields are
// the scene's `forager_camera` field, `far` is `forager_camera_far` (docs/CONVENTIONS.md).
struct CameraConfig {
  int width = 512;        // output image width, pixels
  int height = 256;       // output image height, pixels
  double hfov_deg = 360;  // horizontal field of view, degrees, (0, 360]
  double vfov_deg = 60;   // vertical field of view, degrees, (0, 180)
  int face_size = 128;    // cube-face width (90 degrees), pixels
  double far = 3.0;       // m: geoms whose nearest point is farther than this are not drawn
  // Shorter ranges for some geoms (the thesis' flat markers and beacon markers, 5.3.1.1); the
  // first matching pattern wins.
  std::vector<SightingRange> sighting;
  double near = 0.01;     // m: near clipping distance from the eye (> 0)
  bool mirror = true;     // true: the robot's right appears on the image's left (V-REP)
  Interpolation interpolation = Interpolation::kNearest;
  // The image's projection and, for the doughnut, its geometry: the SphericalMapConfig fields
  // of the same names (the scene's `forager_camera_doughnut`). hfov/vfov apply only to the
  // equirectangular image.
  Projection projection = Projection::kEquirectangular;
  DoughnutGeometry doughnut;
  // A robot's own geoms (and sites: everything on its body tree) whose names end in one of
  // these suffixes stay visible in its own image; the rest (orb, chassis, wheels, casters) are
  // left out, as the thesis' sensor did not see its own body. The prop and the grippers stay:
  // they frame a held puck at the bottom of the image, ahead.
  std::vector<std::string> own_visible = {"_prop", "_left_gripper", "_right_gripper"};

  // Performance switches, on by default; the benchmark's baseline turns them off.
  bool cull = true;  // per-face frustum and `far` culling
  bool crop = true;  // render only the rows and columns of a face that the map samples
  bool fast = true;  // shadows, reflections, skybox, fog, haze, multisampling off; built-in
                     // meshes at the tessellation below (numquads 1), planes drawn as a few
                     // large quads instead of their grid
  // The ground plane (a plane geom facing up, below the eye) is not drawn in faces that look
  // horizontally: seen from a level eye under the headlight, whose light is then parallel to
  // it, it is one uniform colour, so the pixels it would cover (background below the row
  // where the frustum's far plane cuts it) are filled with that colour after the readback.
  // The image is the same; the faces cost less (llvmpipe's cost follows the pixels drawn).
  bool ground_as_background = true;
  // Each face is drawn into its own layer of a texture array (one framebuffer as large as the
  // face) and the array is read back at once, instead of all faces into viewports of one large
  // framebuffer: mjr_render clears its viewport with the scissor on, which Mesa does by drawing
  // a quad unless the scissor covers the whole framebuffer; a whole-framebuffer clear is a
  // fast tile clear (callgrind: a quarter of the instructions of a 128 x 104 face's clear).
  // Falls back to the single framebuffer when the context lacks texture arrays.
  bool layered = true;
  // Each face's geoms are drawn by the renderer's own shader (plugin/src/batched_faces.h) in
  // one draw of only the triangles that face the eye and reach into the face, instead of one
  // mjr_render call a geom: the same meshes, lighting and projection as MuJoCo's, so the same
  // image (tests: BatchedFacesTest), 1.3 to 1.4x faster face renders on llvmpipe. Fast mode
  // only. A frame with anything it does not draw (a texture, a mesh, a transparent geom, a spot
  // light: BatchedFaces::Supported) is drawn by mjr_render instead; RenderTiming::faces_batched
  // and batched_fallback() say so.
  bool batched = true;
  // false (benchmarks only): every face is rendered with no geom in it, so that a render
  // measures the fixed cost of one pass (clear, camera, lights, flush) without any draw.
  bool draw_geoms = true;
  // Fast mode: the built-in spheres, cylinders and capsules of the camera's renders have at
  // most this many slices (around the axis) and stacks (along it). llvmpipe's cost grows with
  // the vertices drawn: round geoms at MuJoCo's 12 x 6 are most of a face's cost.
  // 8 x 2 (measured: 12 x 6 costs 1.4x the face renders of 8 x 2 on the thesis HSI scene) keeps
  // pucks and tyres round to a pixel at the camera's resolution; spheres (the black camera orbs
  // of other robots) become octahedra, which no colour class of the vision sees.
  int mesh_slices = 8;
  int mesh_stacks = 2;
  // Process-wide: sets glibc's M_TRIM_THRESHOLD to 512 MiB so that freed heap memory stays in
  // the process. Mesa's llvmpipe frees and reallocates a large block per mjr_render; returned
  // to the kernel every time it costs ~0.4 ms of page faults per face (5x an empty face).
  bool keep_freed_memory = true;
  // Process-wide: Mesa's llvmpipe rasterises in the calling thread (LP_NUM_THREADS=0) unless
  // the environment already says otherwise. Measured on the thesis HSI scene: 10 % less wall
  // time and 20 % less CPU per tick than its worker threads, whose hand-offs cost more than
  // they save on these small faces; and no oversubscription when batch runs fill every core.
  // Takes effect only if no llvmpipe context exists yet in the process.
  bool single_thread_raster = true;
};

// The cube-to-sphere map of a camera (its image size, fields of view, face size, mirror,
// interpolation, crop, projection).
SphericalMapConfig MapConfigOf(const CameraConfig& config);

// What a robot's camera sees of the model, the one rule for the rendered camera and the
// geometric sensor (forager/geometric_sensor.h). For every object of `type` (mjOBJ_GEOM or
// mjOBJ_SITE): the index in `robots` (body names) of the robot whose own camera leaves it out,
// or -1. A robot's own objects are those on its body tree and those named "<robot>_..."
// elsewhere, except the ones whose names end in one of `own_visible`.
std::vector<int> CameraHiddenFor(const mjModel* m, const std::vector<std::string>& robots,
                                 const std::vector<std::string>& own_visible, int type);
// For every geom: how far from the eye (nearest point of the geom) a camera draws it, m: the
// first sighting range whose pattern matches its name, at most `far`.
std::vector<double> CameraGeomRanges(const mjModel* m, const CameraConfig& config);

// Wall-clock cost of the last Render(), milliseconds, for the whole swarm.
struct RenderTiming {
  double scene_update_ms = 0;  // mjv_updateScene
  double render_ms = 0;        // culling + every face's mjr_render, up to glFinish
  double readback_ms = 0;      // the one mjr_readPixels
  double resample_ms = 0;      // SphericalMap::Remap for every robot
  int faces = 0;               // faces drawn
  int faces_ground_filled = 0;  // of which the ground was filled in, not drawn
  int faces_batched = 0;       // of which drawn by the batched renderer (CameraConfig::batched)
  int geoms_drawn = 0;         // geoms drawn, summed over faces
  int geoms_in_scene = 0;      // geoms in the mjvScene
  double total_ms() const { return scene_update_ms + render_ms + readback_ms + resample_ms; }
};

class SphericalRenderer {
 public:
  // Prepares cameras for the robots named `robots` (body names; each needs a site
  // `<robot>_eye`). Creates its own EGL context and MuJoCo render context (offscreen buffer
  // sized for all robots' faces). Returns nullptr with a message in *error naming the bad
  // field, the robot without an eye site, or the failed EGL/GL step. `m` is not kept; the
  // same model (or one with the same geoms and sites) must be passed to Render().
  static std::unique_ptr<SphericalRenderer> Create(const mjModel* m,
                                                   const std::vector<std::string>& robots,
                                                   const CameraConfig& config,
                                                   std::string* error);
  ~SphericalRenderer();
  SphericalRenderer(const SphericalRenderer&) = delete;
  SphericalRenderer& operator=(const SphericalRenderer&) = delete;

  // Renders every robot's image from the current state of `d` (positions must be up to date:
  // after mj_step or mj_forward). Returns false with a message if the context cannot be made
  // current. `d` is not changed except for MuJoCo's own scratch use in mjv_updateScene.
  bool Render(const mjModel* m, mjData* d, std::string* error);

  int num_robots() const { return static_cast<int>(robots_.size()); }
  const std::string& robot_name(int i) const { return robots_[i].name; }
  int width() const { return config_.width; }
  int height() const { return config_.height; }

  // Robot i's image from the last Render(): width() * height() * 3 bytes, RGB8, row 0 at the
  // top. Owned by the renderer; valid until the next Render() or destruction.
  const uint8_t* Image(int i) const { return images_[i].data(); }

  // All faces of the last Render() as read back, top row first (RGB8, rows of
  // atlas_width() * 3 bytes): robot i's tile is at AtlasTileOrigin(i), laid out as map().
  std::vector<uint8_t> FaceAtlas() const;
  int atlas_width() const { return atlas_width_; }
  int atlas_height() const { return atlas_height_; }
  void AtlasTileOrigin(int i, int* x, int* y) const;

  const RenderTiming& last_timing() const { return timing_; }
  const SphericalMap& map() const { return map_; }
  const CameraConfig& config() const { return config_; }
  // The EGL platform and OpenGL renderer in use.
  const std::string& context_description() const;
  // Whether faces are drawn into layers of a texture array (CameraConfig::layered).
  bool layered() const { return layered_; }
  // Whether the batched renderer is available (CameraConfig::batched and an OpenGL 3.3
  // context); when it was asked for and is not, batched_note() says why.
  bool batched() const { return batch_ != nullptr; }
  const std::string& batched_note() const { return batched_note_; }
  // Why the last Render() drew with mjr_render although batched() (empty: it did not).
  const std::string& batched_fallback() const { return batched_fallback_; }

 private:
  struct Robot {
    std::string name;
    int eye_site = -1;
    int tile_x = 0;  // tile's top-left in the atlas, pixels from the atlas's top-left
    int tile_y = 0;
  };
  // Bounding volume of one scene geom, world frame, refreshed every Render().
  struct Bound {
    float c[3];        // centre
    float axis[3][3];  // box axes (unit), when box
    float half[3];     // box half sizes, when box
    float radius;      // bounding sphere radius, when not box
    bool box;
    bool infinite;     // planes: never culled
    bool ground;       // a plane facing up (+z): the floor
    int hidden_for;    // robot index whose own faces leave it out, or -1
    float far;         // drawn only within this distance (CameraConfig far or sighting)
  };

  SphericalRenderer(const CameraConfig& config, SphericalMap map);
  void ComputeBounds(const mjModel* m);
  // Fills face_geoms_ with what face `w` of `robot` draws; `skip_ground`: leaves the ground
  // plane out (its extent still sets the far plane) and sets *ground_z to its height, or to NaN
  // when the face has no ground in view.
  int SelectGeoms(int robot, const float eye[3], const float rot[9], const FaceWindow& w,
                  bool skip_ground, float* frustum_far, float* ground_z);
  // The ground's colour as the renderer draws it in a horizontal face (BGRA), found once by
  // drawing the ground alone into MuJoCo's offscreen buffer.
  bool CalibrateGround(const mjvGeom& ground, const mjvGLCamera& cam, const mjrRect& viewport,
                       std::string* error);
  // The camera of face `w` at the eye (rot: the eye's frame, row-major), and the headlight
  // following it.
  mjvGLCamera FaceCamera(const float eye[3], const float rot[9], const FaceWindow& w,
                         float frustum_far) const;
  void AimHeadlight(const mjvGLCamera& cam);
  int ground_index_ = -1;  // the ground's index in the whole scene's geoms, this Render()
  // Per face of the last Render() whose ground was left out: its viewport and the number of
  // rows, from its bottom, that the ground would have covered.
  struct GroundFill {
    int first_row;  // the viewport's bottom row in atlas_ (rows bottom-up in memory)
    int left, width, rows;
  };
  std::vector<GroundFill> ground_fills_;
  bool ground_calibrated_ = false;
  uint8_t ground_bgra_[4] = {0, 0, 0, 0};

  CameraConfig config_;
  SphericalMap map_;
  std::vector<Robot> robots_;
  std::shared_ptr<EglContext> egl_;  // this thread's (EglContext::ForThisThread)
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
  mjvCamera cam_;
  bool scene_made_ = false;
  bool context_made_ = false;
  // Per model geom / site id: robot whose own image leaves it out, or -1.
  std::vector<int> geom_hidden_for_;
  std::vector<int> site_hidden_for_;
  std::vector<float> geom_far_;  // per model geom: its draw distance (far, or its sighting)
  std::vector<Bound> bounds_;
  std::vector<mjvGeom> face_geoms_;  // the geoms of the face being drawn
  std::vector<int> face_index_;      // their indices in the whole scene's geoms
  bool batched_frame_ = false;       // this frame is drawn by batch_ (face_geoms_ unused)
  std::unique_ptr<BatchedFaces> batch_;
  std::string batched_note_, batched_fallback_;
  std::vector<int> batch_layers_;    // per face of the frame: its layer (layered faces)
  std::vector<float> eyes_;          // every robot's eye this frame, xyz
  int atlas_width_ = 0;
  int atlas_height_ = 0;
  std::vector<uint8_t> atlas_;  // as read back: bottom row first, atlas_bpp_ bytes a pixel
  int atlas_bpp_ = 3;           // 4: BGRA straight from the framebuffer (no multisampling)
  void (*bind_framebuffer_)(unsigned target, unsigned framebuffer) = nullptr;
  // Layered faces (CameraConfig::layered): a BGRA texture array of slot-sized layers, robot k's
  // face j in layer layers - 1 - (k * faces + j), so that the array read back is a bottom-up
  // atlas of robots' tiles stacked from the top; one depth buffer and framebuffer.
  bool MakeLayers(std::string* error);
  void FreeLayers();
  bool layered_ = false;
  unsigned layer_texture_ = 0, layer_depth_ = 0, layer_fbo_ = 0;
  int slot_width_ = 0, slot_height_ = 0, layers_ = 0;
  struct LayerGl;
  std::unique_ptr<LayerGl> gl_;
  std::vector<std::vector<uint8_t>> images_;
  RenderTiming timing_;
};

}  // namespace forager

#endif  // FORAGER_SPHERICAL_RENDERER_H_
