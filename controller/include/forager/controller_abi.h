/* The forager controller ABI: the one contract between a robot host and a controller.
 *
 * A controller is a shared library that exports the functions declared below with C linkage.
 * Hosts (the MuJoCo plugin, forager-bupimo on the robot) load it with dlopen() and call it only
 * through this header, so the very same controller file runs in simulation and on the robot,
 * and a researcher can swap in a controller of their own without rebuilding the simulator.
 *
 * Rules of the contract:
 *  - No C++ types cross it; all structs are plain C with fixed-width fields.
 *  - A host calls forager_controller_abi_version() first and refuses a library whose value is
 *    not FORAGER_CONTROLLER_ABI_VERSION (forager's hosts: "controller library PATH: built for
 *    controller ABI version N, this host speaks version 2"), before it looks up any other
 *    function.
 *  - One handle per robot. Handles are independent: a host may step different handles from
 *    different threads, but never one handle from two threads at once.
 *  - The controller keeps no pointer into an observation after step() returns.
 *  - Units: time in seconds, wheel speeds in metres per second of wheel surface speed
 *    (positive drives the robot forwards), images in pixels.
 */
#ifndef FORAGER_CONTROLLER_ABI_H_
#define FORAGER_CONTROLLER_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Versioning. FORAGER_CONTROLLER_ABI_VERSION is bumped on any change of a struct layout, a
 * function signature, an enum value or a documented meaning below; a host loads only a library
 * built for its own version, so there is no partial compatibility to reason about. What a
 * controller built against version 2 of this header can rely on, with every host that accepts
 * it (the MuJoCo simulation, forager-bupimo on the robot, any later release that still speaks
 * version 2):
 *  - the nine functions below are looked up by these names and called with these signatures;
 *    the structs keep their layout, the enums their values, the macros their values;
 *  - the calling order, per handle: create, step zero or more times (once per control tick,
 *    time_s never decreasing), finish at most once, destroy; describe and last_error at any
 *    time between create and destroy; abi_version, name and event_name at any time;
 *  - observation images are FORAGER_PIXEL_RGB8 (simulation) or FORAGER_PIXEL_BGR8 (robot), one
 *    size for the whole run; proximity and Pixy counts within the FORAGER_MAX_* bounds;
 *  - observation.percept is NULL unless the host senses without pixels (the simulation's
 *    geometric perception, scene key forager_perception); then it points at the vision stage's
 *    output for this tick, the image has data NULL and format 0 but keeps the width and height
 *    the percept's pixel coordinates refer to, and a controller that needs pixels fails its
 *    step saying so (the host stops the run naming the library);
 *  - params_json is one JSON object: the experiment's parameter file (or {}) with what the
 *    host sets per robot. The simulation sets "behaviour.priorities" (an array of colour
 *    names, highest first; [] when the scene gives none), "behaviour.approach" ("si" or
 *    "hsi") and, in doughnut-camera scenes, "vision.geometry"; forager-bupimo sets "profile"
 *    ("bupimo"), "vision.geometry" from its calibration file and "behaviour.priorities" when
 *    its config lists them. Every other key is the file's: a controller reads its own section
 *    and may leave the other sections alone;
 *  - the host checks every command (finite speeds, known gripper and event kinds, 0 to
 *    FORAGER_MAX_EVENTS_PER_STEP events, NUL-terminated details) and treats a violation like a
 *    failed step: a stopped robot and an error naming the library.
 * Anything a later version adds comes with a new version number. */
#define FORAGER_CONTROLLER_ABI_VERSION 2

/* Pixel formats of forager_image. */
typedef enum forager_pixel_format {
  FORAGER_PIXEL_RGB8 = 1, /* 3 bytes per pixel, R first (what MuJoCo's mjr_readPixels gives) */
  FORAGER_PIXEL_BGR8 = 2, /* 3 bytes per pixel, B first (what OpenCV's VideoCapture gives) */
  FORAGER_PIXEL_GRAY8 = 3 /* 1 byte per pixel */
} forager_pixel_format;

/* A view of image memory owned by the host; row 0 is the top row of the picture. */
typedef struct forager_image {
  const uint8_t* data; /* never NULL when width and height are > 0 */
  int32_t width;       /* in pixels */
  int32_t height;      /* in pixels */
  int32_t stride;      /* bytes from one row to the next, >= width * bytes per pixel */
  int32_t format;      /* a forager_pixel_format */
} forager_image;

/* The Pixy's frame, pixels: blocks' x runs 0 to 319 (to the robot's right), y 0 to 199 (down). */
#define FORAGER_PIXY_FRAME_WIDTH 320
#define FORAGER_PIXY_FRAME_HEIGHT 200

/* One colour block reported by a Pixy camera (its own frame, 320x200 pixels). */
typedef struct forager_pixy_block {
  int32_t signature; /* 1..7, the colour signature the Pixy was trained on */
  int32_t x;         /* centre, in Pixy pixels */
  int32_t y;
  int32_t width;
  int32_t height;
} forager_pixy_block;

#define FORAGER_MAX_PROXIMITY 8
#define FORAGER_MAX_PIXY_BLOCKS 16

#define FORAGER_COLOUR_NAME_SIZE 16
#define FORAGER_MAX_BLOBS 64

/* One connected region of one colour of the controller's vision parameters, in pixels of the
 * observation's image (width x height), with the controller's pixel convention: the centre of
 * pixel (i, j) is at (i, j), row 0 at the top (forager/profile.h). */
