// SPDX-License-Identifier: Apache-2.0
#include "velbench/ode/arkode_integrator.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <stdexcept>
#include <string>

namespace velbench::ode {

struct ArkodeIntegrator::Impl {
  int n = 0;
  Rhs rhs;
  ArkodeOptions options;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  Eigen::VectorXd x_buf, dx_buf;

  static int Evaluate(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->x_buf = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), self->n);
    self->dx_buf.setZero(self->n);
    try {
      self->rhs(t, self->x_buf, self->dx_buf);
    } catch (...) {
      return -1;  // unrecoverable: ARKODE reports it as a failed step
    }
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), self->n) = self->dx_buf;
    return 0;
  }

  void Check(int flag, const char* what) const {
    if (flag < 0)
      throw std::runtime_error(std::string("ARKODE ") + what + " failed (flag " + std::to_string(flag) + ")");
  }

  ~Impl() {
    if (mem != nullptr) ARKStepFree(&mem);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (jac != nullptr) SUNMatDestroy(jac);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

ArkodeIntegrator::ArkodeIntegrator(int states, Rhs rhs, ArkodeOptions options) : impl_(std::make_unique<Impl>()) {
  if (states <= 0) throw std::invalid_argument("ArkodeIntegrator: need at least one state");
  impl_->n = states;
  impl_->rhs = std::move(rhs);
  impl_->options = options;
  impl_->Check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
  impl_->y = N_VNew_Serial(states, impl_->ctx);
  if (impl_->y == nullptr) throw std::runtime_error("ARKODE: N_VNew_Serial failed");
  N_VConst(0.0, impl_->y);
}

ArkodeIntegrator::~ArkodeIntegrator() = default;

void ArkodeIntegrator::Reset(double t0, const Eigen::VectorXd& x0) {
  if (x0.size() != impl_->n) throw std::invalid_argument("ArkodeIntegrator: wrong state size");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(impl_->y), impl_->n) = x0;
  Impl& m = *impl_;
  const bool implicit = m.options.method == ArkodeOptions::Method::kImplicit;
  if (m.mem != nullptr) {  // cheap restart with the same options (used after state jumps)
    m.Check(implicit ? ARKStepReInit(m.mem, nullptr, &Impl::Evaluate, t0, m.y)
                     : ARKStepReInit(m.mem, &Impl::Evaluate, nullptr, t0, m.y),
            "ReInit");
    t_ = t0;
    return;
  }
  m.mem = implicit ? ARKStepCreate(nullptr, &Impl::Evaluate, t0, m.y, m.ctx)
                   : ARKStepCreate(&Impl::Evaluate, nullptr, t0, m.y, m.ctx);
  if (m.mem == nullptr) throw std::runtime_error("ARKODE: ARKStepCreate failed");
  m.Check(ARKStepSetUserData(m.mem, &m), "SetUserData");
  m.Check(ARKStepSStolerances(m.mem, m.options.relative_tolerance, m.options.absolute_tolerance), "SStolerances");
  m.Check(ARKStepSetMaxNumSteps(m.mem, m.options.max_steps_per_call), "SetMaxNumSteps");
  if (implicit) {
    if (m.jac == nullptr) {
      m.jac = SUNDenseMatrix(m.n, m.n, m.ctx);
      m.ls = SUNLinSol_Dense(m.y, m.jac, m.ctx);
    }
    m.Check(ARKStepSetLinearSolver(m.mem, m.ls, m.jac), "SetLinearSolver");
  }
  t_ = t0;
}

Eigen::VectorXd ArkodeIntegrator::AdvanceTo(double t_s) {
  Impl& m = *impl_;
  if (m.mem == nullptr) throw std::logic_error("ArkodeIntegrator: Reset before AdvanceTo");
  if (!(t_s > t_)) throw std::invalid_argument("ArkodeIntegrator: time must increase");
  m.Check(ARKStepSetStopTime(m.mem, t_s), "SetStopTime");
  sunrealtype reached = t_;
  m.Check(ARKStepEvolve(m.mem, t_s, m.y, &reached, ARK_NORMAL), "Evolve");
  t_ = reached;
  return Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.y), m.n);
}

ArkodeSummary ArkodeIntegrator::Summary() const {
  ArkodeSummary s;
  if (impl_->mem == nullptr) return s;
  long steps = 0, fe = 0, fi = 0;
  ARKStepGetNumSteps(impl_->mem, &steps);
  ARKStepGetNumRhsEvals(impl_->mem, &fe, &fi);
  s.steps = steps;
  s.rhs_evaluations = fe + fi;
  return s;
}

}  // namespace velbench::ode
