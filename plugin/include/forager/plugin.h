/* The MuJoCo-side entry point: attaches the forager experiment to a model a host has loaded.
 *
 * MuJoCo 2.2.2 (Debian's) has no engine-plugin API, so this library is attached explicitly by
 * the host, in one of two ways:
 *
 *   // 1. explicit per-step call (what `forager run` does)
 *   forager_plugin* p = forager_plugin_attach(m, d, "models/thesis_hsi.xml", 1, err, sizeof err);
 *   while (!forager_plugin_done(p)) if (forager_plugin_step(p, err, sizeof err)) break;
 *   forager_plugin_detach(p);
 *
 *   // 2. as MuJoCo's control callback, inside a host's own mj_step loop (e.g. a viewer)
 *   forager_plugin_install_control(p);   // sets mjcb_control; one attached world at a time
 *   ... mj_step(m, d); ...
 *
 * Either way, every control tick the plugin renders all robots' spherical images, steps every
 * robot's controller and drives the robots at the commanded wheel speeds (forces in
 * d->qfrc_applied at their planar joints, forager/drive.h); between ticks physics steps at the
 * model's timestep. The scene's <custom> fields configure it (see
 * docs/CONVENTIONS.md). m and d stay owned by the host and must outlive the attachment.
 */
#ifndef FORAGER_PLUGIN_H_
#define FORAGER_PLUGIN_H_

#include <mujoco/mujoco.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FORAGER_PLUGIN_ABI_VERSION 1

typedef struct forager_plugin forager_plugin;

int32_t forager_plugin_abi_version(void);

/* Reads the scene's settings, loads the default controller library, creates one controller
 * per camera robot and prepares the cameras. events_path may be NULL (no event log). Returns
 * NULL and writes a message naming the scene and the problem into error on failure. */
forager_plugin* forager_plugin_attach(mjModel* m, mjData* d, const char* scene_path,
                                      uint64_t seed, const char* events_path, char* error,
                                      size_t error_size);

/* One physics step (mj_step), preceded by a control tick when one is due. Returns 0, or
 * non-zero with a message on failure. */
int32_t forager_plugin_step(forager_plugin* p, char* error, size_t error_size);

/* Installs p as MuJoCo's mjcb_control: a host's own mj_step then runs the control ticks and
 * holds the parked pucks (out of play, no contacts) on their parking poses, as
 * forager_plugin_step does. Within a step a parked puck may move by that step's fall (at most
 * g * dt^2 downwards with a free joint, never sideways); each step puts it back. */
void forager_plugin_install_control(forager_plugin* p);

/* 1 once the scene's number of pucks has been deposited. */
int32_t forager_plugin_done(const forager_plugin* p);

/* Pucks deposited so far. */
int32_t forager_plugin_deposited(const forager_plugin* p);

/* Latches a beacon command as a key press does ('w','a','s','d','q' / 'i','j','k','l','o' /
 * '8','4','2','6','5' / '^','<','_','>','.': beacons 0 to 3, forager/beacon_keys.h).
 * Returns 0, or -1 for a key that moves no beacon. */
int32_t forager_plugin_key(forager_plugin* p, char key);

/* Logs experiment_end for every robot, removes mjcb_control if installed, frees p. */
void forager_plugin_detach(forager_plugin* p);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* FORAGER_PLUGIN_H_ */
