#include "robocal/scan_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace robocal {
namespace {

bool Disagree(double a, double b) {
  return a > 0.0 && b > 0.0 && std::isfinite(a) && std::isfinite(b) &&
         std::max(a / b, b / a) > kSigmaDisagreement;
}

double Median(std::vector<double> values) {
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(middle), values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<long>(middle)));
}

std::string Millimetres(double metres) {
  std::ostringstream out;
  out.precision(3);
  out << metres * 1e3 << " mm";
  return out.str();
}

}  // namespace

bool ScanNoiseEstimate::Disagrees() const { return Disagree(data_m, stated_m); }

ScanNoiseEstimate EstimateScanNoise(const std::vector<ScanMatch>& matches, double stated_m) {
  std::vector<double> found, all;
  for (const ScanMatch& match : matches) {
    if (!(match.noise_sigma_m > 0.0) || !std::isfinite(match.noise_sigma_m)) continue;
    all.push_back(match.noise_sigma_m);
    if (match.found) found.push_back(match.noise_sigma_m);
  }
  ScanNoiseEstimate noise;
  noise.stated_m = stated_m;
  const std::vector<double>& used = found.size() >= 3 ? found : all;
  if (used.empty()) return noise;
  noise.data_m = Median(used);
  noise.scans = static_cast<int>(used.size());
  return noise;
}

std::string ScanNoiseNote(const ScanNoiseEstimate& noise) {
  if (!noise.Disagrees()) return "";
  std::ostringstream note;
  note.precision(3);
  note << "sensor noise: the scans scatter " << Millimetres(noise.data_m)
       << " about the object (median of " << noise.scans << " scans' robust scatter), the sensor "
       << "states " << Millimetres(noise.stated_m) << " (point_sigma_m, its precision at the scans' "
       << "median depth): a factor " << std::max(noise.data_m / noise.stated_m, noise.stated_m / noise.data_m)
       << ", more than " << kSigmaDisagreement << "; the scans were matched with "
       << Millimetres(noise.data_m) << " (declare the sensor's precision.sigma_mm)";
  return note.str();
}

std::string Sigma0DisagreementNote(double sigma0_m, double sigma_ref_m) {
  if (!Disagree(sigma0_m, sigma_ref_m)) return "";
  std::ostringstream note;
  note.precision(3);
  note << "sigma0 " << Millimetres(sigma0_m) << " against the sensor's stated precision "
       << Millimetres(sigma_ref_m) << " (sigma_ref): a factor " << sigma0_m / sigma_ref_m
       << ", beyond 1/" << kSigmaDisagreement << " .. " << kSigmaDisagreement
       << "; the covariances use sigma0 (C_xx = sigma0^2 N^-1)";
  return note.str();
}

}  // namespace robocal
