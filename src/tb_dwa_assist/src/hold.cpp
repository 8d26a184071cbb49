#include "tb_dwa_assist/hold.hpp"

#include <cmath>
#include <cstdio>

namespace tb_dwa_assist {

std::optional<Hold> holdOf(const Overrides& o, double teleop_timeout) {
  if (o.estop) return Hold{"held: e-stop pressed (publish false on e_stop to release)", {}};
  if (!o.teleop || o.teleop_age > teleop_timeout) return std::nullopt;
  if (!std::isfinite(o.teleop->v) || !std::isfinite(o.teleop->w))
    return Hold{"held: teleop sent a non-finite command; standing still", {}};
  char text[120];
  std::snprintf(text, sizeof text, "held: teleop drives (%.2f m/s, %.2f rad/s) for %.1f s more", o.teleop->v,
                o.teleop->w, teleop_timeout - o.teleop_age);
  return Hold{text, *o.teleop};
}

bool PersonInputs::estop(bool pressed) {
  const bool changed = pressed != estop_;
  estop_ = pressed;
  return changed;
}

bool PersonInputs::teleop(const Velocity& cmd, double wall) {
  const bool first = !teleop_;
  teleop_ = cmd;
  teleop_wall_ = wall;
  return first;
}

}  // namespace tb_dwa_assist