typedef struct forager_blob {
  char colour[FORAGER_COLOUR_NAME_SIZE]; /* NUL-terminated colour name, e.g. "puck", "green" */
  double x;                              /* centre column */
  double y;                              /* centre row */
  double area;                           /* as the vision measures it: contour area, pixels */
  int32_t tag_id;                        /* AprilTag id confirming a marker, -1 when none */
} forager_blob;

/* What a host's own sensor found in place of the controller's vision stage: the detections and
 * flags of forager::Percept (forager/percept.h) without distance and bearing, which the
 * controller derives from x and y with its own image geometry. At most FORAGER_MAX_BLOBS blobs,
 * in any order; a host with more keeps the largest of each colour. */
typedef struct forager_percept {
  int32_t num_blobs;
  forager_blob blobs[FORAGER_MAX_BLOBS];
  int32_t can_move_forwards; /* obstacle regions (thesis 4.5.2): 1 free, 0 blocked */
  int32_t can_turn_left;
  int32_t can_turn_right;
  int32_t gripper_filled; /* 1: the gripper region is filled with puck colour */
} forager_percept;

/* What the robot senses at one control tick. */
typedef struct forager_observation {
  double time_s;       /* time since the experiment started, seconds */
  forager_image image; /* the robot's 360-degree image (spherical or doughnut, per profile) */
  int32_t num_proximity;                      /* 0 when the robot has no proximity sensors */
  double proximity[FORAGER_MAX_PROXIMITY];    /* readings, larger = closer (Zumo: 0 to 6);
                                                 Bupimo order: left, front-left, front-right,
                                                 right (bridge/include/forager/zumo_protocol.h) */
  int32_t num_pixy_blocks;                    /* 0 when the robot has no Pixy */
  forager_pixy_block pixy_blocks[FORAGER_MAX_PIXY_BLOCKS];
  const forager_percept* percept; /* NULL: perceive `image`; else the host's detections (above) */
} forager_observation;

/* Gripper request. The SimBot's gripper is passive and ignores it. */
typedef enum forager_gripper {
  FORAGER_GRIPPER_KEEP = 0,
  FORAGER_GRIPPER_OPEN = 1,
  FORAGER_GRIPPER_CLOSE = 2
} forager_gripper;

/* The event vocabulary of thesis section 6.2. The string forms (forager_event_name in the
 * controller library, forager::EventName in C++) are what events.csv files contain. */
typedef enum forager_event_kind {
  FORAGER_EVENT_EXPERIMENT_START = 0,
  FORAGER_EVENT_WANDER_WITH_PUCK = 1,
  FORAGER_EVENT_WANDER_WITHOUT_PUCK = 2,
  FORAGER_EVENT_APPROACH_NEST = 3,
  FORAGER_EVENT_APPROACH_SOURCE = 4,
  FORAGER_EVENT_PICK_UP = 5,
  FORAGER_EVENT_DEPOSIT = 6,
  FORAGER_EVENT_FOLLOW_BEACON = 7,
  FORAGER_EVENT_EXPERIMENT_END = 8
} forager_event_kind;

#define FORAGER_EVENT_DETAIL_SIZE 32
#define FORAGER_MAX_EVENTS_PER_STEP 4

/* One behaviour change. */
typedef struct forager_event {
  double time_s;
  int32_t kind;                           /* a forager_event_kind */
  char detail[FORAGER_EVENT_DETAIL_SIZE]; /* NUL-terminated, e.g. the beacon colour; may be "" */
} forager_event;

/* What the controller wants done until the next tick, and what changed in its behaviour. */
typedef struct forager_command {
  double left_mps;  /* left wheel surface speed, m/s */
  double right_mps; /* right wheel surface speed, m/s */
  int32_t gripper;  /* a forager_gripper */
  int32_t num_events;
  forager_event events[FORAGER_MAX_EVENTS_PER_STEP];
} forager_command;

typedef struct forager_controller forager_controller; /* opaque */

/* ---- Functions every controller library exports. ---- */

/* Returns FORAGER_CONTROLLER_ABI_VERSION as the library was built. */
int32_t forager_controller_abi_version(void);

/* A short static name, e.g. "priority_forager". Never NULL; not freed. */
const char* forager_controller_name(void);

/* Creates one controller instance.
 *   params_json: the parameter text (JSON object, see controller/README.md); never NULL.
 *   seed: every random choice of the instance derives from it.
 *   error, error_size: on failure a NUL-terminated message naming the bad key is written here.
 * Returns NULL on failure. The caller frees the handle with forager_controller_destroy. */
forager_controller* forager_controller_create(const char* params_json, uint64_t seed,
                                              char* error, size_t error_size);

/* Advances the controller by one tick. Returns 0 on success; non-zero on a bad observation
 * (wrong image format or size), in which case out is set to a stopped command and the message
 * can be read with forager_controller_last_error. obs and out are never NULL. */
int32_t forager_controller_step(forager_controller* c, const forager_observation* obs,
                                forager_command* out);

/* Ends the experiment for this robot: writes the experiment_end event (and stops the wheels)
 * into out. */
void forager_controller_finish(forager_controller* c, double time_s, forager_command* out);

/* A JSON text describing what the last step saw and decided (detections, obstacle flags,
 * behaviour, followed beacon), for viewers and debugging. Owned by the handle; valid until the
 * next call on it. Never NULL (may be "{}"). */
const char* forager_controller_describe(forager_controller* c);

/* The message of the last failed call on c; "" if none. Owned by the handle. */
const char* forager_controller_last_error(forager_controller* c);

void forager_controller_destroy(forager_controller* c);

/* The canonical string form of an event kind ("experiment_start", ...), or "" if unknown. */
const char* forager_event_name(int32_t kind);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* FORAGER_CONTROLLER_ABI_H_ */
