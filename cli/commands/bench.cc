// forager bench [SCENE] [--mode camera] [--robots N] [--seconds S]
//
// Measures, in one run, what the simulation costs per control tick. Modes are entries of
// Modes() below; each takes the prepared scene and prints its own table:
//
//   markers how far the scene's nest, source and beacon markers are detected by the first
//           camera robot's camera and vision: the share of poses at 0.25 to 3 m
//           (forager/marker_sweep.h).
//   camera  the spherical cameras of every camera robot: ms per tick for the whole swarm split
//           into scene update, face renders, readback and resampling; the same for a baseline
//           of bare mjr_render calls of the same faces (no culling, full faces, MuJoCo's default
//           render settings and quality), the ratio, and the real-time factors at the scene's
//           control rate.
//
//   loop    the whole closed loop (World with the scripted operator): physics, scene update,
//           renders, readback, resampling, vision, behaviour, world rules and logging per tick,
//           the ratio of everything-but-rendering to rendering, and the real-time factor.
//
// --robots N (camera mode only; the other modes run the scene's own robots) renders N camera
// robots: fewer than the scene has uses the first N; more writes
// copies of the scene's first camera robot into a temporary copy of the scene, on a grid of
// free floor cells, so that cost growth with the swarm can be measured (e.g. 6, 20, 60).
#include <mujoco/mujoco.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include "command.h"
#include "files.h"
#include "options.h"
#include "forager/install_paths.h"
#include "forager/marker_sweep.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/params.h"
#include "forager/perception_agreement.h"
#include "forager/scene_config.h"
#include "forager/spherical_renderer.h"
#include "forager/vision.h"
#include "forager/world.h"

namespace forager::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr double kPiOver4 = kPi / 4;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// CPU time of the whole process (every thread, llvmpipe's included), milliseconds. On a
// shared machine it is steadier than wall time: it leaves out waiting for a core.
double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct BenchArgs {
  std::string scene = "models/thesis_hsi.xml";
  std::string mode = "camera";
  int robots = 0;  // 0: the scene's own
  // --robots: one count, or several (camera mode): each benched in turn, then a table of how
  // the cost grows with the swarm.
  std::vector<int> robot_counts;
  double seconds = 3;
  double warmup = 1;  // loop mode: simulated seconds run before measuring
  int face_size = 0;
  std::vector<int> tessellation;  // slices, stacks: overrides the scene's
  bool no_baseline = false;
  std::vector<std::string> without;  // optimisations to turn off, for comparisons
  // --deposited (loop mode): pucks lying in a pile at the nest before measuring; several, e.g.
  // 0,10,30: each in turn, then a table of physics per tick against the pile.
  std::vector<int> deposited;
  // --perception (loop mode): "geometric" measures the loop with geometric perception and,
  // unless --no-baseline, the rendered loop on the same scene in the same run.
  std::string perception;
  // --every (agreement mode): simulated seconds between the states compared; --windows: how
  // many equal spans of the run the figures are also given for.
  double every = 5;
  int windows = 4;
  std::string approach;  // loop and agreement modes: "si" or "hsi" ("": the scene's)
  int misses = 0;        // agreement mode: unmatched detections to list per span
  std::vector<std::string> set;  // --set KEY=VALUE: the scene's <custom> fields, as `run`'s
};

// A scene ready to bench: the model (possibly with extra robots), its settings, the names of
// the camera robots to use.
struct BenchScene {
  ModelPtr m;
  SceneConfig config;
  std::vector<std::string> robots;
  int steps_per_tick = 1;
  std::string description;
  std::string xml;  // the MJCF text m was compiled from when robots were added ("": the file)
};

// The text of <body name="NAME" ...> ... </body>, nested bodies included, or "".
std::string BodyBlock(const std::string& xml, const std::string& name, size_t* begin) {
  const size_t start = xml.find("<body name=\"" + name + "\"");
  if (start == std::string::npos) return "";
  int depth = 0;
  size_t pos = start;
  while (pos < xml.size()) {
    const size_t open = xml.find("<body", pos), close = xml.find("</body>", pos);
    if (close == std::string::npos) return "";
    if (open != std::string::npos && open < close) {
      // A self-closing <body .../> does not nest.
      const size_t end = xml.find('>', open);
      if (end != std::string::npos && xml[end - 1] != '/') ++depth;
      pos = end + 1;
    } else {
      if (--depth == 0) {
        *begin = start;
        return xml.substr(start, close + 7 - start);
      }
      pos = close + 7;
    }
  }
  return "";
}

