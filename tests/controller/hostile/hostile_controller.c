/* A controller library that breaks the ABI's promises, written as an outside researcher would:
 * C, controller_abi.h alone. One source, built once per misbehaviour (HOSTILE_* below) by
 * tests/controller/CMakeLists.txt into build/tests/hostile/libhostile_<name>.so, and loaded
 * through the hosts' real loader by the tests of issue 17, item 11.
 *
 *   HOSTILE_NULL_NAME          forager_controller_name() returns NULL
 *   HOSTILE_BAD_EVENT_NAME     forager_event_name(FORAGER_EVENT_DEPOSIT) is "deposit,\"now\""
 *   HOSTILE_UNTERMINATED_ERROR create() fails and fills the whole error buffer, no NUL
 *   HOSTILE_NULL_LAST_ERROR    step 3 fails; forager_controller_last_error() returns NULL
 *   HOSTILE_STEP_FAILS         step 3 fails with a message, after writing a full-speed command
 *   HOSTILE_NAN_SPEED          step 3 returns a NaN wheel speed
 *   HOSTILE_DETAIL             details with commas, quotes and newlines, one of 32 bytes and no
 *                              NUL, one that is not UTF-8; describe() returns NULL
 *   HOSTILE_NEXT_ABI           built for the next ABI version: forager_controller_abi_version()
 *                              says FORAGER_CONTROLLER_ABI_VERSION + 1, and describe() is
 *                              exported under another name, as a later ABI might rename it
 *
 * Otherwise it behaves: experiment_start on its first step, 0.05 m/s forwards, one
 * wander_without_puck event, experiment_end on finish.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "forager/controller_abi.h"

#define EXPORT __attribute__((visibility("default")))

struct forager_controller {
  int steps;
  char error[64];
};

static const char* kEventNames[] = {"experiment_start", "wander_with_puck", "wander_without_puck",
                                    "approach_nest",    "approach_source",  "pick_up",
                                    "deposit",          "follow_beacon",    "experiment_end"};

#ifdef HOSTILE_NEXT_ABI
EXPORT int32_t forager_controller_abi_version(void) { return FORAGER_CONTROLLER_ABI_VERSION + 1; }
#define forager_controller_describe forager_controller_describe_v2
#else
EXPORT int32_t forager_controller_abi_version(void) { return FORAGER_CONTROLLER_ABI_VERSION; }
#endif

EXPORT const char* forager_controller_name(void) {
#ifdef HOSTILE_NULL_NAME
  return NULL;
#else
  return "hostile";
#endif
}

EXPORT forager_controller* forager_controller_create(const char* params_json, uint64_t seed,
                                                     char* error, size_t error_size) {
  (void)params_json;
  (void)seed;
#ifdef HOSTILE_UNTERMINATED_ERROR
  memset(error, 'x', error_size); /* every byte, no terminator */
  return NULL;
#else
  (void)error;
  (void)error_size;
  return (forager_controller*)calloc(1, sizeof(forager_controller));
#endif
}

static void Event(forager_command* out, double t, int32_t kind, const char* detail) {
  forager_event* e = &out->events[out->num_events++];
  e->time_s = t;
  e->kind = kind;
  memset(e->detail, 0, sizeof(e->detail));
  strncpy(e->detail, detail, sizeof(e->detail) - 1);
}

EXPORT int32_t forager_controller_step(forager_controller* c, const forager_observation* obs,
                                       forager_command* out) {
  const double t = obs->time_s;
  ++c->steps;
  memset(out, 0, sizeof(*out));
  out->left_mps = 0.05;
  out->right_mps = 0.05;
  if (c->steps == 1) Event(out, t, FORAGER_EVENT_EXPERIMENT_START, "");
#if defined(HOSTILE_NULL_LAST_ERROR) || defined(HOSTILE_STEP_FAILS)
  if (c->steps == 3) {
    /* Full speed and junk events, then "failed": none of it may be acted on. */
    out->left_mps = 0.6;
    out->right_mps = 0.6;
    out->num_events = 1000;
    strcpy(c->error, "hostile: the camera is upside down");
    return 1;
  }
#endif
#ifdef HOSTILE_NAN_SPEED
  if (c->steps == 3) out->left_mps = NAN;
#endif
  if (c->steps == 2) {
#ifdef HOSTILE_DETAIL
    Event(out, t, FORAGER_EVENT_FOLLOW_BEACON, "green, \"the\" one\nnext,line");
    Event(out, t, FORAGER_EVENT_WANDER_WITHOUT_PUCK, "");
    /* 32 bytes, no NUL. */
    memset(out->events[1].detail, 'z', sizeof(out->events[1].detail));
    /* Not UTF-8 after the accented letter. */
    Event(out, t, FORAGER_EVENT_APPROACH_SOURCE, "caf\xc3\xa9 \xff\xfe.");
#else
    Event(out, t, FORAGER_EVENT_WANDER_WITHOUT_PUCK, "");
#endif
  }
  return 0;
}

EXPORT void forager_controller_finish(forager_controller* c, double time_s,
                                      forager_command* out) {
  (void)c;
  memset(out, 0, sizeof(*out));
  Event(out, time_s, FORAGER_EVENT_EXPERIMENT_END, "");
}

EXPORT const char* forager_controller_describe(forager_controller* c) {
  (void)c;
#ifdef HOSTILE_DETAIL
  return NULL;
#else
  return "{}";
#endif
}

EXPORT const char* forager_controller_last_error(forager_controller* c) {
#ifdef HOSTILE_NULL_LAST_ERROR
  (void)c;
  return NULL;
#else
  return c->error;
#endif
}

EXPORT void forager_controller_destroy(forager_controller* c) { free(c); }

EXPORT const char* forager_event_name(int32_t kind) {
  if (kind < 0 || kind > FORAGER_EVENT_EXPERIMENT_END) return "";
#ifdef HOSTILE_BAD_EVENT_NAME
  if (kind == FORAGER_EVENT_DEPOSIT) return "deposit,\"now\"";
#endif
  return kEventNames[kind];
}
