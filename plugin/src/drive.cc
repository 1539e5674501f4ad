#include "forager/drive.h"

#include <algorithm>
#include <cmath>

namespace forager {

bool FindDrive(const mjModel* m, const std::string& name, int qpos_adr, int dof_adr,
               DriveSpec* out, std::string* error) {
  DriveSpec s;
  s.qpos_adr = qpos_adr;
  s.dof_adr = dof_adr;
  const std::string key = name + "_drive";
  const int id = mj_name2id(m, mjOBJ_NUMERIC, key.c_str());
  if (id < 0) {
    *error = "robot '" + name + "' lacks its drive: custom numeric '" + key + "' (" +
             kDriveFields + "; docs/CONVENTIONS.md)";
    if (mj_name2id(m, mjOBJ_ACTUATOR, (name + "_drive_x").c_str()) >= 0) {
      *error += "; its actuator '" + name +
                "_drive_x' is the older form of the drive: make the scene again with "
                "models/generate.py";
    }
    return false;
  }
  if (m->numeric_size[id] != kDriveNumbers) {
    *error = "robot '" + name + "': custom numeric '" + key + "' has " +
             std::to_string(m->numeric_size[id]) + " numbers, expected " +
             std::to_string(kDriveNumbers) + " (" + kDriveFields + ")";
    return false;
  }
  const mjtNum* v = m->numeric_data + m->numeric_adr[id];
  for (int k = 0; k < kDriveNumbers; ++k) {
    if (!(v[k] > 0) || !std::isfinite(v[k])) {
      *error = "robot '" + name + "': custom numeric '" + key + "' number " +
               std::to_string(k + 1) + " is " + std::to_string(v[k]) +
               ", expected a positive finite value (" + kDriveFields + ")";
      return false;
    }
  }
  s.kv_linear = v[0];
  s.kv_yaw = v[1];
  s.force_max = v[2];
  s.torque_max = v[3];
  s.speed_max = v[4];
  s.yaw_rate_max = v[5];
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

namespace {

// A MuJoCo velocity actuator's force, term for term as mj_fwdActuation computes it (gain times
// the clamped control plus the affine bias -kv qvel, then the force range).
double Servo(double target, double target_max, double kv, double qvel, double force_max) {
  const double force = kv * std::clamp(target, -target_max, target_max) + -kv * qvel;
  return std::clamp(force, -force_max, force_max);
}

}  // namespace

void ApplyDrive(const mjModel* m, mjData* d, const DriveSpec& drive, double left, double right) {
  const double v = 0.5 * (left + right);
  const double w = (right - left) / drive.track;
  const double heading = d->qpos[drive.qpos_adr + 2] + 0.5 * w * m->opt.timestep;
  const mjtNum* qvel = d->qvel + drive.dof_adr;
  mjtNum* f = d->qfrc_applied + drive.dof_adr;
  f[0] = Servo(v * std::cos(heading), drive.speed_max, drive.kv_linear, qvel[0], drive.force_max);
  f[1] = Servo(v * std::sin(heading), drive.speed_max, drive.kv_linear, qvel[1], drive.force_max);
  f[2] = Servo(w, drive.yaw_rate_max, drive.kv_yaw, qvel[2], drive.torque_max);
}

}  // namespace forager
