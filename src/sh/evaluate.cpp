// SPDX-License-Identifier: MIT
#include "sh/evaluate.h"

namespace shbake::sh {

void evaluate(const ShCoeffs& c, const Basis& basis, Vec3 dir, std::span<double> scratch,
              std::span<double> out) noexcept {
  basis.eval(dir, scratch);
  const int channels = c.channels();
  for (int ch = 0; ch < channels; ++ch) out[static_cast<std::size_t>(ch)] = 0.0;
  for (int i = 0; i < c.size(); ++i) {
    const double y = scratch[static_cast<std::size_t>(i)];
    for (int ch = 0; ch < channels; ++ch) out[static_cast<std::size_t>(ch)] += c(i, ch) * y;
  }
}

std::vector<double> evaluate(const ShCoeffs& c, Vec3 dir) {
  const Basis basis(c.lmax());
  std::vector<double> scratch(static_cast<std::size_t>(basis.size()));
  std::vector<double> out(static_cast<std::size_t>(c.channels()));
  evaluate(c, basis, dir, scratch, out);
  return out;
}

}  // namespace shbake::sh
