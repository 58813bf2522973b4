// SPDX-License-Identifier: Apache-2.0
#pragma once
// Driving-moment controller of eq. 4.30 (after Forstinger 2017), the "*" in LQI*:
//
//   M*_drive = k_FF M_drive,ref + k_I,M int(M_drive,ref - M_sum) dt,   k_FF = 0.2, k_I,M = 8 1/s
//
// M_sum is the sum of the measured hub moments; M*_drive is the corrected moment command to the
// powertrain. The output is limited to the powertrain's moment at the differential output; the
// integrator stops while the output is saturated and the error would drive it further
// (conditional integration), so no windup builds up (the dissertation gives no limit or
// anti-windup: project choice). Discretised like the speed controllers (held inputs, exact).
//
// Usage:
//   MomentController moment({.k_FF = 0.2, .k_I_per_s = 8.0, .max_drive_moment_nm = 2100}, 1e-4);
//   double drive_cmd = moment.Update(drive_ref_nm, bench.hub_moment_sum_nm());

#include <limits>

namespace velbench::control {

struct MomentControllerParams {
  double k_FF = 0.2;
  double k_I_per_s = 8.0;
  double max_drive_moment_nm = std::numeric_limits<double>::infinity();
};

class MomentController {
 public:
  MomentController(const MomentControllerParams& params, double step_s);

  double Update(double drive_ref_nm, double hub_moment_sum_nm) {
    const double e = drive_ref_nm - hub_moment_sum_nm;
    const double unlimited = params_.k_FF * drive_ref_nm + params_.k_I_per_s * integral_;
    const double limit = params_.max_drive_moment_nm;
    const double out = unlimited > limit ? limit : (unlimited < -limit ? -limit : unlimited);
    if (out == unlimited || (unlimited > 0.0) != (e > 0.0)) integral_ += step_s_ * e;
    return out;
  }

  void Reset() { integral_ = 0.0; }
  double integral_nms() const { return integral_; }

 private:
  MomentControllerParams params_;
  double step_s_;
  double integral_ = 0.0;  // int(M_ref - M_sum) dt, N·m·s
};

}  // namespace velbench::control