// Writes `extra` copies of camera robot `proto` into the scene text; returns the new names.
std::string AddRobots(const std::string& xml, const mjModel* m, const mjData* d,
                      const SceneConfig& c, int extra, std::vector<std::string>* names) {
  const std::string proto = c.robots[0].name;
  size_t begin = 0;
  const std::string block = BodyBlock(xml, proto, &begin);
  if (block.empty()) throw BadInput("cannot find <body name=\"" + proto + "\"> in the scene text");
  const std::string prefix = proto.substr(0, proto.find_last_not_of("0123456789") + 1);

  // Free floor: inside the walls (bar_* / wall_* geoms), away from bodies and markers.
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (int g = 0; g < m->ngeom; ++g) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    if (!n || (std::strncmp(n, "bar_", 4) != 0 && std::strncmp(n, "wall_", 5) != 0)) continue;
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], d->geom_xpos[3 * g + k]);
      hi[k] = std::max(hi[k], d->geom_xpos[3 * g + k]);
    }
  }
  if (lo[0] > hi[0]) lo[0] = lo[1] = -2, hi[0] = hi[1] = 2;
  std::vector<std::array<double, 2>> taken;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] == 0) taken.push_back({d->xpos[3 * b], d->xpos[3 * b + 1]});
  }
  for (int g : {c.nest_geom, c.source_geom}) {
    if (g >= 0) taken.push_back({d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1]});
  }
  const double spacing = 0.3, margin = 0.2;
  std::vector<std::array<double, 2>> cells;
  for (double x = lo[0] + margin; x <= hi[0] - margin; x += spacing) {
    for (double y = lo[1] + margin; y <= hi[1] - margin; y += spacing) {
      bool free = true;
      for (const auto& t : taken) free = free && std::hypot(x - t[0], y - t[1]) > 0.25;
      if (free) cells.push_back({x, y});
    }
  }
  if (static_cast<int>(cells.size()) < extra) {
    throw BadInput("--robots: room for only " + std::to_string(cells.size()) + " more robots");
  }
  // Spread them: a fixed shuffle (LCG), so every run places them alike.
  uint64_t s = 12345;
  for (size_t i = cells.size() - 1; i > 0; --i) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(cells[i], cells[(s >> 33) % (i + 1)]);
  }

  std::string added;
  const int first = static_cast<int>(c.robots.size());
  for (int k = 0; k < extra; ++k) {
    const std::string name = prefix + std::to_string(first + k);
    std::string copy =
        std::regex_replace(block, std::regex("\"" + proto + "\""), "\"" + name + "\"");
    copy = std::regex_replace(copy, std::regex("\"" + proto + "_"), "\"" + name + "_");
    // New position in the opening tag, heading as the prototype's (the planar joints' slide axes
    // are written in the body's frame); the x and y slides' refs follow, so that qpos stays the
    // world position.
    const size_t tag_end = copy.find('>');
    std::string tag = copy.substr(0, tag_end);
    std::ostringstream pos;
    pos << "pos=\"" << cells[k][0] << " " << cells[k][1] << " 0\"";
    tag = std::regex_replace(tag, std::regex("pos=\"[^\"]*\""), pos.str());
    std::string rest = copy.substr(tag_end);
    for (int axis = 0; axis < 2; ++axis) {
      const std::string joint = "name=\"" + name + (axis == 0 ? "_x" : "_y") + "\"";
      const size_t at = rest.find(joint);
      if (at == std::string::npos) throw BadInput("no joint " + joint + " in the robot's copy");
      const size_t ref = rest.find("ref=\"", at);
      const size_t ref_end = rest.find('"', ref + 5);
      if (ref == std::string::npos || ref_end == std::string::npos) {
        throw BadInput("joint " + joint + " has no ref in the scene text");
      }
      std::ostringstream value;
      value << cells[k][axis];
      rest.replace(ref + 5, ref_end - ref - 5, value.str());
    }
    added += tag + rest + "\n";
    names->push_back(name);
  }
  std::string out = xml;
  const size_t wb = out.rfind("</worldbody>");
  if (wb == std::string::npos) throw BadInput("no </worldbody> in the scene text");
  out.insert(wb, added);
  return out;
}

BenchScene Prepare(const BenchArgs& a) {
  BenchScene b;
  std::string error;
  b.m = LoadModel(a.scene, &error);
  if (!b.m) throw BadInput(error);
  if (!ReadSceneConfig(b.m.get(), a.scene, &b.config, &error, ParseSceneSet("--set", a.set))) {
    throw BadInput(error);
  }
  if (b.config.robots.empty()) throw BadInput(a.scene + ": no camera robot in the scene");
  const int have = static_cast<int>(b.config.robots.size());
  const int want = a.robots > 0 ? a.robots : have;
  for (int i = 0; i < std::min(want, have); ++i) b.robots.push_back(b.config.robots[i].name);
  if (want > have) {
    std::string xml;
    if (!ReadWholeFile(a.scene, &xml)) throw BadInput(a.scene + ": cannot read");
    DataPtr d(mj_makeData(b.m.get()));
    mj_forward(b.m.get(), d.get());
    const std::string big = AddRobots(xml, b.m.get(), d.get(), b.config, want - have, &b.robots);
    const size_t slash = a.scene.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : a.scene.substr(0, slash);
    b.m = LoadModelFromString(big, a.scene + " (+" + std::to_string(want - have) + " robots)",
                              &error, dir);
    if (!b.m) throw BadInput(error);
    b.xml = big;
  }
  const double tick = 1.0 / b.config.control_hz;
  b.steps_per_tick = std::max(1, static_cast<int>(std::lround(tick / b.m->opt.timestep)));
  std::ostringstream desc;
  desc << a.scene << ": " << b.robots.size() << " camera robots"
       << (want > have ? " (" + std::to_string(want - have) + " added)" : "") << ", " << b.m->ngeom
       << " geoms, " << b.config.control_hz << " Hz control, " << b.steps_per_tick
       << " physics steps a tick";
  b.description = desc.str();
  return b;
}

// Mean of per-tick timings, after the warm-up ticks.
struct Totals {
  RenderTiming sum;
  double physics_ms = 0;
  double cpu_ms = 0;  // process CPU time in Render(), all threads
  int ticks = 0;
  void Add(const RenderTiming& t, double physics, double cpu) {
    cpu_ms += cpu;
    sum.scene_update_ms += t.scene_update_ms;
    sum.render_ms += t.render_ms;
    sum.readback_ms += t.readback_ms;
    sum.resample_ms += t.resample_ms;
    sum.faces += t.faces;
    sum.geoms_drawn += t.geoms_drawn;
    sum.geoms_in_scene += t.geoms_in_scene;
    physics_ms += physics;
    ++ticks;
  }
  RenderTiming Mean() const {
    RenderTiming t = sum;
    const double n = std::max(1, ticks);
    t.scene_update_ms /= n, t.render_ms /= n, t.readback_ms /= n, t.resample_ms /= n;
    t.faces = static_cast<int>(std::lround(sum.faces / n));
    t.geoms_drawn = static_cast<int>(std::lround(sum.geoms_drawn / n));
    t.geoms_in_scene = static_cast<int>(std::lround(sum.geoms_in_scene / n));
    return t;
  }
};

