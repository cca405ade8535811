// SPDX-License-Identifier: MIT
#include "support/hemisphere.h"

#include <cmath>

#include "core/gauss_legendre.h"
#include "sh/basis.h"

namespace shbake::test {
namespace {

template <class F>
void for_each_node(const HemisphereRule& rule, F&& visit) {
  const long double pi = 3.141592653589793238462643383279502884L;
  const GaussLegendre gl = gauss_legendre(rule.order);
  const double panel = static_cast<double>(pi / 2) / rule.panels;
  const double dphi = static_cast<double>(2 * pi) / rule.n_phi;
  for (int p = 0; p < rule.panels; ++p) {
    for (std::size_t k = 0; k < gl.nodes.size(); ++k) {
      const double theta = panel * (p + 0.5 * (gl.nodes[k] + 1.0));
      const double w_theta = 0.5 * panel * gl.weights[k] * std::sin(theta);
      const double st = std::sin(theta), ct = std::cos(theta);
      for (int j = 0; j < rule.n_phi; ++j) {
        const double phi = dphi * (j + 0.5);
        visit(Vec3{st * std::cos(phi), st * std::sin(phi), ct}, w_theta * dphi);
      }
    }
  }
}

}  // namespace

double hemisphere_integral(const std::function<double(Vec3)>& g, const HemisphereRule& rule) {
  long double sum = 0.0L;
  for_each_node(rule, [&](Vec3 w, double weight) { sum += static_cast<long double>(weight * g(w)); });
  return static_cast<double>(sum);
}

std::vector<double> hemisphere_projection(const std::function<double(Vec3)>& g, int lmax,
                                          const HemisphereRule& rule) {
  const sh::Basis basis(lmax);
  std::vector<long double> sum(static_cast<std::size_t>(basis.size()), 0.0L);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for_each_node(rule, [&](Vec3 w, double weight) {
    const double v = weight * g(w);
    if (v == 0.0) return;
    basis.eval(w, y);
    for (std::size_t i = 0; i < y.size(); ++i) sum[i] += static_cast<long double>(v * y[i]);
  });
  return std::vector<double>(sum.begin(), sum.end());
}

}  // namespace shbake::test
