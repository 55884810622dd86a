// The command stream both the target image and the host tool execute (docs/firmware.md):
// little-endian 32-bit words,
//   CONFIGURE  1, id, params[kParamWords]          no reply
//   RESET      2, id, state[kStateWords]           no reply
//   UPDATE     3, id, dt, state[kStateWords]       reply: ok, out[kOutputWords], instructions, stack bytes
//   END        0                                   the stream ends (status 0)
// The host vs target check runs one stream file through both; processor-in-the-loop runs it over
// a pair of pipes, the host writing each UPDATE after it integrated the plant over the last period.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fw_controllers.hpp"

namespace vtolkit::fw {

enum Opcode : std::int32_t { op_end = 0, op_configure = 1, op_reset = 2, op_update = 3 };
constexpr int kReplyWords = 1 + kOutputWords + 2;

struct StreamIo {
  /// Read/write exactly n bytes; false at end of input or on an error.
  bool (*read)(void* ctx, void* dst, std::size_t n);
  bool (*write)(void* ctx, const void* src, std::size_t n);
  void* ctx;
  /// Measurement around the update call (target: SysTick + stack paint; host: none).
  void (*measure_begin)();
  void (*measure_end)(std::uint32_t* instructions, std::uint32_t* stack_bytes);
};

/// Status: 0 at END, 1 if the input ended without END, 2 on an unknown opcode or controller id.
int run_stream(const StreamIo& io) noexcept;

void configure(std::int32_t id, const float* params) noexcept;
void reset(std::int32_t id, const float* state) noexcept;
bool update(std::int32_t id, const float* state, float dt, float* out) noexcept;
bool is_cascade6(std::int32_t id) noexcept;
const char* controller_name(std::int32_t id) noexcept;

}  // namespace vtolkit::fw
