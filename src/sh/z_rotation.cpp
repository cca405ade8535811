// SPDX-License-Identifier: MIT
#include "sh/z_rotation.h"

#include <cmath>

namespace shbake::sh {

ShCoeffs rotate_about_z(const ShCoeffs& f, double alpha) {
  ShCoeffs g = f;
  const int channels = f.channels();
  for (int m = 1; m <= f.lmax(); ++m) {
    const double c = std::cos(m * alpha), s = std::sin(m * alpha);
    for (int l = m; l <= f.lmax(); ++l) {
      const int ip = sh_index(l, m), in = sh_index(l, -m);
      for (int ch = 0; ch < channels; ++ch) {
        const double a = f(ip, ch), b = f(in, ch);
        g(ip, ch) = a * c - b * s;
        g(in, ch) = a * s + b * c;
      }
    }
  }
  return g;
}

}  // namespace shbake::sh
