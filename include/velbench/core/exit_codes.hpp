// SPDX-License-Identifier: Apache-2.0
#pragma once
// The exit codes of every program (velbench, velbenchd): one table, used by every command.
// docs/exit-codes.md lists them for users; each command's documentation says which it returns.
//
//   0    success: the run completed and its results passed their validity checks
//   1    internal error: an unexpected failure (a bug, an I/O error writing an output)
//   2    bad input: a flag, a configuration, a data file or a model file was rejected before
//        (or while) running; the message names the file, line and key
//   3    results invalid: the run completed but its results must not be used (the energy
//        balance did not close, SOC outside [0, 1], a non-positive battery voltage, a NaN in the
//        summary; `analyze`: an unstable design; `fit`: ill-conditioned or not converged)
//   4    safety trip: the bench's safety monitor tripped; the figures cover the part before it
//   5    command rejected: `velbench bench`: velbenchd answered and refused the command (the
//        reason is printed, e.g. "START while ACTIVE")
//   6    no answer: `velbench bench`: no velbenchd answered within the timeout
//   7    log incomplete: the run completed (or was stopped) but an output log (--lcm-log, --csv)
//        could not be written to its end (a full disk, a file-size limit); the log keeps its
//        complete records and the summary names the log and its last record
//   130  interrupted (SIGINT/SIGTERM): outputs are complete for the part that ran
//
// Usage:
//   return summary.interrupted ? core::kExitInterrupted : core::kExitOk;

namespace velbench::core {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInvalidResult = 3;
inline constexpr int kExitSafetyTrip = 4;
inline constexpr int kExitRejected = 5;
inline constexpr int kExitNoAnswer = 6;
inline constexpr int kExitLogIncomplete = 7;
inline constexpr int kExitInterrupted = 130;

}  // namespace velbench::core
