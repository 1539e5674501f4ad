// The differential drive of a planar robot (models/README.md, "Drive and physics").
//
// A robot body moves on three planar joints (slide x, slide y, hinge yaw; qpos is the world
// pose), each driven by a velocity servo. The wheel speeds a controller commands become the
// servos' targets: v = (left + right) / 2 along the heading, nothing sideways (the wheels'
// grip), w = (right - left) / track. The targets depend on the heading, so they are set before
// every physics step, not once per control tick; a host that steps the physics itself gets
// this from the plugin's control callback (plugin.h).
#ifndef FORAGER_DRIVE_H_
#define FORAGER_DRIVE_H_

#include <mujoco/mujoco.h>

#include <string>

namespace forager {

struct DriveSpec {
  int qpos_adr = -1;   // the planar joints' qpos: x, y (m), heading (rad)
  int servo_x = -1;    // velocity actuators on the joints `<robot>_x`, `_y`, `_yaw`
  int servo_y = -1;
  int servo_yaw = -1;
  double track = 0;  // m, between `<robot>_left_wheel_contact` and `_right_wheel_contact`
};

// Finds robot `name`'s drive in `m` (body `body`, planar joints at qpos_adr). Returns false with
// a message naming the missing actuator or site.
bool FindDrive(const mjModel* m, const std::string& name, int qpos_adr, DriveSpec* out,
               std::string* error);

// Sets the servos' targets for wheel surface speeds `left` and `right` (m/s) at the robot's
// heading in `d`, looking half a step ahead (the heading turns by w h during the step), so that
// the drive follows the arc of a differential drive to second order in the timestep.
void SetDriveTargets(const mjModel* m, mjData* d, const DriveSpec& drive, double left,
                     double right);

}  // namespace forager

#endif  // FORAGER_DRIVE_H_
