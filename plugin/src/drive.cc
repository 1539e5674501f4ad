#include "forager/drive.h"

#include <cmath>

namespace forager {

bool FindDrive(const mjModel* m, const std::string& name, int qpos_adr, DriveSpec* out,
               std::string* error) {
  DriveSpec s;
  s.qpos_adr = qpos_adr;
  const auto actuator = [&](const char* axis, int* id) {
    const std::string a = name + "_drive_" + axis;
    *id = mj_name2id(m, mjOBJ_ACTUATOR, a.c_str());
    if (*id < 0) {
      *error = "robot '" + name + "' lacks drive servo '" + a + "' (docs/CONVENTIONS.md)";
      return false;
    }
    return true;
  };
  if (!actuator("x", &s.servo_x) || !actuator("y", &s.servo_y) ||
      !actuator("yaw", &s.servo_yaw)) {
    return false;
  }
  const int left = mj_name2id(m, mjOBJ_SITE, (name + "_left_wheel_contact").c_str());
  const int right = mj_name2id(m, mjOBJ_SITE, (name + "_right_wheel_contact").c_str());
  if (left < 0 || right < 0) {
    *error = "robot '" + name + "' lacks site '" + name +
             (left < 0 ? "_left_wheel_contact'" : "_right_wheel_contact'") +
             " (the wheels' contact lines give the track)";
    return false;
  }
  const mjtNum* a = m->site_pos + 3 * left;
  const mjtNum* b = m->site_pos + 3 * right;
  s.track = std::hypot(a[0] - b[0], a[1] - b[1]);
  if (!(s.track > 0)) {
    *error = "robot '" + name + "': its wheel contact sites coincide (track 0)";
    return false;
  }
  *out = s;
  return true;
}

void SetDriveTargets(const mjModel* m, mjData* d, const DriveSpec& drive, double left,
                     double right) {
  const double v = 0.5 * (left + right);
  const double w = (right - left) / drive.track;
  const double heading = d->qpos[drive.qpos_adr + 2] + 0.5 * w * m->opt.timestep;
  d->ctrl[drive.servo_x] = v * std::cos(heading);
  d->ctrl[drive.servo_y] = v * std::sin(heading);
  d->ctrl[drive.servo_yaw] = w;
}

}  // namespace forager
