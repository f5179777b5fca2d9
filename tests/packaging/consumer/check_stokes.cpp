// Loads drag/stokes from the directory given and compares its beta with the formula
// evaluated here (relative 1e-12: the same arithmetic, only rounding may differ).
#include <cmath>
#include <cstdio>
#include <grainlab/registry.hpp>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  grainlab::Registry reg;
  reg.scan({argv[1]});
  const auto& p = reg.get("drag/stokes");
  std::printf("loaded %s %s from %s\n", p.info.name.c_str(), p.info.version.c_str(), p.library.c_str());
  auto c = reg.create("drag/stokes");
  auto* drag = dynamic_cast<grainlab::DragLaw*>(c.get());
  if (!drag) return 1;
  grainlab::Setup s;
  s.params = grainlab::Params(grainlab::json{{"exponent", 2.0}}, "/components/0/params");
  drag->setup(s);
  std::vector<double> af = {0.4, 0.6, 0.99}, d = {1e-3, 2e-3, 5e-4}, slip = {0.01, 0.02, 0.0}, beta(3);
  grainlab::DragInput in{af, d, slip, 1000.0, 1e-3};
  drag->beta(in, beta);
  int bad = 0;
  for (int i = 0; i < 3; ++i) {
    double want = 18 * 1e-3 * (1 - af[i]) / (d[i] * d[i]) * std::pow(af[i], -2.0);
    std::printf("a_f=%g d=%g beta=%.6g expected %.6g\n", af[i], d[i], beta[i], want);
    bad += std::fabs(beta[i] - want) > 1e-12 * want;
  }
  return bad ? 1 : 0;
}
