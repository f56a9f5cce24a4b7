// The modal analysis against the dynamics of the same structure: the steel cantilever of
// models_modal/pulse_cantilever_*.yaml, struck at the tip and left to vibrate (`type: dynamic`),
// and its natural frequencies (`type: modal`), both run through the program. The spectrum of
// the tip's u_z (nodes.csv) peaks at the first bending frequency of modes.csv.
//
// Spectrum: the discrete Fourier transform of the Hann-windowed record after the pulse,
// evaluated at any frequency (a zoom DFT) and maximised near the largest bin by golden-section
// search. Its resolution (bin width) is 1 / T for a record of length T.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "verification/dynamics_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace dv = dynamics_verification;

std::filesystem::path modal_model(const std::string& file) {
  return std::filesystem::path(FLEXDYN_SOURCE_DIR) / "tests" / "verification" / "models_modal" /
         file;
}

/// The text of a model from its `formulation:` line to its `supports:` block's end: the
/// structure, which both files must share.
std::string structure_text(const std::string& text) {
  const auto begin = text.find("formulation:");
  const auto supports = text.find("supports:");
  const auto end = text.find("\n", text.find("- {node:", supports));
  return begin == std::string::npos || end == std::string::npos ? ""
                                                                : text.substr(begin, end - begin);
}

/// |sum_k w_k y_k exp(-2 pi i f t_k)| with the Hann window w over the record.
double spectrum(const std::vector<double>& t, const std::vector<double>& y, double f) {
  std::complex<double> sum = 0.0;
  const double n = static_cast<double>(t.size() - 1);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * M_PI * k / n);
    sum += w * y[k] * std::exp(std::complex<double>(0.0, -2.0 * M_PI * f * t[k]));
  }
  return std::abs(sum);
}

/// The frequency of the spectrum's peak: the largest of the bins 1 / T apart (above the first),
/// refined by golden-section search between its neighbours.
double spectral_peak(const std::vector<double>& t, const std::vector<double>& y) {
  const double df = 1.0 / (t.back() - t.front());
  const double nyquist = 0.5 / (t[1] - t[0]);
  int best = 1;
  for (int k = 1; k * df < nyquist; ++k)
    if (spectrum(t, y, k * df) > spectrum(t, y, best * df)) best = k;
  double a = (best - 1) * df, b = (best + 1) * df;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 80; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (spectrum(t, y, c) > spectrum(t, y, d))
      b = d;
    else
      a = c;
  }
  return 0.5 * (a + b);
}

// The pulse lasts 2 ms; the record starts after it.
constexpr double kPulseEnd = 0.002;
// The refined peak of a decaying-free sinusoid is biased only by the leakage of the other
// modes (mode 2 is 6.3 times higher, its tip amplitude 40 times smaller; the Hann window's
// sidelobes fall as 1 / f^3) and of the negative-frequency image: far below 1 % of a bin.
constexpr double kPeakInBins = 0.01;

TEST(ModalDynamicSpectrum, TipSpectrumPeaksAtTheFirstModalFrequency) {
  const std::string dynamic_text = read_text(modal_model("pulse_cantilever_dynamic.yaml"));
  const std::string modal_text = read_text(modal_model("pulse_cantilever_modal.yaml"));
  ASSERT_FALSE(structure_text(modal_text).empty());
  ASSERT_EQ(structure_text(dynamic_text), structure_text(modal_text))
      << "the two models must describe the same structure";
  const dv::ProgramRun modal =
      dv::run_program(modal_model("pulse_cantilever_modal.yaml"), "pulse_modal");
  ASSERT_EQ(modal.exit_code, 0) << modal.stderr_text;
  const double f_modal = dv::read_table(modal.out / "modes.csv").values("frequency").at(0);
  const dv::ProgramRun dynamic =
      dv::run_program(modal_model("pulse_cantilever_dynamic.yaml"), "pulse_dynamic");
  ASSERT_EQ(dynamic.exit_code, 0) << dynamic.stderr_text;
  const dv::Table nodes = dv::read_table(dynamic.out / "nodes.csv");
  const std::vector<double> time = nodes.values("time", "tip"), uz = nodes.values("uz", "tip");
  std::vector<double> t, y;
  for (std::size_t k = 0; k < time.size(); ++k)
    if (time[k] >= kPulseEnd) {
      t.push_back(time[k]);
      y.push_back(uz[k]);
    }
  ASSERT_GT(t.size(), 100u);
  const double resolution = 1.0 / (t.back() - t.front());
  const double f_peak = spectral_peak(t, y);
  std::printf(
      "[measured] pulse cantilever: modal f_1 %.6f Hz; tip spectrum peak %.6f Hz (%.2e, %.1e "
      "of the resolution %.4f Hz); runs %.2f s (modal), %.2f s (dynamic)\n",
      f_modal, f_peak, f_peak / f_modal - 1, (f_peak - f_modal) / resolution, resolution,
      modal.seconds, dynamic.seconds);
  EXPECT_LT(std::abs(f_peak - f_modal), resolution);
  EXPECT_LT(std::abs(f_peak - f_modal), kPeakInBins * resolution);
}

}  // namespace
}  // namespace flexdyn::verification