// Steps physics (motors idle) and renders, `ticks` times plus warm-up; returns the means.
Totals RunCamera(BenchScene& b, SphericalRenderer& r, const mjModel* render_model, int ticks) {
  constexpr int kWarmup = 3;
  DataPtr d(mj_makeData(b.m.get()));
  mj_forward(b.m.get(), d.get());
  Totals totals;
  std::string error;
  for (int t = 0; t < ticks + kWarmup; ++t) {
    const auto t0 = Clock::now();
    for (int s = 0; s < b.steps_per_tick; ++s) {
      mju_zero(d->ctrl, b.m->nu);
      mj_step(b.m.get(), d.get());
    }
    const double physics = MsSince(t0);
    const double cpu0 = CpuMs();
    if (!r.Render(render_model, d.get(), &error)) throw std::runtime_error(error);
    const double cpu = CpuMs() - cpu0;
    if (t >= kWarmup) totals.Add(r.last_timing(), physics, cpu);
  }
  return totals;
}

void PrintRow(const char* label, const Totals& totals, int robots) {
  const RenderTiming t = totals.Mean();
  std::printf("  %-10s %8.3f %8.3f %9.3f %9.3f %9.3f %10.3f %8.3f %7d %8.1f\n", label,
              t.scene_update_ms, t.render_ms, t.readback_ms, t.resample_ms, t.total_ms(),
              t.total_ms() / robots, totals.cpu_ms / std::max(1, totals.ticks), t.faces,
              t.faces ? double(t.geoms_drawn) / t.faces : 0.0);
}

CameraConfig CameraFromScene(const SceneConfig& sc, int face_size) {
  CameraConfig cam = SceneCameraConfig(sc);
  if (face_size > 0) cam.face_size = face_size;
  return cam;
}

// What one camera bench measured, for the scaling table.
struct CameraSummary {
  int robots = 0;
  RenderTiming mean;
};

int BenchCameraInto(const BenchArgs& a, BenchScene& b, CameraSummary* summary);

int BenchCamera(const BenchArgs& a, BenchScene& b) { return BenchCameraInto(a, b, nullptr); }

int BenchCameraInto(const BenchArgs& a, BenchScene& b, CameraSummary* summary) {
  const int ticks = std::max(1, static_cast<int>(std::lround(a.seconds * b.config.control_hz)));
  CameraConfig cam = CameraFromScene(b.config, a.face_size);
  if (!a.tessellation.empty()) {
    if (a.tessellation.size() != 2) throw BadInput("--tessellation: expected SLICES,STACKS");
    cam.mesh_slices = a.tessellation[0];
    cam.mesh_stacks = a.tessellation[1];
  }
  for (const std::string& w : a.without) {
    if (w == "cull") {
      cam.cull = false;
    } else if (w == "crop") {
      cam.crop = false;
    } else if (w == "fast") {
      cam.fast = false;
    } else if (w == "keep_freed_memory") {
      cam.keep_freed_memory = false;
    } else if (w == "single_thread_raster") {
      cam.single_thread_raster = false;
    } else if (w == "ground_as_background") {
      cam.ground_as_background = false;
    } else if (w == "layered") {
      cam.layered = false;
    } else if (w == "batched") {
      cam.batched = false;
    } else {
      throw BadInput("--without: unknown optimisation '" + w +
                     "' (known: cull, crop, fast, keep_freed_memory, single_thread_raster, "
                     "ground_as_background, layered, batched)");
    }
  }
  std::string error;
  auto fast = SphericalRenderer::Create(b.m.get(), b.robots, cam, &error);
  if (!fast) throw BadInput(a.scene + ": camera: " + error);
  std::printf("%s\n", b.description.c_str());
  std::printf("EGL: %s\n", fast->context_description().c_str());
  std::printf("camera: %d x %d px, %.0f x %.0f deg, faces %d px:", cam.width, cam.height,
              cam.hfov_deg, cam.vfov_deg, cam.face_size);
  for (const FaceWindow& w : fast->map().faces()) {
    std::printf(" %s %dx%d", CubeFaceName(w.face), w.width, w.height);
  }
  std::printf("; %s %d x %d px; far %.2f m; round geoms %d slices x %d stacks\n",
              fast->layered() ? "faces in texture-array layers, read back as" : "atlas",
              fast->atlas_width(), fast->atlas_height(), cam.far, cam.mesh_slices, cam.mesh_stacks);
  std::printf(
      "%d ticks (%.1f s simulated) after 3 warm-up ticks; ms per tick, whole swarm, wall\n"
      "time except cpu (process CPU time in the renderer, all threads)\n\n",
      ticks, ticks / b.config.control_hz);

  const Totals ft = RunCamera(b, *fast, b.m.get(), ticks);
  const RenderTiming f = ft.Mean();
  fast.reset();
  // The same faces with nothing drawn in them: the fixed cost of a render pass, against which
  // fewer passes (fewer or larger faces) or fewer draws (fewer geoms) can be weighed.
  CameraConfig empty_cam = cam;
  empty_cam.draw_geoms = false;
  auto empty = SphericalRenderer::Create(b.m.get(), b.robots, empty_cam, &error);
  if (!empty) throw BadInput(a.scene + ": camera without geoms: " + error);
  const RenderTiming e = RunCamera(b, *empty, b.m.get(), ticks).Mean();
  empty.reset();
  if (summary) {
    summary->robots = static_cast<int>(b.robots.size());
    summary->mean = f;
  }

  Totals bt;
  RenderTiming base;
  if (!a.no_baseline) {
    // Baseline: bare mjr_render of the same faces, whole, no culling, MuJoCo's default render
    // flags and quality (multisampling, shadow map, fine built-in meshes).
    CameraConfig plain = cam;
    plain.keep_freed_memory = false;  // (these two: without effect once set for the process)
    plain.single_thread_raster = false;
    plain.cull = false;
    plain.crop = false;
    plain.fast = false;
    plain.ground_as_background = false;
    plain.layered = false;
    ModelPtr dm(mj_copyModel(nullptr, b.m.get()));
    mjVisual defaults;
    mj_defaultVisual(&defaults);
    dm->vis.quality = defaults.quality;
    auto slow = SphericalRenderer::Create(dm.get(), b.robots, plain, &error);
    if (!slow) throw BadInput(a.scene + ": baseline camera: " + error);
    bt = RunCamera(b, *slow, dm.get(), ticks);
    base = bt.Mean();
  }

  const int n = static_cast<int>(b.robots.size());
  std::printf("  %-10s %8s %8s %9s %9s %9s %10s %8s %7s %8s\n", "", "scene", "faces", "readback",
              "resample", "total", "per robot", "cpu", "faces", "geoms/f");
  PrintRow("optimised", ft, n);
  if (!a.no_baseline) PrintRow("baseline", bt, n);
  std::printf("\n");
  const double tick_ms = 1000.0 / b.config.control_hz;
  const double physics = ft.physics_ms / std::max(1, ft.ticks);
  std::printf("geoms in the scene: %d; physics %.3f ms per tick\n", f.geoms_in_scene, physics);
  std::printf("optimised: readback + resampling = %.1f %% of the face renders\n",
              100 * (f.readback_ms + f.resample_ms) / std::max(1e-9, f.render_ms));
  const int faces = std::max(1, f.faces);
  std::printf(
      "face renders: %.4f ms a face, of which %.4f ms (%.0f %%) a pass with nothing drawn, "
      "%.2f us a geom drawn beyond it\n",
      f.render_ms / faces, e.render_ms / faces, 100 * e.render_ms / std::max(1e-9, f.render_ms),
      1000 * (f.render_ms - e.render_ms) / std::max(1, f.geoms_drawn));
  std::printf("real-time factor at %.0f Hz: cameras alone %.1fx, cameras + physics %.1fx\n",
              b.config.control_hz, tick_ms / f.total_ms(), tick_ms / (f.total_ms() + physics));
  if (!a.no_baseline) {
    std::printf("baseline:  cameras alone %.1fx, cameras + physics %.1fx\n",
                tick_ms / base.total_ms(), tick_ms / (base.total_ms() + physics));
    std::printf("speed-up over the baseline: %.1fx (cameras), %.1fx (face renders alone)\n",
                base.total_ms() / f.total_ms(), base.render_ms / f.render_ms);
  }
  return kExitOk;
}

