// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driven axle on the VEL bench: two simulated sides coupled through the differential.
//
// The powertrain delivers the total drive moment M_drive = M_e ig iD at the differential output
// (positive: the vehicle drives). Each side gets M_Sx = -M_drive / 2 in eq. 4.3's sign (a driving
// moment accelerates the side shaft; spec ch4a §12.19), plus the friction M_F of eq. 4.1
// evaluated from the side-shaft speeds at the start of the period and held over it.
//
// Usage:
//   TwoWheelBench bench(params);
//   bench.Step({u_left, u_right}, drive_moment_nm);
//   double y_left = bench.side(kLeft).measured_speed_rad_s();

#include <array>

#include "velbench/bench/differential.hpp"
#include "velbench/bench/simulated_wheel.hpp"

namespace velbench::bench {

enum Side { kLeft = 0, kRight = 1 };

struct TwoWheelParams {
  LoopParams left, right;  ///< usually equal (the design is mirrored, ch4a §2.1)
  DifferentialParams differential;
};

class TwoWheelBench {
 public:
  explicit TwoWheelBench(const TwoWheelParams& params)
      : differential_(params.differential), sides_{SimulatedWheel(params.left), SimulatedWheel(params.right)} {}

  /// `brake_moment_nm`: the car's friction brakes (total, signed like the drive moment it
  /// subtracts from; loop::BenchLoop signs it against the side shafts' rotation); it loads the
  /// side shafts like a negative drive moment.
  void Step(const std::array<double, 2>& moment_ref_nm, double drive_moment_nm, double brake_moment_nm = 0.0) {
    const double dw = sides_[kLeft].wheel().omega_side_shaft_rad_s() - sides_[kRight].wheel().omega_side_shaft_rad_s();
    friction_nm_ = DifferentialFriction(differential_, dw, drive_moment_nm);
    const double side_moment = -0.5 * (drive_moment_nm - brake_moment_nm);
    sides_[kLeft].Step(moment_ref_nm[kLeft], side_moment, friction_nm_);
    sides_[kRight].Step(moment_ref_nm[kRight], side_moment, -friction_nm_);
  }

  const SimulatedWheel& side(Side s) const { return sides_[s]; }
  /// M_sum: the sum of the measured hub moments (drive sign), input of the moment loop (eq. 4.30).
  double hub_moment_sum_nm() const {
    return sides_[kLeft].hub_drive_moment_nm() + sides_[kRight].hub_drive_moment_nm();
  }
  double friction_moment_nm() const { return friction_nm_; }

 private:
  DifferentialParams differential_;
  std::array<SimulatedWheel, 2> sides_;
  double friction_nm_ = 0.0;
};

}  // namespace velbench::bench
