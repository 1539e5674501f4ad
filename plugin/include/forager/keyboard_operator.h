// The live viewer's beacon operator: the human at the keyboard (thesis 3.2, keyboardPublisher ->
// beaconControl; 5.3.1.2).
//
// Key presses and releases arrive from the window's callbacks at any wall-clock moment; they
// are only queued. The World calls Update() at each control tick, and that is where the queued
// keys take effect: every queued press becomes the beacon command of beacon_keys.h, exactly as
// the timeline operator (operator.h) turns a recorded press into one. Every applied key event is
// reported with the sim time of that tick, so a recording of them (FormatTimelineRow) replayed
// with `forager run --operator timeline:FILE` applies each key at the same tick: wall-clock time
// never reaches the simulation.
//
// An optional inner operator (scripted, or a timeline) runs first at each tick; its commands are
// reported as presses of their keys too, so a recording holds every command any operator gave.
#ifndef FORAGER_KEYBOARD_OPERATOR_H_
#define FORAGER_KEYBOARD_OPERATOR_H_

#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "forager/beacon_keys.h"
#include "forager/operator.h"
#include "forager/world.h"

namespace forager {

// One timeline row, "time_s,key,action", without a newline. The time is printed with nine
// decimals: far finer than the World's tick tolerance (1e-9 s after rounding to 5e-10), so a
// replay applies the key at the very tick it was recorded at.
std::string FormatTimelineRow(const KeyEvent& e);

// Writes a timeline file as it is recorded: header first, then one flushed row per key event.
class TimelineRecorder {
 public:
  // Opens (truncates) `path` and writes the header. Returns nullptr with a message on failure.
  static std::unique_ptr<TimelineRecorder> Open(const std::string& path, std::string* error);
  ~TimelineRecorder();
  TimelineRecorder(const TimelineRecorder&) = delete;
  TimelineRecorder& operator=(const TimelineRecorder&) = delete;

  void Write(const KeyEvent& e);
  // A comment line ("# ..."), which ParseTimeline skips.
  void Comment(const std::string& text);
  int rows() const { return rows_; }

 private:
  explicit TimelineRecorder(FILE* f) : file_(f) {}
  FILE* file_;
  int rows_ = 0;
};

class KeyboardOperator : public BeaconOperator {
 public:
  // Called once per applied key event (at the tick, with the tick's sim time); `command` is the
  // beacon command a press gave, or null for a release; `keyboard` is false for the inner
  // operator's commands.
  using AppliedHook =
      std::function<void(const KeyEvent& event, const BeaconKey* command, bool keyboard)>;
  // Called at every control tick with the World's view, before any key is applied.
  using TickHook = std::function<void(const WorldView& view)>;

  // `inner` (may be null) runs before the keyboard at each tick.
  explicit KeyboardOperator(std::unique_ptr<BeaconOperator> inner = nullptr)
      : inner_(std::move(inner)) {}

  // Queues a key event. Returns false (and queues nothing) for a key that moves no beacon.
  // Thread-safe with respect to Update().
  bool Press(char key) { return Queue(key, true); }
  bool Release(char key) { return Queue(key, false); }
  // Key events queued and not yet applied.
  int pending() const;

  void SetAppliedHook(AppliedHook hook) { applied_ = std::move(hook); }
  void SetTickHook(TickHook hook) { tick_ = std::move(hook); }

  // The command each beacon was last given by this operator (kStop before any), and its count.
  BeaconMove latched(int beacon) const;
  int beacons_known() const { return static_cast<int>(latched_.size()); }

  void Update(const WorldView& view, std::vector<BeaconKey>* out) override;
  // The inner operator's decisions (the keyboard's own are its key events, in the timeline).
  void TakeNotes(std::vector<OperatorNote>* out) override {
    if (inner_) inner_->TakeNotes(out);
  }
  std::string Parameters() const override { return inner_ ? inner_->Parameters() : ""; }

 private:
  bool Queue(char key, bool press);
  void Latch(const BeaconKey& k);

  std::unique_ptr<BeaconOperator> inner_;
  mutable std::mutex mu_;
  std::vector<KeyEvent> queue_;  // time_s unused until applied
  std::vector<BeaconMove> latched_;
  AppliedHook applied_;
  TickHook tick_;
};

}  // namespace forager

#endif  // FORAGER_KEYBOARD_OPERATOR_H_
