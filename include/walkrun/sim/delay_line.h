#pragma once
/// @file
/// A fixed delay of k samples (issue 18, item 4: `walkrun simulate --delay S`, k = S / control period): what goes in
/// at push n comes out at push n + k.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace walkrun {

/// A delay line of `delay` samples of T. push(x_n) returns x_{n − delay}, and x_0 while n < delay (before the delay
/// has elapsed the oldest sample is all there is). A ring of delay + 1 samples: no allocation after the first
/// delay + 1 pushes.
template <class T>
class DelayLine {
 public:
  /// @param delay k ≥ 0 (samples); 0 passes every sample straight through
  /// @throws std::invalid_argument for a delay whose ring (delay + 1 samples) would not fit in a std::vector
  explicit DelayLine(std::size_t delay) : delay_(delay) {
    if (delay >= std::vector<T>().max_size())
      throw std::invalid_argument("DelayLine: expected a delay below " + std::to_string(std::vector<T>().max_size()) +
                                  " samples, got " + std::to_string(delay));
  }
  /// Stores x_n (n = the number of earlier pushes) and returns x_{max(n − delay, 0)}; the reference stays valid
  /// until the next push.
  const T& push(T x) {
    // x_n goes into slot n mod (delay + 1); x_{n − delay} is in slot (n − delay) mod (delay + 1) = (n + 1) mod
    // (delay + 1), the one written longest ago — x_0 in slot 0 while the ring fills (n ≤ delay).
    const std::size_t n = pushes_++, size = delay_ + 1;
    if (n < size) {
      ring_.push_back(std::move(x));
      return ring_.front();
    }
    ring_[n % size] = std::move(x);
    return ring_[(n + 1) % size];
  }

 private:
  std::size_t delay_;
  std::size_t pushes_ = 0;  ///< n, the samples pushed so far
  std::vector<T> ring_;
};

}  // namespace walkrun