// How far the robots see the markers, end to end (forager/marker_sweep.h): each marker at
// each distance in 48 poses round the first camera robot (a marker on a wall: those of them in
// front of it), through the renderer and the vision; a table of the share of poses in which
// it is detected.
int BenchMarkers(const BenchArgs& a, BenchScene& b) {
  MarkerSweepOptions o;
  o.face_size = a.face_size;
  std::vector<MarkerSighting> sightings;
  std::string error;
  if (!SweepMarkers(b.m.get(), b.config, o, &sightings, &error)) {
    throw BadInput(a.scene + ": " + error);
  }
  std::printf(
      "%s: markers detected by %s's camera and vision (share of the poses tried: %zu "
      "directions x %zu marker turns x %zu distance offsets; a marker on a wall stays, the robot "
      "stands off its normal by the turns, poses beyond the fences left out) at each distance "
      "from its eye\n",
      a.scene.c_str(), b.config.robots[0].name.c_str(), o.bearings_deg.size(),
      o.marker_turns_deg.size(), o.distance_offsets.size());
  std::printf("  %-10s %-8s", "marker", "colour");
  for (double dist : o.distances) std::printf(" %5.2fm", dist);
  std::printf("\n");
  for (const MarkerSighting& s : sightings) {
    std::printf("  %-10s %-8s", s.marker.c_str(), s.colour.c_str());
    for (size_t k = 0; k < s.distances.size(); ++k) {
      if (s.poses[k] == 0) {
        std::printf(" %6s", "-");
      } else {
        std::printf(" %5.0f%%", 100.0 * s.seen[k] / s.poses[k]);
      }
    }
    std::printf("%s\n", s.hung ? "  (on a wall)" : "");
  }
  return kExitOk;
}

// The whole closed loop: World (physics, cameras, controllers through the C ABI, world rules,
// event log) on the scene with its scripted operator, for --seconds of simulated time.
// Puts `count` pucks (parked ones first) at rest in a hexagonal pile round the nest marker,
// each touching its neighbours (0.5 mm overlap, so every contact is live from the first step),
// as the deposited pucks of a long run lie pushed together there: the densest case for
// contacts.
void PileAtTheNest(World* world, const mjModel* m, int count) {
  const WorldView v = world->View();
  std::vector<int> order;
  for (const char* state : {"parked", "supply"}) {
    for (size_t p = 0; p < v.puck_states.size(); ++p) {
      if (std::strcmp(v.puck_states[p], state) == 0) order.push_back(static_cast<int>(p));
    }
  }
  if (static_cast<int>(order.size()) < count) {
    throw BadInput("--deposited: the scene has only " + std::to_string(order.size()) +
                   " pucks to put in the nest");
  }
  const double radius = count > 0 ? m->geom_size[3 * world->config().pucks[order[0]].geom] : 0;
  const double pitch = 2 * radius - 0.0005;
  std::vector<std::array<double, 2>> spots;
  for (int ring = 0; static_cast<int>(spots.size()) < count; ++ring) {
    if (ring == 0) {
      spots.push_back({0, 0});
      continue;
    }
    for (int side = 0; side < 6; ++side) {
      for (int k = 0; k < ring; ++k) {
        const double a0 = kPi / 3 * side, a1 = kPi / 3 * (side + 1);
        const double t = static_cast<double>(k) / ring;
        spots.push_back({ring * pitch * ((1 - t) * std::cos(a0) + t * std::cos(a1)),
                         ring * pitch * ((1 - t) * std::sin(a0) + t * std::sin(a1))});
      }
    }
  }
  for (int k = 0; k < count; ++k) {
    world->PlacePuck(order[k], v.nest_x + spots[k][0], v.nest_y + spots[k][1]);
  }
}

