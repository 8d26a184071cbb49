// Who drives, the DQN or the DWA: the paper's takeover rule (§3.4) and our hand-back rule.
#pragma once

#include <cstdint>
#include <string>

namespace tb_dwa_assist {

// When the DWA hands control back. The paper says only when it takes over (closest return <= 0.17 m, checked every
// step); handing back on the first scan above that lets the DQN drive straight back in, and a noisy minimum
// crosses 0.17 m back and forth while the robot stands still.
struct HandBack {
  double margin = 0.05;  // m: hand back once the closest return is beyond takeover distance + margin ...
  int scans = 2;         // ... for this many consecutive scans
  int max_steps = 50;    // after this many DWA steps, hand back on the paper's rule alone (0: never)
};

class Takeover {
 public:
  // Throws std::invalid_argument for a negative distance or margin, or scans < 1.
  explicit Takeover(double distance, HandBack hand_back = {});
  struct Decision {
    bool dwa = false;           // the DWA drives this step
    bool new_takeover = false;  // the DQN drove the step before
  };
  Decision update(double closest);
  // Why the DWA drives (ArbiterState.reason): the closest return within the distance, or not yet clear for long
  // enough to hand back.
  std::string reason(double closest, const Decision& decision) const;
  void reset();
  // Its whole state, to continue from a checkpoint.
  struct State {
    bool in_charge = false;
    int steps = 0, clear = 0;
    std::uint32_t takeovers = 0;
  };
  State state() const { return {in_charge_, steps_, clear_, takeovers_}; }
  void restore(const State& s);
  bool dwaInCharge() const { return in_charge_; }
  std::uint32_t takeovers() const { return takeovers_; }
  double distance() const { return distance_; }
  const HandBack& handBack() const { return hand_back_; }

 private:
  double distance_;
  HandBack hand_back_;
  bool in_charge_ = false;
  int steps_ = 0;  // DWA steps in the takeover in progress
  int clear_ = 0;  // consecutive scans beyond the release distance
  std::uint32_t takeovers_ = 0;
};

}  // namespace tb_dwa_assist
