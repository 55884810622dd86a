// Counter-based randomness for campaigns: Random123's Philox4x32-10 keyed by the campaign seed,
// with the counter made of (run index, stream, block). A run's draws depend only on
// (seed, run index, stream), never on which thread ran it or in what order, so a campaign is
// bit-identical for any thread count or split across machines.
#pragma once

#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <cstdint>

namespace vtolkit::app {

class RandomStream {
 public:
  /// The stream starts at block `first_block` (one block: two 64-bit draws, one normal()).
  RandomStream(std::uint64_t seed, std::uint64_t run, std::uint32_t stream, std::uint32_t first_block = 0) noexcept {
    key_ = {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
    ctr_ = {{static_cast<std::uint32_t>(run), static_cast<std::uint32_t>(run >> 32), stream, first_block}};
  }

  /// Uniform in (0, 1].
  double uniform() noexcept {
    const std::uint64_t u = next64();
    return r123::u01<double>(u);
  }
  /// Uniform in (lo, hi].
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller on two 64-bit draws; the second value is discarded so that each
  /// draw consumes a fixed amount of the stream).
  double normal() noexcept {
    const std::uint64_t a = next64(), b = next64();
    return r123::boxmuller(a, b).x;
  }

 private:
  std::uint64_t next64() noexcept {
    if (used_ == 2) {
      block_ = philox_(ctr_, key_);
      ++ctr_.v[3];
      used_ = 0;
    }
    const std::uint64_t lo = block_.v[2 * used_], hi = block_.v[2 * used_ + 1];
    ++used_;
    return lo | (hi << 32);
  }
  r123::Philox4x32 philox_;
  r123::Philox4x32::key_type key_;
  r123::Philox4x32::ctr_type ctr_;
  r123::Philox4x32::ctr_type block_{};
  int used_ = 2;
};

}  // namespace vtolkit::app
