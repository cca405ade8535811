// SPDX-License-Identifier: MIT
// Spherical-harmonic coefficient vectors.
//
// Common principles for everything in src/sh (mirrored in formats/conventions.md):
//  * Basis: real, orthonormal spherical harmonics WITHOUT the Condon-Shortley phase, the
//    basis of Ramamoorthi & Hanrahan 2001: Y_1,-1 = +c y, Y_1,0 = +c z, Y_1,1 = +c x with
//    c = sqrt(3 / (4 pi)). Orthonormal: the integral of Y_lm Y_l'm' over the sphere is 1 when
//    (l, m) = (l', m') and 0 otherwise.
//  * Polar axis +z, azimuth phi = atan2(y, x), of the direction's own components; which
//    physical direction +z is depends on the frame (formats/conventions.md, "Frame").
//  * Index i = l (l + 1) + m for 0 <= l <= lmax, -l <= m <= l; num_coeffs = (lmax + 1)^2.
//    "lmax" is always the highest degree (never "order", never a band count).
#pragma once

#include <cstddef>
#include <new>
#include <span>
#include <utility>
#include <vector>

#include "core/buffer.h"

namespace shbake::sh {

/// Highest degree any SH routine accepts. The basis recurrence is accurate to about 5e-12
/// (row-relative) at this degree; see basis.h.
inline constexpr int kMaxLmax = 2800;

constexpr int num_coeffs(int lmax) noexcept { return (lmax + 1) * (lmax + 1); }
constexpr int sh_index(int l, int m) noexcept { return l * (l + 1) + m; }
/// Degree l of coefficient index i.
int degree_of_index(int i) noexcept;

/// Scaling near the double limit: 0 when every |value| <= limit, else the exponent e with
/// max |value| < 2^e <= 2 max |value|, by which values can be scaled down exactly (a power
/// of two) before arithmetic that would overflow on the way.
int overflow_exponent(std::span<const double> values, double limit) noexcept;
/// values *= 2^e, exactly (values that fall below 2^-1022 keep fewer bits).
void scale_by_power_of_two(std::span<double> values, int e) noexcept;

/// Storage of ShCoeffs: core/buffer.h's alignment and huge-page advice, and an element
/// made without a value is left unwritten (ShCoeffs's `unwritten` constructor); every
/// other construction writes its value.
template <class T>
struct CoeffAllocator : BufferAllocator<T> {
  template <class U>
  struct rebind {
    using other = CoeffAllocator<U>;
  };
  CoeffAllocator() noexcept = default;
  template <class U>
  CoeffAllocator(const CoeffAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Tag of ShCoeffs's constructor that leaves the values unwritten.
struct Unwritten {};
inline constexpr Unwritten unwritten{};

/// Coefficients of `channels` functions (e.g. R, G, B) up to degree lmax, stored
/// index-major: value(i, c) is at data()[i * channels + c].
class ShCoeffs {
 public:
  /// All-zero coefficients. Throws Error(invalid_argument) if lmax is outside
  /// [0, kMaxLmax] or channels < 1.
  ShCoeffs(int lmax, int channels);
  /// The same size with the values left unwritten, for code that writes every one of them
  /// (in parallel: a fresh page's first writer pays its fault, core/buffer.h) before any
  /// is read.
  ShCoeffs(int lmax, int channels, Unwritten);

  int lmax() const noexcept { return lmax_; }
  int channels() const noexcept { return channels_; }
  int size() const noexcept { return num_coeffs(lmax_); }

  double& operator()(int i, int c) noexcept { return values_[flat(i, c)]; }
  double operator()(int i, int c) const noexcept { return values_[flat(i, c)]; }

  std::span<double> data() noexcept { return values_; }
  std::span<const double> data() const noexcept { return values_; }

  friend bool operator==(const ShCoeffs&, const ShCoeffs&) = default;

 private:
  std::size_t flat(int i, int c) const noexcept {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(channels_) +
           static_cast<std::size_t>(c);
  }
  int lmax_;
  int channels_;
  std::vector<double, CoeffAllocator<double>> values_;
};

}  // namespace shbake::sh
