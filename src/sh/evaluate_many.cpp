// SPDX-License-Identifier: MIT
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

#include "core/constants.h"
#include "core/isa.h"
#include "core/lanes8_headers.h"
#include "sh/evaluate.h"

namespace shbake::sh {
namespace {

// The kernel, once per instruction set.
#define SHBAKE_ISA_KERNEL "sh/evaluate_rows.inc"
#include "core/isa_builds.inc"
#undef SHBAKE_ISA_KERNEL

using BlocksFn = void (*)(const Basis::Factors&, int, DirKind, std::span<const Vec3>, const double*, int,
                          std::span<double>);

BlocksFn blocks_for(IsaChoice choice) noexcept {
#ifdef SHBAKE_ISA_X86
  switch (resolve_isa(choice)) {
    case IsaBuild::avx512: return avx512::evaluate_blocks;
    case IsaBuild::avx2: return avx2::evaluate_blocks;
    case IsaBuild::baseline: break;
  }
#else
  (void)choice;
#endif
  return baseline::evaluate_blocks;
}

constexpr std::size_t kLanes = 8;  // directions per block (evaluate_rows.inc)

}  // namespace

void evaluate(const ShCoeffs& c, const Basis& basis, std::span<const Vec3> dirs, std::span<double> out,
              const EvaluateOptions& options) {
  assert(basis.lmax() >= c.lmax());
  const auto channels = static_cast<std::size_t>(c.channels());
  assert(out.size() >= dirs.size() * channels);
  if (basis.lmax() <= kMaxFixedLmax) {
    std::vector<double> scratch(static_cast<std::size_t>(basis.size()));
    for (std::size_t k = 0; k < dirs.size(); ++k) evaluate(c, basis, dirs[k], scratch, out.subspan(k * channels, channels));
    return;
  }
  const BlocksFn blocks = blocks_for(options.isa);
  // Directions grouped by kind into blocks; the last block of a kind is filled up with
  // copies of its last direction, whose values are dropped.
  std::vector<std::size_t> index;
  std::vector<Vec3> group;
  std::vector<double> values;
  for (const DirKind kind : {DirKind::plain, DirKind::polar, DirKind::split}) {
    index.clear();
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      if (dir_kind(dirs[k]) == kind) index.push_back(k);
    }
    if (index.empty()) continue;
    group.clear();
    for (const std::size_t k : index) group.push_back(dirs[k]);
    while (group.size() % kLanes != 0) group.push_back(group.back());
    values.assign(group.size() * channels, 0.0);
    blocks(basis.factors(), c.lmax(), kind, group, c.data().data(), c.channels(), values);
    for (std::size_t n = 0; n < index.size(); ++n) {
      std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(n * channels), channels,
                  out.begin() + static_cast<std::ptrdiff_t>(index[n] * channels));
    }
  }
}

}  // namespace shbake::sh
