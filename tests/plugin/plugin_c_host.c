/* A host of libforager_plugin.so written as an outside user would: C, <mujoco/mujoco.h> and
 * forager/plugin.h only. Run by ctest (plugin_c_host) from the source tree's root; exits 0 when
 * every check holds, else prints what failed and exits 1.
 *
 * Checks both ways of attaching (plugin.h): forager_plugin_step, and the host's own mj_step
 * with forager_plugin_install_control. In both a parked puck (out of play, no contacts) stays
 * exactly where it is parked in x and y over many steps, and within one step's fall in z. Also:
 * the ABI version, a refused scene with its message (truncated into a small buffer), keys,
 * the event log, and detach removing the control callback. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "forager/plugin.h"

static int failures = 0;

#define CHECK(cond, ...)                                  \
  do {                                                    \
    if (!(cond)) {                                        \
      fprintf(stderr, "plugin_c_host:%d: ", __LINE__);    \
      fprintf(stderr, __VA_ARGS__);                       \
      fprintf(stderr, "\n");                              \
      ++failures;                                         \
    }                                                     \
  } while (0)

static const char* kScene = "models/thesis_hsi.xml";
static const char* kParked = "puck_29"; /* 3 of 30 are laid out at the start; 29 stays parked */
enum { kSteps = 500 };                  /* 2 s at the scene's 4 ms step: 20 control ticks */

/* The puck's world position, from qpos (no callbacks run). */
static void PuckPos(const mjModel* m, mjData* d, int body, double out[3]) {
  mj_kinematics(m, d);
  out[0] = d->xpos[3 * body];
  out[1] = d->xpos[3 * body + 1];
  out[2] = d->xpos[3 * body + 2];
}

static void CheckStillParked(const char* mode, const double parked[3], const double now[3],
                             double fall) {
  CHECK(now[0] == parked[0] && now[1] == parked[1],
        "%s: parked puck moved from (%.17g, %.17g) to (%.17g, %.17g)", mode, parked[0],
        parked[1], now[0], now[1]);
  CHECK(fabs(now[2] - parked[2]) <= fall, "%s: parked puck's height went from %.6f to %.6f m",
        mode, parked[2], now[2]);
}

static const char* TempDir(void) {
  const char* dir = getenv("TMPDIR");
  return dir != NULL && *dir != '\0' ? dir : "/tmp";
}

static int CountLines(const char* path, const char* needle) {
  char line[512];
  int n = 0;
  FILE* f = fopen(path, "r");
  if (f == NULL) return -1;
  while (fgets(line, sizeof line, f) != NULL) n += strstr(line, needle) != NULL;
  fclose(f);
  return n;
}

int main(void) {
  char error[1024] = "";
  CHECK(forager_plugin_abi_version() == FORAGER_PLUGIN_ABI_VERSION, "ABI version %d",
        forager_plugin_abi_version());

  /* A model that is no forager scene is refused, with a message that fits the buffer. */
  {
    char path[512];
    snprintf(path, sizeof path, "%s/plugin_c_host_%d.xml", TempDir(), (int)getpid());
    FILE* f = fopen(path, "w");
    if (f == NULL) {
      fprintf(stderr, "plugin_c_host: cannot write %s\n", path);
      return 1;
    }
    fputs("<mujoco><worldbody><geom type=\"plane\" size=\"1 1 0.1\"/></worldbody></mujoco>", f);
    fclose(f);
    mjModel* m = mj_loadXML(path, NULL, error, sizeof error);
    remove(path);
    CHECK(m != NULL, "empty model: %s", error);
    if (m != NULL) {
      mjData* d = mj_makeData(m);
      char small[24];
      memset(small, 'x', sizeof small);
      forager_plugin* p = forager_plugin_attach(m, d, "empty.xml", 1, NULL, small, sizeof small);
      CHECK(p == NULL, "a scene without robots was attached");
      CHECK(memchr(small, '\0', sizeof small) != NULL, "error not NUL-terminated in its buffer");
      CHECK(strncmp(small, "empty.xml", 9) == 0, "error does not name the scene: %s", small);
      mj_deleteData(d);
      mj_deleteModel(m);
    }
  }

  mjModel* m = mj_loadXML(kScene, NULL, error, sizeof error);
  if (m == NULL) {
    fprintf(stderr, "plugin_c_host: %s: %s\n", kScene, error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  const int puck = mj_name2id(m, mjOBJ_BODY, kParked);
  CHECK(puck >= 0, "no body %s in %s", kParked, kScene);
  char events[512];
  snprintf(events, sizeof events, "%s/plugin_c_host_%d_events.csv", TempDir(), (int)getpid());
  forager_plugin* p = forager_plugin_attach(m, d, kScene, 7, events, error, sizeof error);
  if (p == NULL || puck < 0) {
    fprintf(stderr, "plugin_c_host: attach: %s\n", error);
    return 1;
  }
  double parked[3], now[3];
  PuckPos(m, d, puck, parked);
  CHECK(fabs(parked[0]) > 2.5 || fabs(parked[1]) > 2.5,
        "%s is not parked outside the 5 m arena: (%.3f, %.3f)", kParked, parked[0], parked[1]);

  /* Keys: beacon 0 forwards; 'x' moves no beacon. */
  CHECK(forager_plugin_key(p, 'w') == 0, "key 'w' refused");
  CHECK(forager_plugin_key(p, 'x') == -1, "key 'x' accepted");

  /* 1. The plugin steps the physics. */
  for (int i = 0; i < kSteps; ++i) {
    if (forager_plugin_step(p, error, sizeof error) != 0) {
      CHECK(0, "forager_plugin_step: %s", error);
      break;
    }
  }
  PuckPos(m, d, puck, now);
  CheckStillParked("forager_plugin_step", parked, now, 0);

  /* 2. The host steps the physics; the plugin runs as mjcb_control. */
  forager_plugin_install_control(p);
  CHECK(mjcb_control != NULL, "no control callback installed");
  const double t0 = d->time;
  const double dt = m->opt.timestep;
  const double g = fabs(m->opt.gravity[2]);
  for (int i = 0; i < kSteps; ++i) mj_step(m, d);
  PuckPos(m, d, puck, now);
  CheckStillParked("mjcb_control", parked, now, 1.01 * g * dt * dt);
  CHECK(d->time > t0, "time did not advance");
  CHECK(forager_plugin_done(p) == 0, "done after 4 s");
  CHECK(forager_plugin_deposited(p) >= 0, "deposited %d", forager_plugin_deposited(p));

  forager_plugin_detach(p);
  CHECK(mjcb_control == NULL, "detach left the control callback installed");
  /* Every robot logged its start and, on detach, its end. */
  const int starts = CountLines(events, ",experiment_start,");
  const int ends = CountLines(events, ",experiment_end,");
  CHECK(starts == 6 && ends == 6, "events: %d experiment_start, %d experiment_end (expected 6)",
        starts, ends);
  remove(events);

  mj_deleteData(d);
  mj_deleteModel(m);
  if (failures == 0) printf("plugin_c_host: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