struct LoopResult {
  TickTiming timing;
  double wall_ms = 0, cpu_ms = 0, vision_ms = 0;
  int deposited = 0;
  int awake_pucks = 0, pucks = 0, dofs = 0;  // at the end of the measurement
};

// The bench's run of the scene: a copy of its model (the world changes the model it runs:
// parked pucks lose their contacts; every measurement starts from the scene as it was), seed
// 1, no event log, the scripted operator when there are beacons.
struct BenchWorld {
  ModelPtr m;
  DataPtr d;
  std::unique_ptr<World> world;
};
BenchWorld MakeBenchWorld(const BenchArgs& a, const BenchScene& b, const std::string& perception,
                          bool batched = true, bool dormant = true) {
  BenchWorld w;
  std::string error;
  w.m.reset(mj_copyModel(nullptr, b.m.get()));
  w.d.reset(mj_makeData(w.m.get()));
  WorldOptions o;
  o.scene_path = a.scene;
  o.scene_set = ParseSceneSet("--set", a.set);
  o.seed = 1;
  o.events_path = "/dev/null";
  o.perception = perception;
  o.approach = a.approach;
  o.batched_faces = batched;
  o.scene_xml = b.xml;
  o.dormant_pucks = dormant;
  w.world = World::Create(w.m.get(), w.d.get(), o, &error);
  if (!w.world) throw BadInput(error);
  w.world->SetOperator(
      MakeOperator(w.world->config().beacons.empty() ? "none" : "scripted", *w.world, &error));
  return w;
}

LoopResult MeasureLoop(const BenchArgs& a, BenchScene& b, int deposited,
                       const std::string& perception, bool batched = true, bool dormant = true) {
  std::string error;
  BenchWorld bw = MakeBenchWorld(a, b, perception, batched, dormant);
  World* world = bw.world.get();
  mjModel* m = bw.m.get();
  if (deposited >= world->target()) {
    throw BadInput("--deposited " + std::to_string(deposited) + ": the run ends at " +
                   std::to_string(world->target()) +
                   " deposits, after which the controllers stand still; use at most " +
                   std::to_string(world->target() - 1));
  }
  PileAtTheNest(world, m, deposited);
  // Warm up (--warmup simulated seconds), then measure.
  while (world->time() < a.warmup) {
    if (!world->Step(&error)) throw std::runtime_error(error);
  }
  world->ResetTiming();
  const double t0 = world->time();
  const auto wall0 = Clock::now();
  const double cpu0 = CpuMs();
  while (world->time() < t0 + a.seconds) {
    if (!world->Step(&error)) throw std::runtime_error(error);
  }
  LoopResult r;
  r.wall_ms = MsSince(wall0);
  r.cpu_ms = CpuMs() - cpu0;
  r.timing = world->timing();
  r.deposited = world->deposited();
  r.awake_pucks = world->awake_pucks();
  r.pucks = static_cast<int>(world->config().pucks.size());
  r.dofs = m->nv;

  // Vision alone, in-process on the robots' last images, to split the controllers' time.
  ControllerParams params;
  std::string text;
  ReadWholeFile(world->config().params_path, &text);
  if (world->perception() == "rendered" && ParseControllerParams(text, &params, &error)) {
    Vision vision(params.vision);
    const auto v0 = Clock::now();
    const int reps = 20;
    for (int k = 0; k < reps; ++k) {
      for (size_t i = 0; i < world->config().robots.size(); ++i) {
        Percept p;
        vision.Perceive(world->Image(static_cast<int>(i)), &p, &error);
      }
    }
    r.vision_ms = MsSince(v0) / reps;
  }
  return r;
}

// Physics' share of a tick: of the sum of the tick's parts, as the loop's table splits it.
double PhysicsShare(const TickTiming& t) {
  const double parts = t.physics_ms + t.sense_ms + t.controller_ms + t.rules_ms + t.logging_ms +
                       t.scene_update_ms + t.render_ms + t.readback_ms + t.resample_ms + t.pixy_ms;
  return t.physics_ms / std::max(parts, 1e-9);
}

