#include "fw_stream.hpp"

namespace vtolkit::fw {

void configure(std::int32_t id, const float* p) noexcept {
  switch (id) {
#define VTOLKIT_FW_CASE(name, law, vc) \
  case id_##name: vtk_fw_configure_##name(p); break;
    VTOLKIT_FW_ALL(VTOLKIT_FW_CASE)
#undef VTOLKIT_FW_CASE
    default: break;
  }
}

void reset(std::int32_t id, const float* s) noexcept {
  switch (id) {
#define VTOLKIT_FW_CASE(name, law, vc) \
  case id_##name: vtk_fw_reset_##name(s); break;
    VTOLKIT_FW_ALL(VTOLKIT_FW_CASE)
#undef VTOLKIT_FW_CASE
    default: break;
  }
}

bool update(std::int32_t id, const float* s, float dt, float* out) noexcept {
  switch (id) {
#define VTOLKIT_FW_CASE(name, law, vc) \
  case id_##name: return vtk_fw_update_##name(s, dt, out);
    VTOLKIT_FW_ALL(VTOLKIT_FW_CASE)
#undef VTOLKIT_FW_CASE
    default: return false;
  }
}

bool is_cascade6(std::int32_t id) noexcept { return id >= id_cascade6_conventional_plain && id < controller_count; }

const char* controller_name(std::int32_t id) noexcept {
  switch (id) {
#define VTOLKIT_FW_CASE(name, law, vc) \
  case id_##name: return #name;
    VTOLKIT_FW_ALL(VTOLKIT_FW_CASE)
#undef VTOLKIT_FW_CASE
    default: return "?";
  }
}

int run_stream(const StreamIo& io) noexcept {
  for (;;) {
    std::int32_t op = 0, id = 0;
    if (!io.read(io.ctx, &op, sizeof op)) return 1;
    if (op == op_end) return 0;
    if (!io.read(io.ctx, &id, sizeof id)) return 1;
    if (id < 0 || id >= controller_count) return 2;
    if (op == op_configure) {
      float p[kParamWords];
      if (!io.read(io.ctx, p, sizeof p)) return 1;
      configure(id, p);
    } else if (op == op_reset) {
      float s[kStateWords];
      if (!io.read(io.ctx, s, sizeof s)) return 1;
      reset(id, s);
    } else if (op == op_update) {
      float dt = 0, s[kStateWords], out[kOutputWords] = {0, 0, 0, 0};
      if (!io.read(io.ctx, &dt, sizeof dt) || !io.read(io.ctx, s, sizeof s)) return 1;
      std::uint32_t insns = 0, stack = 0;
      io.measure_begin();
      const bool ok = update(id, s, dt, out);
      io.measure_end(&insns, &stack);
      std::uint32_t reply[kReplyWords];
      reply[0] = ok ? 1u : 0u;
      static_assert(sizeof(float) == sizeof(std::uint32_t));
      for (int i = 0; i < kOutputWords; ++i) __builtin_memcpy(&reply[1 + i], &out[i], sizeof(float));
      reply[1 + kOutputWords] = insns;
      reply[2 + kOutputWords] = stack;
      if (!io.write(io.ctx, reply, sizeof reply)) return 1;
    } else {
      return 2;
    }
  }
}

}  // namespace vtolkit::fw
