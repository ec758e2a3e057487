// disparity_sigma_study: how well the matcher's truth-free disparity noise
// estimate (stereo::estimateDisparityNoise) follows the true sub-pixel error,
// per exposure setting and range band, on a simulated drive. A diagnostic of
// the mapper's depth sensor model, not a part of the product.
//   disparity_sigma_study [scene] [camera] [technique] [stride] [frames]
// Prints one line per frame band (setting, band: estimated sigma_d, true rms
// and robust sigma of the sub-pixel error on the pixels within 1 px of the
// truth) and a summary per setting bucket and range band.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "hdr_stereo/eval/experiment_rig.h"
#include "hdr_stereo/stereo/disparity_noise.h"

namespace {

const double kBands[] = {0.0, 8.0, 10.0, 12.0, 15.0};
constexpr int kBandCount = 4;

double robustSigma(std::vector<float> v) {
  if (v.empty()) return 0.0;
  for (float& x : v) x = std::fabs(x);
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid / 0.6744897501960817;
}

struct Acc {
  double est = 0, rms = 0, robust = 0, lock_true = 0, lock_est = 0;
  int n = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string scene = argc > 1 ? argv[1] : "shed_drive";
  const std::string camera = argc > 2 ? argv[2] : "realistic";
  const std::string technique = argc > 3 ? argv[3] : "full_bracket";
  const int stride = argc > 4 ? std::stoi(argv[4]) : 15;
  const int max_frames = argc > 5 ? std::stoi(argv[5]) : 100000;
  hdr_stereo::eval::RigOptions options;
  options.scene = scene;
  options.camera = camera;
  options.scheduler =
      hdr_stereo::eval::schedulerFor(hdr_stereo::eval::parseTechniques(technique).front(), 50.0);
  hdr_stereo::eval::ExperimentRig rig(options);
  const auto model = rig.camera().model();
  const double fb = model.fx * model.baseline_m;
  const double end_s = rig.camera().trajectoryDuration();
  // (setting bucket of 10, band) -> accumulated per-frame values; band 4: all ranges.
  std::map<std::pair<int, int>, Acc> table;
  int frames = 0;
  while (rig.camera().nextFrameTime() <= end_s + 1e-9 && frames < max_frames) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    ++frames;
    const double setting = frame.true_exposure ? rig.space().toSetting(*frame.true_exposure) : -1;
    const cv::Mat1f& truth = rig.camera().groundTruthDisparity();
    for (int band = 0; band <= kBandCount; ++band) {
      const double near = band < kBandCount ? kBands[band] : 0.0;
      const double far = band < kBandCount ? kBands[band + 1] : 1e9;
      cv::Mat masked = disparity.disparity.clone();
      std::vector<float> errors;
      double sq = 0;
      for (int v = 0; v < masked.rows; ++v) {
        float* row = masked.ptr<float>(v);
        for (int u = 0; u < masked.cols; ++u) {
          if (!std::isfinite(row[u])) continue;
          const double z = fb / row[u];
          if (z < near || z >= far) {
            row[u] = NAN;
            continue;
          }
          const float t = truth(v, u);
          if (!std::isfinite(t) || t <= 0) continue;
          const float e = row[u] - t;
          if (std::fabs(e) >= 1.0f) continue;
          errors.push_back(e);
          sq += e * e;
        }
      }
      if (errors.size() < 200) continue;
      // Pixel locking: the true error's mean per sixteenth of a pixel of the
      // measured disparity's fraction (systematic part), and the truth-free
      // estimate of it from the fractions' histogram alone (a true fraction
      // spread evenly, the measured one's quantile function minus the identity).
      double locking_true = 0.0, locking_est = 0.0;
      {
        double sum[16] = {0}, count[16] = {0};
        double hist[16] = {0};
        double n_all = 0;
        for (int v = 0; v < masked.rows; ++v) {
          const float* row = masked.ptr<float>(v);
          for (int u = 0; u < masked.cols; ++u) {
            if (!std::isfinite(row[u])) continue;
            const double frac = row[u] - std::floor(row[u]);
            const int bin = std::min(15, static_cast<int>(frac * 16.0 + 1e-6));
            hist[bin] += 1;
            n_all += 1;
            const float t = truth(v, u);
            if (!std::isfinite(t) || t <= 0 || std::fabs(row[u] - t) >= 1.0f) continue;
            sum[bin] += row[u] - t;
            count[bin] += 1;
          }
        }
        double total = 0, sq_sys = 0;
        for (int b = 0; b < 16; ++b) {
          if (count[b] > 0) sq_sys += sum[b] * sum[b] / count[b];
          total += count[b];
        }
        locking_true = total > 0 ? std::sqrt(sq_sys / total) : 0.0;
        // Estimated: the measured fraction of bin b (centre (b + 0.5)/16, with
        // wrap to [-0.5, 0.5)) against the true fraction its CDF says.
        double cdf = 0, sq = 0;
        for (int b = 0; b < 16; ++b) {
          const double p = hist[b] / n_all;
          const double true_frac = cdf + p / 2;  // the true fraction of its middle point
          cdf += p;
          double measured = (b + 0.5) / 16.0;
          double diff = measured - true_frac;
          sq += p * diff * diff;
        }
        locking_est = std::sqrt(sq);
      }
      const auto noise = hdr_stereo::stereo::estimateDisparityNoise(masked, stride);
      const double rms = std::sqrt(sq / errors.size());
      const double robust = robustSigma(errors);
      Acc& acc = table[{static_cast<int>(setting / 10.0), band}];
      acc.lock_true += locking_true;
      acc.lock_est += locking_est;
      acc.est += noise.sigma_px;
      acc.rms += rms;
      acc.robust += robust;
      ++acc.n;
    }
    if (frames % 25 == 0) std::cerr << "frame " << frames << "\n";
  }
  std::cout << "# " << scene << " " << camera << " " << technique << ", stride " << stride
            << " px, " << frames << " frames; per frame means\n";
  std::cout
      << "| setting | range [m] | frames | estimated sigma_d [px] | true rms [px] | true "
         "robust sigma [px] | estimate / rms | true locking rms [px] | estimated locking rms [px] "
         "|\n|---|---|---|---|---|---|---|---|---|\n";
  std::cout << std::fixed << std::setprecision(3);
  for (const auto& [key, acc] : table) {
    const std::string band = key.second < kBandCount
                                 ? std::to_string(static_cast<int>(kBands[key.second])) + "-" +
                                       std::to_string(static_cast<int>(kBands[key.second + 1]))
                                 : "all";
    std::cout << "| " << key.first * 10 << "-" << key.first * 10 + 9 << " | " << band << " | "
              << acc.n << " | " << acc.est / acc.n << " | " << acc.rms / acc.n << " | "
              << acc.robust / acc.n << " | " << (acc.est / acc.rms) << " | "
              << acc.lock_true / acc.n << " | " << acc.lock_est / acc.n << " |\n";
  }
  return 0;
}
