// The beacon commands of thesis 5.3.1.2 and their keys: the one definition used by the live
// viewer, the operator timeline files and the scripted operator.
//
//   beacon 0: w forwards, a left, s backwards, d right, q stop
//   beacon 1: i forwards, j left, k backwards, l right, o stop
//
// A command is latched: the beacon keeps doing it until the next command for that beacon.
#ifndef FORAGER_BEACON_KEYS_H_
#define FORAGER_BEACON_KEYS_H_

#include <optional>

namespace forager {

enum class BeaconMove { kStop = 0, kForwards, kLeft, kBackwards, kRight };

struct BeaconKey {
  int beacon;  // 0 .. the number of beacons - 1 (keys exist for 0 and 1 only)
  BeaconMove move;
};

// The key for (beacon, move), e.g. (1, kLeft) -> 'j'. Beacons beyond 1 have no key.
inline std::optional<char> KeyFor(int beacon, BeaconMove move) {
  static const char kKeys[2][5] = {{'q', 'w', 'a', 's', 'd'}, {'o', 'i', 'j', 'k', 'l'}};
  if (beacon < 0 || beacon > 1) return std::nullopt;
  return kKeys[beacon][static_cast<int>(move)];
}

// The (beacon, move) of a key, or nothing for a key that moves no beacon. Case-insensitive.
inline std::optional<BeaconKey> ParseBeaconKey(char key) {
  if (key >= 'A' && key <= 'Z') key = static_cast<char>(key - 'A' + 'a');
  for (int b = 0; b < 2; ++b) {
    for (int mv = 0; mv < 5; ++mv) {
      if (KeyFor(b, static_cast<BeaconMove>(mv)) == key) {
        return BeaconKey{b, static_cast<BeaconMove>(mv)};
      }
    }
  }
  return std::nullopt;
}

inline const char* BeaconMoveName(BeaconMove move) {
  switch (move) {
    case BeaconMove::kStop:
      return "stop";
    case BeaconMove::kForwards:
      return "forwards";
    case BeaconMove::kLeft:
      return "left";
    case BeaconMove::kBackwards:
      return "backwards";
    case BeaconMove::kRight:
      return "right";
  }
  return "?";
}

}  // namespace forager

#endif  // FORAGER_BEACON_KEYS_H_
