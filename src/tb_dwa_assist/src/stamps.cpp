#include "tb_dwa_assist/stamps.hpp"

namespace tb_dwa_assist {

StampOrder stampOrder(std::int64_t stamp_ns, std::optional<std::int64_t> last_ns, std::int64_t now_ns) {
  if (!last_ns || stamp_ns >= *last_ns) return StampOrder::kNew;
  return *last_ns - now_ns <= 1'000'000'000 ? StampOrder::kLate : StampOrder::kClockBack;
}

}  // namespace tb_dwa_assist
