// The differential drive of a planar robot (models/README.md, "Drive and physics").
//
// A robot body moves on three planar joints (slide x, slide y, hinge yaw; qpos is the world
// pose), each driven by a velocity servo. The wheel speeds a controller commands become the
// servos' targets: v = (left + right) / 2 along the heading, nothing sideways (the wheels'
// grip), w = (right - left) / track. The targets depend on the heading, so they are set before
// every physics step, not once per control tick; a host that steps the physics itself gets
// this from the plugin's control callback (plugin.h).
//
// The servos are ours, not MuJoCo actuators: MuJoCo 2.2.2 keeps every actuator's moment arm as
// a dense row of nv numbers, filled and multiplied each step, so three actuators per robot cost
// robots x (robots + pucks) per step (at 192 robots and 960 pucks three quarters of the
// physics). A servo computes what a MuJoCo `velocity` actuator on its joint would (target
// clamped to the speed limit, force kv (target - qvel) clamped to the force limit) and writes
// it to the joint's qfrc_applied, which MuJoCo adds to the same sum as the actuator force: the
// same step, bit for bit. The scene declares each robot's servos in the custom numeric
// `<robot>_drive` (docs/CONVENTIONS.md; kDriveFields below).
#ifndef FORAGER_DRIVE_H_
#define FORAGER_DRIVE_H_

#include <mujoco/mujoco.h>

#include <string>

namespace forager {

// The numbers of the custom numeric `<robot>_drive`, in this order.
inline constexpr const char* kDriveFields =
    "kv_linear (N s/m) kv_yaw (N m s/rad) force_max (N) torque_max (N m) "
    "speed_max (m/s) yaw_rate_max (rad/s)";
inline constexpr int kDriveNumbers = 6;

struct DriveSpec {
  int qpos_adr = -1;  // the planar joints' qpos: x, y (m), heading (rad)
  int dof_adr = -1;   // their dofs: x, y, yaw
  double kv_linear = 0, kv_yaw = 0;      // servo gains on x and y, and on yaw
  double force_max = 0, torque_max = 0;  // the traction limits of x and y, and of yaw
  double speed_max = 0, yaw_rate_max = 0;  // the targets' limits
  double track = 0;  // m, between `<robot>_left_wheel_contact` and `_right_wheel_contact`
};

// Finds robot `name`'s drive in `m` (planar joints at qpos_adr and dof_adr). Returns false
// with a message naming the missing or malformed numeric or site.
bool FindDrive(const mjModel* m, const std::string& name, int qpos_adr, int dof_adr,
               DriveSpec* out, std::string* error);

// Drives the robot at wheel surface speeds `left` and `right` (m/s) for the next step from its
// pose and velocity in `d`: the servos' targets at the heading half a step ahead (the heading
// turns by w h during the step), so that the drive follows the arc of a differential drive to
// second order in the timestep, and their forces in d->qfrc_applied at the robot's dofs.
void ApplyDrive(const mjModel* m, mjData* d, const DriveSpec& drive, double left, double right);

}  // namespace forager

#endif  // FORAGER_DRIVE_H_
