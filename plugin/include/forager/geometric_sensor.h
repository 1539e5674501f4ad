// Perception without rendering: what every camera robot's vision would report (colour blobs
// with image x, y and area, the three obstacle regions, the gripper region) computed from the
// scene's geoms, with no pixel drawn. The scene key `forager_perception` = "geometric" (or
// `--perception geometric`) puts it in place of the spherical renderer and the controller's
// vision stage: the controller gets these detections through forager_observation::percept
// (controller_abi.h) and runs the same behaviours on them.
//
// The model of the camera is the rendered one's (forager/spherical_renderer.h), term by term:
//  - the same image: the mirrored 360 x vfov degree equirectangular projection of the scene's
//    `forager_camera` (forager/spherical_map.h), each pixel looking where the rendered image's
//    nearest sample looks: through the centre of the cube-face pixel its ray falls in (a face
//    pixel spans about three image rows at the SimBot's 128-pixel faces and 256 rows);
//  - the same geoms: those the renderer draws (groups 0 to 2, not transparent, not planes),
//    less the robot's own body (CameraHiddenFor), each only within its sighting range of the
//    eye, nearest point of its bounding box (CameraGeomRanges);
//  - the same colours: a geom belongs to the colours of the vision parameters whose HSV box
//    holds its colour as the headlight lights a face turned halfway to the camera (ambient plus
//    half the diffuse), so the same parameter file decides what is a puck, a beacon, an
//    obstacle;
//  - occlusion: per image column, the geoms that the column's ray meets are taken nearest
//    first; a geom hides the rows below its top edge from everything behind it (the arena's
//    objects stand on the floor, so a nearer one covers the image from its top down to its
//    base, and a farther one's base lies above it);
//  - the vision's measures: connected regions of one colour (8-connected, across the 360-degree
//    seam) are one blob; its area is the contour area the vision's moments give (the polygon
//    through the region's edge pixel centres: a w x h rectangle has (w-1)(h-1)); blobs below
//    min_blob_area are dropped; a region is blocked when any obstacle-colour pixel lies in it;
//    the gripper is filled when puck colour covers its fraction of the gripper region.
// Every geom is taken as a vertical prism: a box or a cylinder standing on one of its axes, a
// sphere as its bounding upright cylinder, anything tilted as its upright bounding box (in the
// planar scenes nothing tilts). Equirectangular cameras only (the SimBot's); AprilTags are not
// modelled, so a profile with tags on is refused.
//
// Cost: a uniform grid over the floor gives each robot the geoms within its farthest sighting
// range; per geom only the image columns it spans are visited; the geoms the vision reports
// (blob colours, and obstacle or gripper colours near enough to reach their regions, these only
// in the regions' rows) are traced first, the others only where they may hide one of those (the
// rows and depths of that column's targets); a body without a blob colour (a robot) is judged
// whole first, so that one lying beyond every target of its columns costs one test, not one
// per geom; rows that sample one cube-face pixel share one depth test; a geom that has not
// moved since the last Sense keeps its prism (set_exhaustive turns the culling and that reuse
// off, and the tests find every percept the same); a geom's columns come from a polynomial
// atan2 (plugin/src/fast_atan.h) over an interval widened past its error, so that they hold
// every column the exact angles give and the columns' own ray tests decide. Work buffers are
// kept between calls. Thread-compatible.
#ifndef FORAGER_GEOMETRIC_SENSOR_H_
#define FORAGER_GEOMETRIC_SENSOR_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "forager/controller_abi.h"
#include "forager/spherical_renderer.h"
#include "forager/vision_params.h"

namespace forager {

class GeometricSensor {
 public:
  // For the camera robots named `robots` (bodies with a `<robot>_eye` site), with the scene's
  // camera and the vision parameters the robots' controllers perceive with. nullptr with a
  // message naming what is not supported or missing.
  static std::unique_ptr<GeometricSensor> Create(const mjModel* m,
                                                 const std::vector<std::string>& robots,
                                                 const CameraConfig& camera,
                                                 const VisionParams& vision, std::string* error);
  ~GeometricSensor();
  GeometricSensor(const GeometricSensor&) = delete;
  GeometricSensor& operator=(const GeometricSensor&) = delete;

  // Every robot's detections from the geoms' current poses in `d` (after mj_forward or
  // mj_step).
  void Sense(const mjModel* m, const mjData* d);

