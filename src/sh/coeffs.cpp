// SPDX-License-Identifier: MIT
#include "sh/coeffs.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace shbake::sh {

int degree_of_index(int i) noexcept {
  int l = static_cast<int>(std::sqrt(static_cast<double>(i)));
  while (l * l > i) --l;
  while ((l + 1) * (l + 1) <= i) ++l;
  return l;
}

int overflow_exponent(std::span<const double> values, double limit) noexcept {
  double largest = 0.0;
  for (double v : values) largest = std::fmax(largest, std::fabs(v));
  if (largest <= limit) return 0;
  int e = 0;
  std::frexp(largest, &e);
  return e;
}

void scale_by_power_of_two(std::span<double> values, int e) noexcept {
  for (double& v : values) v = std::ldexp(v, e);
}

ShCoeffs::ShCoeffs(int lmax, int channels) : ShCoeffs(lmax, channels, unwritten) {
  std::fill(values_.begin(), values_.end(), 0.0);
}

ShCoeffs::ShCoeffs(int lmax, int channels, Unwritten) : lmax_(lmax), channels_(channels) {
  if (lmax < 0 || lmax > kMaxLmax) {
    throw Error(ErrorKind::invalid_argument,
                "lmax " + std::to_string(lmax) + " is out of range (expected 0.." +
                    std::to_string(kMaxLmax) + ")");
  }
  if (channels < 1) {
    throw Error(ErrorKind::invalid_argument,
                "channel count " + std::to_string(channels) + " must be at least 1");
  }
  values_.resize(static_cast<std::size_t>(num_coeffs(lmax)) * static_cast<std::size_t>(channels));
}

}  // namespace shbake::sh
