// SPDX-License-Identifier: Apache-2.0
#pragma once
// Three-mass model of one driven side of the VEL bench (dissertation eq. 4.2-4.3, ch4a §3).
//
//   M_M -> [J_T] --K_S, D_S (CV shaft)-- [J_W] --K_Ax, D_Ax (axle)-- [J_Pt2W] <- -M_Sx - M_F/2
//          loading machine + CV shaft     wheel hub                  axle + half powertrain
//
// State x = [w_M, th_M - th_W, w_W, th_W - th_Sx, w_Sx] (rad/s, rad, rad/s, rad, rad/s).
// Input u = [M_M, M_Sx, M_F] (N·m): machine moment, half differential output moment, differential
// friction (split equally between the sides, hence the 1/2 in B).
//
// Usage:
//   ThreeMassParams table;                       // Table 4.2 with J_W = 0.1243 (ch4a §3.3)
//   auto plant = ThreeMassPlant<double>::FromTable(table);
//   Eigen::Matrix<double, 5, 5> A = plant.A();   // for design and ZOH discretisation
//
// The right-hand side is templated on the scalar so that the identification code can run it with
// ceres::Jet while the loop runs it with double (Drake-style scalar-templated dynamics).

#include <Eigen/Core>

namespace velbench::bench {

/// Inertias, ratios and shaft constants of Table 4.2, SI units.
struct ThreeMassParams {
  double J_M_kgm2 = 0.6;             ///< loading machine
  double J_S_kgm2 = 0.0243;          ///< CV shaft
  double J_W_kgm2 = 0.1243;          ///< wheel hub; 0.1243 reproduces ch. 4 (Table 4.2 prints 0.464, §3.3)
  double J_Ax_kgm2 = 3.7e-4;         ///< axle
  double J_D_kgm2 = 1e-2;            ///< differential
  double J_E_kgm2 = 0.03;            ///< vehicle e-motor
  double J_g_kgm2 = 0.0524;          ///< gearbox
  double i_g = 4.0;                  ///< gearbox ratio
  double i_D = 2.5;                  ///< differential ratio
  double K_S_nm_per_rad = 171450.0;  ///< CV-shaft stiffness
  double D_S_nms_per_rad = 5.99;     ///< CV-shaft damping
  double K_Ax_nm_per_rad = 7700.0;   ///< axle stiffness
  double D_Ax_nms_per_rad = 3.57;    ///< axle damping

  /// J_T = J_M + J_S: machine lumped with the CV shaft (ch4a §2.1).
  double J_T_kgm2() const { return J_M_kgm2 + J_S_kgm2; }
  /// J_Pt2W = J_Ax + [J_D iD^2 + (J_E + J_g) iD^2 ig^2] / 2 (eq. 4.3).
  double J_Pt2W_kgm2() const {
    const double iD2 = i_D * i_D;
    return J_Ax_kgm2 + (J_D_kgm2 * iD2 + (J_E_kgm2 + J_g_kgm2) * iD2 * i_g * i_g) / 2.0;
  }
};

enum PlantState { kOmegaM = 0, kTwistS = 1, kOmegaW = 2, kTwistAx = 3, kOmegaSx = 4 };
enum PlantInput { kMachineMoment = 0, kSideMoment = 1, kFrictionMoment = 2 };

template <typename Scalar>
struct ThreeMassPlant {
  static constexpr int kStates = 5;
  static constexpr int kInputs = 3;
  using StateVector = Eigen::Matrix<Scalar, kStates, 1>;
  using InputVector = Eigen::Matrix<Scalar, kInputs, 1>;

  Scalar J_T, J_W, J_Pt2W;  // kg·m²
  Scalar K_S, D_S;          // CV shaft, N·m/rad and N·m·s/rad
  Scalar K_Ax, D_Ax;        // axle

  static ThreeMassPlant FromTable(const ThreeMassParams& p) {
    return {Scalar(p.J_T_kgm2()),      Scalar(p.J_W_kgm2),        Scalar(p.J_Pt2W_kgm2()),   Scalar(p.K_S_nm_per_rad),
            Scalar(p.D_S_nms_per_rad), Scalar(p.K_Ax_nm_per_rad), Scalar(p.D_Ax_nms_per_rad)};
  }

  /// dx/dt of eq. 4.3 for state x and inputs u = [M_M, M_Sx, M_F].
  StateVector Derivatives(const StateVector& x, const InputVector& u) const {
    const Scalar shaft = D_S * (x[kOmegaM] - x[kOmegaW]) + K_S * x[kTwistS];     // CV-shaft moment
    const Scalar axle = D_Ax * (x[kOmegaW] - x[kOmegaSx]) + K_Ax * x[kTwistAx];  // axle moment
    StateVector dx;
    dx[kOmegaM] = (u[kMachineMoment] - shaft) / J_T;
    dx[kTwistS] = x[kOmegaM] - x[kOmegaW];
    dx[kOmegaW] = (shaft - axle) / J_W;
    dx[kTwistAx] = x[kOmegaW] - x[kOmegaSx];
    dx[kOmegaSx] = (axle - u[kSideMoment] - u[kFrictionMoment] / Scalar(2)) / J_Pt2W;
    return dx;
  }

  Eigen::Matrix<Scalar, kStates, kStates> A() const {
    Eigen::Matrix<Scalar, kStates, kStates> a;
    a.setZero();
    a(0, 0) = -D_S / J_T;
    a(0, 1) = -K_S / J_T;
    a(0, 2) = D_S / J_T;
    a(1, 0) = Scalar(1);
    a(1, 2) = Scalar(-1);
    a(2, 0) = D_S / J_W;
    a(2, 1) = K_S / J_W;
    a(2, 2) = -(D_S + D_Ax) / J_W;
    a(2, 3) = -K_Ax / J_W;
    a(2, 4) = D_Ax / J_W;
    a(3, 2) = Scalar(1);
    a(3, 4) = Scalar(-1);
    a(4, 2) = D_Ax / J_Pt2W;
    a(4, 3) = K_Ax / J_Pt2W;
    a(4, 4) = -D_Ax / J_Pt2W;
    return a;
  }

  /// Columns: B1 (M_M), B2 (M_Sx), Bz (M_F).
  Eigen::Matrix<Scalar, kStates, kInputs> B() const {
    Eigen::Matrix<Scalar, kStates, kInputs> b;
    b.setZero();
    b(0, kMachineMoment) = Scalar(1) / J_T;
    b(4, kSideMoment) = Scalar(-1) / J_Pt2W;
    b(4, kFrictionMoment) = Scalar(-1) / (Scalar(2) * J_Pt2W);
    return b;
  }

  /// y = w_M: the only measured output (encoder on the loading machine).
  static Eigen::Matrix<Scalar, 1, kStates> C() {
    Eigen::Matrix<Scalar, 1, kStates> c;
    c.setZero();
    c(0, 0) = Scalar(1);
    return c;
  }

  /// Moment in the CV shaft at the hub, K_S(th_M - th_W) + D_S(w_M - w_W): what a hub-mounted
  /// torque sensor measures (ch4a §10; the text does not say which side, this is the natural one).
  Scalar HubMoment(const StateVector& x) const { return K_S * x[kTwistS] + D_S * (x[kOmegaM] - x[kOmegaW]); }
};

}  // namespace velbench::bench