void PrintLoop(const BenchScene& b, const BenchArgs& a, int pile, const std::string& perception,
               const LoopResult& r) {
  const TickTiming& t = r.timing;
  const double n = std::max(1, t.ticks);
  const double render =
      (t.scene_update_ms + t.render_ms + t.readback_ms + t.resample_ms + t.pixy_ms) / n;
  const double controllers = t.controller_ms / n;
  const double rest =
      t.physics_ms / n + t.sense_ms / n + controllers + (t.rules_ms + t.logging_ms) / n;
  std::printf(
      "full loop (%s perception), %zu camera robots, %zu beacons, %d pucks in a pile at the "
      "nest (%d counted deposited), %.0f s simulated at %.0f Hz (%.0f physics steps per tick)\n",
      perception.c_str(), b.config.robots.size(), b.config.beacons.size(), pile, r.deposited,
      a.seconds, b.config.control_hz, t.physics_steps / n);
  if (perception == "geometric") {
    std::printf(
        "  ms per tick: physics %.2f | geometric sensing %.2f | controllers %.2f | rules %.3f | "
        "logging %.3f\n",
        t.physics_ms / n, t.sense_ms / n, controllers, t.rules_ms / n, t.logging_ms / n);
  } else {
    std::printf(
        "  ms per tick: physics %.2f | scene update %.3f | renders %.2f | readback %.2f | "
        "resample %.2f | vision %.2f | behaviour %.2f | rules %.3f | logging %.3f",
        t.physics_ms / n, t.scene_update_ms / n, t.render_ms / n, t.readback_ms / n,
        t.resample_ms / n, r.vision_ms, std::max(0.0, controllers - r.vision_ms), t.rules_ms / n,
        t.logging_ms / n);
    // The Pixy cameras' views and blocks (forager_pixy), counted with the rendering.
    if (t.pixy_ms > 0) std::printf(" | pixy %.2f", t.pixy_ms / n);
    std::printf("\n");
  }
  const double total = rest + render;
  std::printf("  physics: %.1f %% of the tick", 100 * PhysicsShare(t));
  if (perception == "rendered") {
    std::printf("; everything but rendering / rendering: %.2f (%.0f %% of the tick is not "
                "rendering)",
                rest / std::max(render, 1e-9), 100 * rest / std::max(total, 1e-9));
  }
  std::printf("\n  real-time factor %.1fx wall, %.1fx CPU (%.2f ms wall, %.2f ms CPU per tick, "
              "%.3f ms wall per robot)\n",
              a.seconds * 1e3 / r.wall_ms, a.seconds * 1e3 / r.cpu_ms, r.wall_ms / n, r.cpu_ms / n,
              r.wall_ms / n / std::max<size_t>(1, b.config.robots.size()));
  std::printf("  pucks with joints at the end: %d of %d (%d dofs stepped)\n", r.awake_pucks,
              r.pucks, r.dofs);
}

// The same loop with every puck's joints (WorldOptions::dormant_pucks off), after `r`, as the
// baseline of the dormant pucks' saving in the same run.
void CompareDormant(const BenchArgs& a, BenchScene& b, int pile, const std::string& perception,
                    const LoopResult& r) {
  if (a.no_baseline || r.awake_pucks == r.pucks) return;
  const LoopResult full = MeasureLoop(a, b, pile, perception, true, /*dormant=*/false);
  const double rn = std::max(1, r.timing.ticks), fn = std::max(1, full.timing.ticks);
  std::printf(
      "  dormant pucks against every puck's joints (%d dofs), same run: physics %.3f ms "
      "against %.3f ms a tick (%.2fx faster), %.1f %% of the tick against %.1f %%, the "
      "loop %.2fx\n",
      full.dofs, r.timing.physics_ms / rn, full.timing.physics_ms / fn,
      (full.timing.physics_ms / fn) / std::max(1e-9, r.timing.physics_ms / rn),
      100 * PhysicsShare(r.timing), 100 * PhysicsShare(full.timing),
      (full.wall_ms / fn) / std::max(1e-9, r.wall_ms / rn));
}

int BenchLoop(const BenchArgs& a, BenchScene& b) {
  const std::vector<int> piles = a.deposited.empty() ? std::vector<int>{0} : a.deposited;
  const std::string perception = a.perception.empty() ? b.config.perception : a.perception;
  std::vector<LoopResult> results;
  for (int pile : piles) {
    if (pile < 0) throw BadInput("--deposited: counts must be >= 0");
    if (perception == "geometric" && !a.no_baseline) {
      // The rendered loop first, as the baseline of the same run.
      const LoopResult rendered = MeasureLoop(a, b, pile, "rendered");
      PrintLoop(b, a, pile, "rendered", rendered);
      const LoopResult geometric = MeasureLoop(a, b, pile, "geometric");
      PrintLoop(b, a, pile, "geometric", geometric);
      const double rn = std::max(1, rendered.timing.ticks), gn = std::max(1, geometric.timing.ticks);
      std::printf("  geometric against rendered, same scene and run: %.1fx the loop's speed (wall "
                  "per tick %.2f ms against %.2f ms)\n",
                  (rendered.wall_ms / rn) / std::max(1e-9, geometric.wall_ms / gn),
                  geometric.wall_ms / gn, rendered.wall_ms / rn);
      CompareDormant(a, b, pile, "geometric", geometric);
      results.push_back(geometric);
      continue;
    }
    if (perception == "rendered" && !a.no_baseline) {
      // The cameras drawing with mjr_render first, as the baseline of the same run.
      const LoopResult plain = MeasureLoop(a, b, pile, perception, /*batched=*/false);
      std::printf("baseline, faces drawn by mjr_render:\n");
      PrintLoop(b, a, pile, perception, plain);
      const LoopResult r = MeasureLoop(a, b, pile, perception);
      std::printf("faces drawn by the batched renderer:\n");
      PrintLoop(b, a, pile, perception, r);
      const double pn = std::max(1, plain.timing.ticks), rn = std::max(1, r.timing.ticks);
      std::printf("  batched against mjr_render, same scene and run: renders %.2fx faster, the "
                  "loop %.2fx (wall per tick %.2f ms against %.2f ms)\n",
                  (plain.timing.render_ms / pn) / std::max(1e-9, r.timing.render_ms / rn),
                  (plain.wall_ms / pn) / std::max(1e-9, r.wall_ms / rn), r.wall_ms / rn,
                  plain.wall_ms / pn);
      CompareDormant(a, b, pile, perception, r);
      results.push_back(r);
      continue;
    }
    const LoopResult r = MeasureLoop(a, b, pile, perception);
    PrintLoop(b, a, pile, perception, r);
    CompareDormant(a, b, pile, perception, r);
    results.push_back(r);
  }
  if (results.size() > 1) {
    std::printf("\nphysics against the pile at the nest (ms per tick, same run):\n");
    std::printf("  %10s %10s %10s %12s %12s\n", "deposited", "physics", "tick", "physics %",
                "vs first");
    const double first = results[0].timing.physics_ms / std::max(1, results[0].timing.ticks);
    for (size_t k = 0; k < results.size(); ++k) {
      const TickTiming& t = results[k].timing;
      const double n = std::max(1, t.ticks);
      const double tick = results[k].wall_ms / n;
      std::printf("  %10d %10.3f %10.2f %11.1f%% %11.2fx\n", piles[k], t.physics_ms / n, tick,
                  100 * t.physics_ms / n / std::max(tick, 1e-9),
                  t.physics_ms / n / std::max(first, 1e-9));
    }
  }
  return kExitOk;
}

