#include "tb_dwa_assist/takeover.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tb_dwa_assist {

Takeover::Takeover(double distance, HandBack hand_back) : distance_(distance), hand_back_(hand_back) {
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw std::invalid_argument("takeover: distance: expected a number >= 0, got " + std::to_string(distance));
  if (!(hand_back.margin >= 0.0) || !std::isfinite(hand_back.margin))
    throw std::invalid_argument("takeover: release_margin: expected a number >= 0, got " +
                                std::to_string(hand_back.margin));
  if (hand_back.scans < 1)
    throw std::invalid_argument("takeover: release_scans: expected an integer >= 1, got " +
                                std::to_string(hand_back.scans));
  if (hand_back.max_steps < 0)
    throw std::invalid_argument("takeover: max_assist_steps: expected an integer >= 0, got " +
                                std::to_string(hand_back.max_steps));
}

Takeover::Decision Takeover::update(double closest) {
  Decision d;
  const bool within = closest <= distance_ + 1e-6;  // the scan is float32: 0.17 must count as 0.17
  if (!in_charge_) {
    if (within) {
      in_charge_ = d.new_takeover = true;
      ++takeovers_;
      steps_ = clear_ = 0;
    }
  } else {
    clear_ = closest > distance_ + hand_back_.margin + 1e-6 ? clear_ + 1 : 0;
    const bool long_enough = hand_back_.max_steps > 0 && steps_ >= hand_back_.max_steps && !within;
    if (clear_ >= hand_back_.scans || long_enough) in_charge_ = false;
  }
  if (in_charge_) ++steps_;
  d.dwa = in_charge_;
  return d;
}

std::string Takeover::reason(double closest, const Decision& d) const {
  if (d.new_takeover || closest <= distance_)
    return "closest " + std::to_string(closest) + " <= " + std::to_string(distance_);
  return "handing back once closest > " + std::to_string(distance_ + hand_back_.margin) + " for " +
         std::to_string(hand_back_.scans) + " scans";
}

void Takeover::reset() {
  in_charge_ = false;
  steps_ = clear_ = 0;
}

void Takeover::restore(const State& s) {
  if (s.steps < 0 || s.clear < 0) throw std::invalid_argument("takeover state: steps and clear must be >= 0");
  in_charge_ = s.in_charge;
  steps_ = s.steps;
  clear_ = s.clear;
  takeovers_ = s.takeovers;
}

}  // namespace tb_dwa_assist
