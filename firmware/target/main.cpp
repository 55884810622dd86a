// The Cortex-M4F test image (docs/firmware.md). Command line (semihosting): IN OUT — the command
// stream to read and the reply stream to write (files for the host vs target check, FIFOs for
// processor in the loop). Each UPDATE is measured: executed instructions from SysTick under QEMU's
// -icount (calibrated here against a block of known length), and the stack the call used (the
// region below the stack pointer is painted before, the lowest overwritten word found after).
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "fw_stream.hpp"

extern "C" int main();

namespace {

// SysTick (ARMv7-M): a 24-bit down-counter clocked by the CPU clock.
volatile std::uint32_t& kSystCsr = *reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
volatile std::uint32_t& kSystRvr = *reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
volatile std::uint32_t& kSystCvr = *reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);

constexpr std::uint32_t kPaint = 0xC0FFEE55u;
constexpr int kPaintWords = 2048;  // 8 KiB below the caller's stack pointer (stack is 16 KiB)

std::uint32_t g_start_ticks = 0;
std::uint32_t* g_sp = nullptr;
std::uint32_t g_overhead_ticks = 0;
std::uint32_t g_ticks_per_kinsn = 0;  // SysTick ticks per 1000 instructions (calibration)

__attribute__((noinline)) void measure_begin() {
  std::uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  g_sp = sp;
  for (std::uint32_t* p = sp - kPaintWords; p < sp; ++p) *p = kPaint;
  g_start_ticks = kSystCvr;
}

std::uint32_t elapsed_ticks() {
  const std::uint32_t now = kSystCvr;
  return (g_start_ticks - now) & 0x00FFFFFFu;
}

__attribute__((noinline)) void measure_end(std::uint32_t* instructions, std::uint32_t* stack_bytes) {
  const std::uint32_t ticks = elapsed_ticks();
  const std::uint32_t net = ticks > g_overhead_ticks ? ticks - g_overhead_ticks : 0;
  *instructions = g_ticks_per_kinsn ? static_cast<std::uint32_t>(
                                          (std::uint64_t(net) * 1000u + g_ticks_per_kinsn / 2) / g_ticks_per_kinsn)
                                    : 0;
  std::uint32_t* p = g_sp - kPaintWords;
  while (p < g_sp && *p == kPaint) ++p;
  *stack_bytes = static_cast<std::uint32_t>(g_sp - p) * 4u;
}

__attribute__((noinline)) void thousand_instructions() {
  // 1000 single instructions (no branches): the calibration block
  __asm volatile(".rept 1000\n\tnop\n\t.endr" ::: "memory");
}

void calibrate() {
  kSystRvr = 0x00FFFFFFu;
  kSystCvr = 0;
  kSystCsr = 0x5u;  // enable, processor clock, no interrupt
  std::uint32_t dummy_i, dummy_s;
  g_overhead_ticks = 0;
  g_ticks_per_kinsn = 0;
  // empty region: the cost of begin/end themselves
  measure_begin();
  g_overhead_ticks = elapsed_ticks();
  measure_begin();
  thousand_instructions();
  const std::uint32_t with_block = elapsed_ticks();
  // call + return of the block add 2 instructions (bl, bx lr)
  g_ticks_per_kinsn = (with_block - g_overhead_ticks) * 1000u / 1002u;
  measure_end(&dummy_i, &dummy_s);
  std::printf("fw: SysTick calibration: %lu ticks per 1000 instructions, %lu ticks overhead\n",
              static_cast<unsigned long>(g_ticks_per_kinsn), static_cast<unsigned long>(g_overhead_ticks));
}

bool file_read(void* ctx, void* dst, std::size_t n) { return std::fread(dst, 1, n, static_cast<std::FILE*>(ctx)) == n; }

// The reply file is a pipe in processor-in-the-loop mode: flush every reply.
std::FILE* g_out = nullptr;
bool file_write(void*, const void* src, std::size_t n) {
  return std::fwrite(src, 1, n, g_out) == n && std::fflush(g_out) == 0;
}

// Semihosting SYS_GET_CMDLINE (0x15): the -semihosting-config arg=... words joined by spaces.
bool command_line(char* buf, std::size_t size) {
  struct {
    char* buf;
    std::uint32_t size;
  } block{buf, static_cast<std::uint32_t>(size)};
  register std::uint32_t r0 __asm("r0") = 0x15;
  register void* r1 __asm("r1") = &block;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0 == 0;
}

}  // namespace

int main() {
  static char cmdline[512];
  if (!command_line(cmdline, sizeof cmdline)) {
    std::printf("fw: no semihosting command line\n");
    return 2;
  }
  char* argv[4] = {nullptr, nullptr, nullptr, nullptr};
  int argc = 0;
  for (char* tok = std::strtok(cmdline, " "); tok && argc < 4; tok = std::strtok(nullptr, " ")) argv[argc++] = tok;
  if (argc != 3) {
    std::printf("fw: usage: fw_image IN OUT (got %d words)\n", argc);
    return 2;
  }
  calibrate();
  std::FILE* in = std::fopen(argv[1], "rb");
  if (!in) {
    std::printf("fw: cannot open %s\n", argv[1]);
    return 2;
  }
  g_out = std::fopen(argv[2], "wb");
  if (!g_out) {
    std::printf("fw: cannot open %s\n", argv[2]);
    return 2;
  }
  static char inbuf[4096];
  std::setvbuf(in, inbuf, _IOFBF, sizeof inbuf);
  const vtolkit::fw::StreamIo io{file_read, file_write, in, measure_begin, measure_end};
  const int status = vtolkit::fw::run_stream(io);
  std::fclose(in);
  std::fclose(g_out);
  std::printf("fw: stream status %d\n", status);
  return status;
}