// Geometric perception against the rendered camera along a run (forager/
// perception_agreement.h): the scene runs with the rendered camera and its operator for
// --seconds; every --every seconds every robot's view is rendered and perceived, and sensed
// geometrically, on the same state. Figures for the whole run, per colour, and per span of it.
int BenchAgreement(const BenchArgs& a, BenchScene& b) {
  if (!(a.every > 0) || a.windows < 1) {
    throw BadInput("--every must be > 0 seconds and --windows >= 1");
  }
  std::string error;
  BenchWorld bw = MakeBenchWorld(a, b, "rendered");
  World* world = bw.world.get();
  mjModel* m = bw.m.get();
  mjData* d = bw.d.get();
  auto probe = AgreementProbe::Create(m, world->config(), &error);
  if (!probe) throw BadInput(a.scene + ": " + error);
  std::vector<PerceptionAgreement> spans(a.windows);
  PerceptionAgreement whole;
  double next = a.every;
  while (world->time() < a.seconds && !world->Done()) {
    if (!world->Step(&error)) throw std::runtime_error(error);
    if (world->time() + 1e-9 < next) continue;
    next += a.every;
    PerceptionAgreement one;
    if (!probe->Measure(m, d, &one, &error)) throw std::runtime_error(error);
    const int span = std::min(a.windows - 1, static_cast<int>(world->time() / a.seconds * a.windows));
    for (PerceptionAgreement* sum : {&whole, &spans[span]}) {
      sum->poses += one.poses;
      sum->regions_agree += one.regions_agree;
      sum->gripper_agree += one.gripper_agree;
      for (const auto& [colour, c] : one.by_colour) {
        for (PerceptionAgreement::Count* t : {&sum->all, &sum->by_colour[colour]}) {
          t->rendered += c.rendered;
          t->rendered_matched += c.rendered_matched;
          t->geometric += c.geometric;
          t->geometric_matched += c.geometric_matched;
          t->matched_distance += c.matched_distance;
          t->unmatched_distance += c.unmatched_distance;
        }
      }
      if (sum->misses.size() < 20000) sum->misses += one.misses;
    }
  }
  std::printf("%s: geometric perception against the rendered camera, %zu robots, states every "
              "%.1f s of %.0f s (%d deposited by then)\n",
              a.scene.c_str(), world->config().robots.size(), a.every, world->time(),
              world->deposited());
  std::printf("  %s\n\n", whole.Summary().c_str());
  const auto pct = [](int part, int all) { return 100 * PerceptionAgreement::Rate(part, all); };
  std::printf("  %-8s %9s %9s %9s %9s %14s %14s\n", "colour", "rendered", "partner", "geometric",
              "partner", "dist matched", "dist unmatched");
  for (const auto& [colour, c] : whole.by_colour) {
    if (c.rendered == 0 && c.geometric == 0) continue;
    const int unmatched = c.rendered - c.rendered_matched;
    char missed[32] = "-";
    if (unmatched > 0) {
      std::snprintf(missed, sizeof(missed), "%.2f", c.unmatched_distance / unmatched);
    }
    std::printf("  %-8s %9d %8.1f%% %9d %8.1f%% %14.2f %14s\n", colour.c_str(), c.rendered,
                pct(c.rendered_matched, c.rendered), c.geometric,
                pct(c.geometric_matched, c.geometric),
                c.matched_distance / std::max(1, c.rendered_matched), missed);
  }
  std::printf("\n  %-13s %6s %9s %9s %9s %9s\n", "span, s", "poses", "rendered", "geometric",
              "regions", "gripper");
  for (int k = 0; k < a.windows; ++k) {
    const PerceptionAgreement& w = spans[k];
    char span[32];
    std::snprintf(span, sizeof(span), "%.0f-%.0f", a.seconds * k / a.windows,
                  a.seconds * (k + 1) / a.windows);
    std::printf("  %-13s %6d %8.1f%% %8.1f%% %8.1f%% %8.1f%%\n", span, w.poses,
                pct(w.all.rendered_matched, w.all.rendered),
                pct(w.all.geometric_matched, w.all.geometric), pct(w.regions_agree, w.poses),
                pct(w.gripper_agree, w.poses));
  }
  std::printf("\n  (partner: a blob of the same colour within 2 columns and 2 rows in the other "
              "path; dist: the vision's distance estimate, profile units)\n");
  if (a.misses > 0) {
    // The first unmatched detections of each span, with the other path's blobs of the colour.
    for (int k = 0; k < a.windows; ++k) {
      std::printf("\n  unmatched, span %d:", k + 1);
      std::istringstream lines(spans[k].misses);
      int shown = 0;
      for (std::string line; shown < a.misses && std::getline(lines, line);) {
        if (line.empty()) continue;
        std::printf("\n  %s", line.c_str());
        ++shown;
      }
      std::printf("%s\n", shown ? "" : " none");
    }
  }
  return kExitOk;
}

using Mode = std::function<int(const BenchArgs&, BenchScene&)>;
const std::map<std::string, Mode>& Modes() {
  static const std::map<std::string, Mode> modes = {
      {"camera", BenchCamera}, {"markers", BenchMarkers}, {"loop", BenchLoop},
      {"agreement", BenchAgreement}};
  return modes;
}