  int num_robots() const { return static_cast<int>(robots_.size()); }
  // Robot i's detections of the last Sense, in pixels of a width() x height() image.
  const forager_percept& percept(int i) const { return percepts_[i]; }
  int width() const { return camera_.width; }
  int height() const { return camera_.height; }
  // The colours of the vision parameters (bit k: colour k) geom g belongs to; 0 for none.
  uint32_t geom_colours(int g) const { return geoms_[g].colours; }
  // With `on`, Sense makes every geom's prism afresh and traces every geom within sighting
  // range in every column and row it spans, culling nothing: the reference the culled sensor
  // must equal (tests), and slower.
  void set_exhaustive(bool on) { exhaustive_ = on; }
  // Wall time of the last Sense, milliseconds, and the geoms it looked at summed over robots.
  double last_ms() const { return last_ms_; }
  int last_geoms_considered() const { return last_considered_; }

 private:
  GeometricSensor() = default;

  struct GeomInfo {
    bool drawn = false;
    int hidden_for = -1;
    double range = 0;
    uint32_t colours = 0;
  };
  // One geom's upright prism for this Sense: a circle or a rectangle on the floor, z extent.
  struct Prism {
    double cx = 0, cy = 0;
    bool circle = true;
    double radius = 0;                // circle radius; rectangle: its bounding radius
    double ux = 1, uy = 0, hu = 0;    // rectangle: unit axis and half length along it
    double vx = 0, vy = 1, hv = 0;    // the other axis
    double z0 = 0, z1 = 0;            // bottom and top, m
    double half[3] = {0, 0, 0};       // the bounding box, for the sighting distance
    double axis[3][3] = {};
    double bz = 0;                    // centre height
  };
  // One visible vertical run of pixels of one geom in one column.
  struct Run {
    int col = 0;
    int top = 0, bottom = 0;  // rows, inclusive
    int geom = 0;
  };
  // One geom met by one column's ray: entry and exit depth along it, the rows it may cover.
  struct Hit {
    int col = 0;
    double depth = 0, depth_far = 0;
    int top = 0, bottom = 0;
    int geom = 0;
  };

  void UpdatePrisms(const mjModel* m, const mjData* d);
  void SenseRobot(int robot, const mjData* d);
  // A geom within sighting range of the robot being sensed, in its camera frame (x forwards, y
  // to the left): centre, a rectangle's axes, the distance on the floor, the eye in the
  // rectangle's frame, and whether the vision reports it (a target).
  struct Near {
    int geom = 0;
    double px = 0, py = 0, ux = 0, uy = 0, vx = 0, vy = 0;
    double dist = 0, eu = 0, ev = 0;
    bool target = false;
    // A target only for the obstacle or gripper regions (not a blob colour): traced as a
    // target in the regions' rows, elsewhere only where it may hide one.
    bool region_only = false;
  };
  // A body other than the world's whose drawn geoms carry no blob colour: seen from afar it can
  // only hide targets, so it is judged as a whole first (its geoms' bounding circle about its
  // origin) and its geoms placed only when it may matter. Per Sense its circle; per robot
  // sensed (stamps) its verdict.
  struct BodyInfo {
    int body = 0;            // its MuJoCo id
    std::vector<int> geoms;  // its drawn geoms
    double range = 0;        // the farthest sighting range among them
    bool region = false;     // one of them has an obstacle or gripper colour
    bool moved = true;       // a geom of it got a new prism this Sense
    // Its origin; the horizontal radius about it that holds its geoms' prisms, and the one that
    // holds their bounding boxes (which the sighting ranges are measured to).
    double cx = 0, cy = 0, radius = 0, box_radius = 0;
    double region_z0 = 0;  // the lowest bottom of its region-colour geoms
    int stamp = 0;         // the robot stamp_ its verdict is for
    int verdict = 0;       // kBodyOut, kBodyDeferred or kBodyPlaced
    // Its origin's distance on the floor, less than that of any point of its prisms (lo), and
    // its origin in the camera frame.
    double dist = 0, lo = 0, px = 0, py = 0;
    int hides_stamp = 0;
    bool hides = false;  // whether it may hide a target (after the targets are traced)
  };
  enum { kBodyPlaced = 0, kBodyOut = 1, kBodyDeferred = 2 };
  // Body b's verdict for the robot being sensed: beyond every sighting range of its geoms, too
  // far to reach the regions (deferred), or to place geom by geom.
  int BodyVerdict(int b, const double eye[3], const double heading_cs[2]);
  // Whether deferred body b may hide a target: a column of its circle holds one that ends
  // beyond the body's nearest point.
  bool BodyMayHide(int b);
  // Geom g seen from `eye` (heading_cs: cos and sin of the robot's heading); false when it is
  // beyond its sighting range.
  bool Place(int g, const double eye[3], const double heading_cs[2], Near* n) const;
  // The hits of a near geom: of a target (targets = true), or of the rest only where they
  // overlap the rows a target was hit in, in that column, and begin before the farthest target
  // ends.
  void AddHits(const Near& n, const double eye[3], bool targets);
  void Detect(int robot);

