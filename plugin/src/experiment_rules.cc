#include "forager/experiment_rules.h"

#include <cmath>
#include <sstream>

namespace forager {
namespace {

const char* const kRuleKeys[] = {
    "forager_pucks_to_forage", "forager_pucks_total",      "forager_pucks_at_source",
    "forager_source_radius",   "forager_refill_clearance", "forager_nest_radius",
    "forager_rest_speed",      "forager_deposit_rest",     "forager_return_after",
    "forager_stuck_at_wall",   "forager_nest_clear_after", "forager_beacon_speed",
    "forager_gripper_zone",    "forager_proximity_reach",  "forager_refill_ring",
};

bool Count(const std::string& key, const mjtNum* v, int n, int* out, std::string* why) {
  if (n != 1 || !(v[0] >= 1) || !(v[0] <= 1e6) || v[0] != std::floor(v[0])) {
    *why = key + ": expected one whole number from 1 to 1000000";
    return false;
  }
  *out = static_cast<int>(v[0]);
  return true;
}

// One finite number in [lo, hi] (lo excluded when `open_lo`), in `unit`.
bool Number(const std::string& key, const mjtNum* v, int n, double lo, bool open_lo, double hi,
            const char* unit, double* out, std::string* why) {
  if (n != 1 || !std::isfinite(v[0]) || v[0] < lo || (open_lo && v[0] == lo) || v[0] > hi) {
    std::ostringstream msg;
    msg << key << ": expected one number of " << unit << (open_lo ? " > " : " >= ") << lo
        << " and <= " << hi;
    *why = msg.str();
    return false;
  }
  *out = v[0];
  return true;
}

}  // namespace

const char* const* RuleKeys(int* count) {
  *count = static_cast<int>(sizeof(kRuleKeys) / sizeof(kRuleKeys[0]));
  return kRuleKeys;
}

bool ReadRuleKey(const std::string& key, const mjtNum* v, int n, ExperimentRules* r, bool* known,
                 std::string* why) {
  *known = true;
  if (key == "forager_pucks_to_forage") return Count(key, v, n, &r->pucks_to_forage, why);
  if (key == "forager_pucks_total") return Count(key, v, n, &r->pucks_total, why);
  if (key == "forager_pucks_at_source") return Count(key, v, n, &r->pucks_at_source, why);
  if (key == "forager_source_radius") {
    return Number(key, v, n, 0, true, 100, "metres", &r->source_radius, why);
  }
  if (key == "forager_refill_clearance") {
    return Number(key, v, n, 0, false, 10, "metres", &r->refill_clearance, why);
  }
  if (key == "forager_nest_radius") {
    return Number(key, v, n, 0, true, 100, "metres", &r->nest_radius, why);
  }
  if (key == "forager_rest_speed") {
    return Number(key, v, n, 0, true, 10, "m/s", &r->rest_speed, why);
  }
  if (key == "forager_deposit_rest") {
    return Number(key, v, n, 0, false, 3600, "seconds", &r->deposit_rest, why);
  }
  if (key == "forager_return_after") {
    return Number(key, v, n, 0, true, 1e6, "seconds", &r->return_after, why);
  }
  if (key == "forager_stuck_at_wall") {
    return Number(key, v, n, 0, false, 10, "metres", &r->stuck_at_wall, why);
  }
  if (key == "forager_nest_clear_after") {
    return Number(key, v, n, 0, false, 1e6, "seconds (0: deposited pucks stay)",
                  &r->nest_clear_after, why);
  }
  if (key == "forager_beacon_speed") {
    return Number(key, v, n, 0, true, 10, "m/s", &r->beacon_speed, why);
  }
  if (key == "forager_proximity_reach") {
    return Number(key, v, n, 0, true, 10, "metres", &r->proximity_reach, why);
  }
  if (key == "forager_refill_ring") {
    if (n != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || v[0] < 0 || v[1] > 100 ||
        !(v[0] < v[1] || (v[0] == 0 && v[1] == 0))) {
      *why = key +
             ": expected 2 numbers of metres: inner < outer (or 0 0: the first pucks' "
             "places)";
      return false;
    }
    r->refill_ring_inner = v[0];
    r->refill_ring_outer = v[1];
    return true;
  }
  if (key == "forager_gripper_zone") {
    if (n != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
        !(v[0] < v[1]) || !(v[2] > 0)) {
      *why = key + ": expected 3 numbers of metres: x_from < x_to, half_width > 0";
      return false;
    }
    r->gripper_from = v[0];
    r->gripper_to = v[1];
    r->gripper_half_width = v[2];
    return true;
  }
  *known = false;
  return false;
}

}  // namespace forager
