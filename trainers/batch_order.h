// Which windows a training step sees: positions [k*B, (k+1)*B) of an endless sequence of seeded
// epoch permutations, so a resumed run sees the batches an uninterrupted one would. With group > 1
// the permutation is of runs of `group` consecutive windows (a window's variants, which a listwise
// loss compares), each kept whole and in order; group 1 permutes single windows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rng.h"

namespace cdas {

class BatchOrder {
 public:
  static constexpr std::uint64_t kStream = 0xBA7C4;

  BatchOrder(std::size_t size, std::uint64_t seed, std::size_t group = 1) : size_(size), seed_(seed), group_(group) {
    if (group_ == 0 || size_ % group_ != 0)
      throw std::invalid_argument("BatchOrder: " + std::to_string(size_) + " windows are not whole groups of " +
                                  std::to_string(group_));
  }

  std::vector<std::size_t> batch(std::int64_t step, int B) {
    std::vector<std::size_t> out;
    for (std::int64_t pos = step * B; pos < (step + 1) * B; ++pos) {
      const std::int64_t epoch = pos / static_cast<std::int64_t>(size_);
      if (epoch != epoch_) permute(epoch);
      const auto in_epoch = static_cast<std::size_t>(pos % static_cast<std::int64_t>(size_));
      out.push_back(perm_[in_epoch / group_] * group_ + in_epoch % group_);
    }
    return out;
  }

 private:
  void permute(std::int64_t epoch) {
    const std::size_t groups = size_ / group_;
    perm_.resize(groups);
    std::iota(perm_.begin(), perm_.end(), 0);
    Rng rng(derive_seed(seed_, {kStream, static_cast<std::uint64_t>(epoch)}));
    shuffle(perm_, rng);
    epoch_ = epoch;
  }
  std::size_t size_;
  std::uint64_t seed_;
  std::size_t group_;
  std::int64_t epoch_ = -1;
  std::vector<std::size_t> perm_;
};

}  // namespace cdas
