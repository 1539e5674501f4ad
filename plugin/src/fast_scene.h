// The render settings both offscreen cameras (the spherical renderer's faces, the Pixy) draw
// with: llvmpipe's cost is per draw, so nothing that draws the scene again or blends it.
// Internal to forager_plugin.
#ifndef FORAGER_PLUGIN_SRC_FAST_SCENE_H_
#define FORAGER_PLUGIN_SRC_FAST_SCENE_H_

#include <mujoco/mujoco.h>

namespace forager {

// No shadows, reflections, skybox, fog or haze (each caller sets its own stereo and transform).
inline void SetFastSceneFlags(mjvScene* scn) {
  scn->flags[mjRND_SHADOW] = 0;
  scn->flags[mjRND_REFLECTION] = 0;
  scn->flags[mjRND_SKYBOX] = 0;
  scn->flags[mjRND_FOG] = 0;
  scn->flags[mjRND_HAZE] = 0;
}

}  // namespace forager

#endif  // FORAGER_PLUGIN_SRC_FAST_SCENE_H_