  CameraConfig camera_;
  VisionParams vision_;
  int obstacle_colour_ = -1;
  int gripper_colour_ = -1;
  struct RobotInfo {
    std::string name;
    int eye_site = -1;
  };
  std::vector<RobotInfo> robots_;
  std::vector<GeomInfo> geoms_;
  std::vector<int> drawn_;  // geoms drawn, in id order
  std::vector<Prism> prisms_;
  std::vector<mjtNum> last_pose_;  // per geom: the xpos and xmat its prism was made from
  std::vector<BodyInfo> bodies_;   // per deferrable body
  std::vector<int> geom_body_;     // per geom: its index in bodies_, -1 for none
  double max_range_ = 0;
  bool exhaustive_ = false;

  // The floor grid: cells of cell_ m from (grid_x0_, grid_y0_), each listing the geoms whose
  // bounding circle overlaps it.
  double cell_ = 1.0;
  double grid_x0_ = 0, grid_y0_ = 0;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<int> seen_stamp_;
  int stamp_ = 0;

  std::vector<Hit> hits_, sorted_hits_;
  std::vector<int> col_start_;
  std::vector<int> candidates_;     // geoms near the robot being sensed
  std::vector<Near> near_;          // ... those within their sighting range
  // The candidates left after the bodies' verdicts, in order: an index into near_, or -1 - g
  // for geom g of a deferred body, placed only if its body may hide a target.
  std::vector<int> sequence_;
  std::vector<int> region_lo_, region_hi_;  // per column: the regions' rows (hi < 0: none)
  std::vector<int> col_lo_, col_hi_;  // per column: the rows targets were hit in (hi < 0: none)
  std::vector<double> col_far_;       // ... and the depth the farthest target ends at
  std::vector<int> target_cols_;      // columns [0, c) holding a target, for c = 0 .. width
  double targets_far_ = 0;            // the largest col_far_
  // The image column (fractional, unwrapped) that camera-frame azimuth `azimuth` falls in.
  double ColumnOf(double azimuth) const;
  // Whether columns k0 .. k1 (unwrapped, as AddHits counts them) hold a target.
  bool AnyTargetColumn(int k0, int k1, bool wraps) const;
  uint32_t blob_colours_ = 0;        // colour bits reported as blobs
  uint32_t region_colours_ = 0;      // obstacle and gripper colour bits
  double region_tan_ = 0;  // tan(elevation) of the highest region row (a margin of a face pixel)
  double eye_z_ = 0;             // the robot being sensed
  // Where each image pixel looks: the centre of the cube-face pixel its ray falls in, which is
  // the sample the rendered image takes (nearest). Per column its azimuth (camera frame; on a
  // side face constant down a column) and its direction; its rows' tan(elevation), decreasing
  // down the column, below.
  std::vector<double> col_az_, col_dx_, col_dy_;
  // The rows of a column that sample one face pixel row form a group: per group (column c's
  // are group_begin_[c] .. group_begin_[c + 1] - 1, top to bottom) its tan(elevation), its
  // inverse (0 at the horizon) and its first and last rows; per column the inverse of the mean
  // spacing of its groups' tans, to guess a group from a tan (row_search.h); per pixel
  // (col * height + row) its group within its column.
  std::vector<int> group_begin_;
  std::vector<double> group_tan_, group_inv_tan_;
  std::vector<int> group_first_, group_last_;
  std::vector<double> col_inv_step_;
  std::vector<uint16_t> row_group_;
  std::vector<double> row_depth_;  // one column's nearest entry depth per row
  std::vector<int> row_geom_;      // ... and its geom, -1 for none
  std::vector<Run> runs_;
  // Detect's work buffers.
  struct Found {
    int colour;
    double x, y, area;
  };
  struct Column {
    int col, top, bottom;
  };
  std::vector<Found> found_;
  std::vector<int> idx_, parent_, roots_, members_, region_start_, rank_;
  std::vector<Column> cols_;
  std::vector<std::pair<int, int>> order_;

  std::vector<forager_percept> percepts_;
  double last_ms_ = 0;
  int last_considered_ = 0;
};

}  // namespace forager

#endif  // FORAGER_GEOMETRIC_SENSOR_H_