int Bench(const BenchArgs& a) {
  InstallMujocoHandlers();
  const auto mode = Modes().find(a.mode);
  if (mode == Modes().end()) {
    std::string known;
    for (const auto& [name, fn] : Modes()) known += (known.empty() ? "" : ", ") + name;
    throw BadInput("--mode: unknown mode '" + a.mode + "' (known: " + known + ")");
  }
  if (!(a.seconds > 0)) throw BadInput("--seconds must be > 0");
  if (!a.perception.empty() && a.mode != "loop") {
    throw BadInput(
        "--perception: for --mode loop only (camera and markers measure the camera; agreement "
        "compares both perceptions itself)");
  }
  for (int n : a.robot_counts) {
    if (n <= 0) throw BadInput("--robots: counts must be positive, got " + std::to_string(n));
  }
  if (!a.robot_counts.empty() && a.mode != "camera") {
    throw BadInput("--robots: for --mode camera only; --mode " + a.mode +
                   " runs the scene's own robots (a scene with N robots: models/generate.py "
                   "scene --robots N ...)");
  }
  if (a.robot_counts.size() <= 1) {
    BenchArgs one = a;
    one.robots = a.robot_counts.empty() ? 0 : a.robot_counts[0];
    BenchScene b = Prepare(one);
    return mode->second(one, b);
  }
  // Each count in turn (the baseline, slow, only with the first), then how cost grows.
  std::vector<CameraSummary> rows;
  for (size_t k = 0; k < a.robot_counts.size(); ++k) {
    BenchArgs one = a;
    one.robots = a.robot_counts[k];
    one.no_baseline = a.no_baseline || k > 0;
    BenchScene b = Prepare(one);
    CameraSummary row;
    const int rc = BenchCameraInto(one, b, &row);
    if (rc != kExitOk) return rc;
    rows.push_back(row);
    std::printf("\n");
  }
  std::printf(
      "cost with the swarm's size (ms per tick, wall: face renders + readback + "
      "resample + scene update):\n");
  std::printf("  %7s %9s %10s %9s %15s %14s\n", "robots", "total", "per robot", "geoms/f",
              "per robot vs first", "us per geom");
  const double first = rows[0].mean.total_ms() / std::max(1, rows[0].robots);
  for (const CameraSummary& r : rows) {
    const double per = r.mean.total_ms() / std::max(1, r.robots);
    // Drawing cost per geom drawn: denser swarms put more geoms in every face.
    std::printf("  %7d %9.3f %10.3f %9.1f %17.2fx %14.1f\n", r.robots, r.mean.total_ms(), per,
                r.mean.faces ? double(r.mean.geoms_drawn) / r.mean.faces : 0.0,
                per / std::max(first, 1e-9),
                1e3 * r.mean.render_ms / std::max(1, r.mean.geoms_drawn));
  }
  return kExitOk;
}

Registrar reg("bench", "Measure the cost of a control tick (spherical cameras, ...)",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<BenchArgs>();
                sub.add_option("scene", a->scene, "MJCF scene file")->capture_default_str();
                sub.add_option("--mode", a->mode,
                               "what to measure: camera, markers, loop, agreement")
                    ->capture_default_str();
                sub.add_option("--robots", a->robot_counts,
                               "camera mode: camera robots to render (more than the scene has: "
                               "copies added); several, e.g. 6,20,60: each in turn and how cost "
                               "grows")
                    ->delimiter(',');
                sub.add_option("--seconds", a->seconds, "simulated seconds to measure")
                    ->capture_default_str();
                sub.add_option("--warmup", a->warmup,
                               "loop mode: simulated seconds run before measuring (the robots "
                               "start round the nest and spread out)")
                    ->check(FiniteNumber())
                    ->check(CLI::NonNegativeNumber)
                    ->capture_default_str();
                sub.add_option("--face-size", a->face_size,
                               "override the scene's cube-face size, pixels")
                    ->check(CLI::PositiveNumber);
                sub.add_option("--tessellation", a->tessellation,
                               "SLICES,STACKS of round geoms (overrides the scene's)")
                    ->delimiter(',');
                sub.add_flag("--no-baseline", a->no_baseline, "skip the baseline");
                sub.add_option("--deposited", a->deposited,
                               "loop mode: pucks in a pile at the nest before measuring; "
                               "several, e.g. 0,10,30: each in turn and a table of physics "
                               "against the pile")
                    ->delimiter(',');
                sub.add_option("--every", a->every,
                               "agreement mode: simulated seconds between the states compared")
                    ->check(FiniteNumber())
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
                sub.add_option("--windows", a->windows,
                               "agreement mode: equal spans of the run to give figures for")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
                sub.add_option("--misses", a->misses,
                               "agreement mode: list this many unmatched detections of each "
                               "span")
                    ->check(CLI::NonNegativeNumber);
                sub.add_option("--approach", a->approach,
                               "loop and agreement modes: si (Algorithm 5.3, beacons parked out "
                               "of play) or hsi (5.4); default: hsi if the scene has beacons")
                    ->check(CLI::IsMember({"si", "hsi"}));
                AddPerceptionOption(sub, &a->perception);
                sub.add_option("--set", a->set,
                               "KEY=VALUE: replace or add the scene's <custom> field KEY, as "
                               "for run (docs/CONVENTIONS.md), e.g. --set "
                               "forager_camera_sighting= ; repeat for several")
                    ->take_all()
                    ->allow_extra_args(false);
                sub.add_option("--without", a->without,
                               "optimisations to turn off: cull, crop, fast, keep_freed_memory, "
                               "single_thread_raster, ground_as_background, layered, batched")
                    ->delimiter(',');
                return [a]() {
                  a->scene = FindScene(a->scene);  // an installed scene from any folder
                  return Bench(*a);
                };
              });

}  // namespace
}  // namespace forager::cli
