// Where a message's stamp stands against the last accepted one and the clock: tb_common.stamps' rule (without its
// check ahead of the clock) for the C++ node.
#pragma once

#include <cstdint>
#include <optional>

namespace tb_dwa_assist {

enum class StampOrder : std::uint8_t {
  kNew,        // not older than the last one
  kLate,       // older, and the clock did not go back: an out-of-order message, to drop
  kClockBack,  // older, and the last one is more than 1 s ahead of the clock: a restarted simulator, start over
};

StampOrder stampOrder(std::int64_t stamp_ns, std::optional<std::int64_t> last_ns, std::int64_t now_ns);

}  // namespace tb_dwa_assist
