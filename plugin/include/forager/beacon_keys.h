// The beacon commands of thesis 5.3.1.2 and their keys: the one definition used by the live
// viewer, the operator timeline files and the scripted operator.
//
//   beacon 0: w forwards, a left, s backwards, d right, q stop
//   beacon 1: i forwards, j left, k backwards, l right, o stop
//   beacon 2: the numeric keypad's 8 forwards, 4 left, 2 backwards, 6 right, 5 stop; in a
//             timeline the characters 8 4 2 6 5
//   beacon 3: the arrow keys up forwards, left, down backwards, right, and End stop; in a
//             timeline the characters ^ < _ > .
//
// Beacons beyond 3 have no keys: the viewer refuses to record a session that commands one
// (forager_viewer), since its timeline could not replay it.
//
// A command is latched: the beacon keeps doing it until the next command for that beacon.
#ifndef FORAGER_BEACON_KEYS_H_
#define FORAGER_BEACON_KEYS_H_

#include <optional>
#include <string>

namespace forager {

enum class BeaconMove { kStop = 0, kForwards, kLeft, kBackwards, kRight };

inline constexpr int kKeyedBeacons = 4;  // beacons 0 .. 3 have keys

struct BeaconKey {
  int beacon;  // 0 .. the number of beacons - 1 (keys exist for 0 .. kKeyedBeacons - 1)
  BeaconMove move;
};

// The key for (beacon, move), e.g. (1, kLeft) -> 'j'. Beacons beyond 3 have no key.
inline std::optional<char> KeyFor(int beacon, BeaconMove move) {
  static const char kKeys[kKeyedBeacons][5] = {{'q', 'w', 'a', 's', 'd'},
                                               {'o', 'i', 'j', 'k', 'l'},
                                               {'5', '8', '4', '2', '6'},
                                               {'.', '^', '<', '_', '>'}};
  if (beacon < 0 || beacon >= kKeyedBeacons) return std::nullopt;
  return kKeys[beacon][static_cast<int>(move)];
}

// The (beacon, move) of a key, or nothing for a key that moves no beacon. Case-insensitive.
inline std::optional<BeaconKey> ParseBeaconKey(char key) {
  if (key >= 'A' && key <= 'Z') key = static_cast<char>(key - 'A' + 'a');
  for (int b = 0; b < kKeyedBeacons; ++b) {
    for (int mv = 0; mv < 5; ++mv) {
      if (KeyFor(b, static_cast<BeaconMove>(mv)) == key) {
        return BeaconKey{b, static_cast<BeaconMove>(mv)};
      }
    }
  }
  return std::nullopt;
}

// What the key of a timeline character is called on the keyboard: "w", "Keypad 8", "Up", ...
inline std::string KeyLabel(char key) {
  static const char* const kArrows[5] = {"End", "Up", "Left", "Down", "Right"};  // by move
  const auto k = ParseBeaconKey(key);
  if (k && k->beacon == 2) return std::string("Keypad ") + key;
  if (k && k->beacon == 3) return kArrows[static_cast<int>(k->move)];
  return std::string(1, key);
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
