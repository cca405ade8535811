// SPDX-License-Identifier: MIT
#include "brdf/degree.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace shbake::brdf {

DegreeChoice choose_lmax(const Material& material, std::span<const Vec3> samples,
                         const DegreeOptions& options) {
  if (!(options.max_error > 0.0 && options.max_error < 1.0)) {
    throw Error(ErrorKind::invalid_argument,
                "max error " + std::to_string(options.max_error) + " must lie in (0, 1)");
  }
  if (options.max_lmax < 0 || options.max_lmax > 128) {
    throw Error(ErrorKind::invalid_argument, "max lmax " + std::to_string(options.max_lmax) +
                                                 " is out of range (expected 0..128)");
  }
  if (samples.empty()) throw Error(ErrorKind::invalid_argument, "degree choice: no samples");
  int probe = std::min(4, options.max_lmax);
  for (;;) {
    BakeOptions bake{probe, options.quadrature, options.exec};
    const LobeTable table = bake_directions(material, samples, bake);
    DegreeChoice choice;
    choice.worst_by_lmax.assign(static_cast<std::size_t>(probe) + 1, 0.0);
    std::vector<int> worst_at(static_cast<std::size_t>(probe) + 1, 0);
    for (int k = 0; k < table.count; ++k) {
      for (int l = 0; l <= probe; ++l) {
        const double e = table.out_of_band(k, l);
        if (e > choice.worst_by_lmax[static_cast<std::size_t>(l)]) {
          choice.worst_by_lmax[static_cast<std::size_t>(l)] = e;
          worst_at[static_cast<std::size_t>(l)] = k;
        }
      }
    }
    for (int l = 0; l <= probe; ++l) {
      if (choice.worst_by_lmax[static_cast<std::size_t>(l)] <= options.max_error) {
        choice.lmax = l;
        choice.out_of_band = choice.worst_by_lmax[static_cast<std::size_t>(l)];
        choice.worst_wo = samples[static_cast<std::size_t>(worst_at[static_cast<std::size_t>(l)])];
        return choice;
      }
    }
    if (probe == options.max_lmax) {
      std::ostringstream msg;
      msg << "keeping the out-of-band BRDF energy within " << options.max_error
          << " needs lmax > " << options.max_lmax << " (at lmax " << options.max_lmax
          << " it is " << choice.worst_by_lmax.back()
          << " at the worst texel); raise --max-lmax or --max-error, lower --max-error-angle "
             "(glossy lobes need their highest degrees at grazing views), or give --lmax";
      throw Error(ErrorKind::limit, msg.str());
    }
    probe = std::min(2 * probe, options.max_lmax);
  }
}

}  // namespace shbake::brdf
