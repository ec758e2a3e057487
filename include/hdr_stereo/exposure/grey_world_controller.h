#pragma once

// The auto exposure baseline on the simulator: the grey-world rule cameras use,
// driving the mean grey level of the image towards 18% of full scale. It steps
// in log exposure (so in the exposure space's setting), damped, and only after
// the previous command has settled, so the camera's response delay cannot make
// it oscillate.

namespace hdr_stereo::exposure {

class GreyWorldController {
 public:
  // `target` mean as a fraction of full scale; `span_db` is the exposure
  // space's range (ExposureSpace::spanDb) that maps log exposure to settings.
  GreyWorldController(double target, double span_db);

  // The setting to command after a settled frame taken at `setting` whose mean
  // grey level is `mean_level` (fraction of full scale).
  double next(double setting, double mean_level) const;

 private:
  double target_;
  double setting_per_ln_;  // settings per natural-log unit of exposure
};

}  // namespace hdr_stereo::exposure
