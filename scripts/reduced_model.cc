// What a model without the parked pucks' joints would change (docs/performance.md, "What is
// left of physics"): steps FULL and REDUCED (the same scene with the planar joints of every
// puck from the K-th on deleted, written by scripts/reduced_model.sh) with the same random
// forces on the robots' and beacons' planar dofs, compares every joint the reduced model has
// bit for bit after each step (as compiled, then with the solver's scale matched), then times
// an idle step of each, alternating.
//
//   reduced_model FULL.xml REDUCED.xml STEPS ROUNDS
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

namespace {

void Quiet(const char* msg) { std::fprintf(stderr, "MuJoCo: %s\n", msg); }

// Microseconds of the fastest of five stretches of `steps` steps from the model's first state.
double IdleStepUs(const mjModel* m, int steps) {
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 100; ++i) mj_step(m, d);
  double best = 1e300;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) mj_step(m, d);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, us / steps);
  }
  mj_deleteData(d);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s FULL.xml REDUCED.xml STEPS ROUNDS\n", argv[0]);
    return 2;
  }
  mju_user_error = Quiet;
  char error[1000] = "";
  mjModel* full = mj_loadXML(argv[1], nullptr, error, sizeof(error));
  if (!full) return std::fprintf(stderr, "%s: %s\n", argv[1], error), 2;
  mjModel* reduced = mj_loadXML(argv[2], nullptr, error, sizeof(error));
  if (!reduced) return std::fprintf(stderr, "%s: %s\n", argv[2], error), 2;
  const int steps = std::atoi(argv[3]), rounds = std::atoi(argv[4]);

  // Each joint of the reduced model and the same joint of the full one: qpos and dof addresses.
  std::vector<std::pair<int, int>> qpos, dof;
  std::vector<std::pair<int, int>> driven;  // robots' and beacons' dofs
  for (int j = 0; j < reduced->njnt; ++j) {
    const char* name = mj_id2name(reduced, mjOBJ_JOINT, j);
    const int k = mj_name2id(full, mjOBJ_JOINT, name);
    if (k < 0) return std::fprintf(stderr, "joint %s is not in %s\n", name, argv[1]), 2;
    qpos.push_back({full->jnt_qposadr[k], reduced->jnt_qposadr[j]});
    dof.push_back({full->jnt_dofadr[k], reduced->jnt_dofadr[j]});
    if (std::strncmp(name, "puck_", 5) != 0) driven.push_back(dof.back());
  }
  std::printf("dofs: full %d, reduced %d\n", full->nv, reduced->nv);

  // As compiled, and with the reduced model's mean inertia set so that meaninertia * nv equals
  // the full model's: MuJoCo's solver scales its cost and gradient by 1 / (meaninertia * nv)
  // before comparing them with its tolerances.
  const double compiled_inertia = reduced->stat.meaninertia;
  for (int matched = 0; matched < 2; ++matched) {
    if (matched) {
      const double target = full->stat.meaninertia * full->nv;
      double x = target / reduced->nv;
      for (int k = 0; k < 64 && x * reduced->nv != target; ++k) {
        x = std::nextafter(x, x * reduced->nv < target ? 1e300 : -1e300);
      }
      reduced->stat.meaninertia = x;
      std::printf("meaninertia * nv matched (%s): ", x * reduced->nv == target ? "exactly" : "nearly");
    } else {
      std::printf("as compiled (meaninertia %.6g, full %.6g): ", compiled_inertia,
                  full->stat.meaninertia);
    }
    mjData* a = mj_makeData(full);
    mjData* b = mj_makeData(reduced);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> force(0, 0.3);
    int most_contacts = 0, parted = -1;
    for (int s = 0; s < steps && parted < 0; ++s) {
      for (const auto& [fa, fb] : driven) a->qfrc_applied[fa] = b->qfrc_applied[fb] = force(rng);
      mj_step(full, a);
      mj_step(reduced, b);
      most_contacts = std::max(most_contacts, b->ncon);
      for (const auto& [qa, qb] : qpos) {
        if (std::memcmp(&a->qpos[qa], &b->qpos[qb], sizeof(mjtNum)) != 0) {
          std::printf("parted at step %d (qpos %d): %.17g against %.17g, %d contacts\n", s, qa,
                      a->qpos[qa], b->qpos[qb], b->ncon);
          parted = s;
          break;
        }
      }
    }
    if (parted < 0) std::printf("identical over %d steps (up to %d contacts)\n", steps, most_contacts);
    mj_deleteData(a);
    mj_deleteData(b);
  }

  const int idle_steps = std::max(1, 400000 / full->nv);
  for (int r = 0; r < rounds; ++r) {
    const double f = IdleStepUs(full, idle_steps), g = IdleStepUs(reduced, idle_steps);
    std::printf("idle step: full %.1f us, reduced %.1f us, ratio %.2f\n", f, g, g / f);
  }
  mj_deleteModel(full);
  mj_deleteModel(reduced);
  return 0;
}
