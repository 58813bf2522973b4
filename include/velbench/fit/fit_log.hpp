// SPDX-License-Identifier: Apache-2.0
#pragma once
// Logs for offline identification (issue 7): CSV files with a header row, read strictly, with
// every problem reported as "file:line: ..." (io::ErrorText), never silently repaired.
//
// Usage:
//   PlantLog log = ReadPlantLog("bench_run.csv");        // throws FitLogError
//   PlantFitSummary s = FitPlant(log, PlantFitOptions{});
//
// Common rules (all three logs):
//   - the first significant line is the header; column names are exact (case-insensitive), in any
//     order; unknown columns are errors (a misspelt optional column would silently drop data);
//   - lines end in \n, \r\n or a lone \r (io::LineReader);
//   - '#' lines and blank lines are skipped; '# key: value' lines before the header are metadata
//     (numbers only), e.g. '# mass_kg: 1528' in a coast-down log;
//   - every cell a finite number (NaN/inf rejected with their line), every row complete;
//   - |time_s| <= 1e9 s (io::kMaxAbsTraceTime_s, as drive cycles and maneuvers);
//   - time_s strictly increasing and uniformly sampled: a step that differs from the median step
//     by more than 1 % is a gap (or a duplicate) and an error, because the fits discretise with one
//     fixed step and a gap would be integrated as if it were one sample period.
//
// Columns:
//   plant      time_s, machine_moment_nm, side_moment_nm, omega_machine_rad_s [, omega_hub_rad_s]
//              machine_moment_nm: M_M, the loading machine's air-gap moment (input, held over the
//              sample period); side_moment_nm: the moment the powertrain side loads J_Pt2W with,
//              M_Sx + M_F/2 of eq. 4.3 (known input, held); omega_*: measured speeds at t.
//   battery    time_s, current_a, voltage_v, soc
//              current_a > 0 discharging (held over the sample period); voltage_v: terminal
//              voltage at t; soc in [0, 1], the BMS's SOC used as input (ch2 §11.6: the
//              dissertation's validation also fed the measured SOC in rather than coulomb-counting).
//   coastdown  time_s, speed_m_s; metadata mass_kg (test mass) and rotational_mass_factor
//              (lambda of eq. 2.5, >= 1); the command line can give or override both.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::fit {

/// A malformed log: file and (when the problem is on one line) the 1-based line.
class FitLogError : public std::runtime_error {
 public:
  FitLogError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// A well-formed log from which the parameters cannot be identified (too short, no excitation).
class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A CSV log as columns, after the common checks above.
struct CsvLog {
  std::string source;
  std::vector<std::string> columns;         ///< lower case, as in the header
  std::vector<std::vector<double>> values;  ///< values[c][row]
  std::vector<int> lines;                   ///< file line of each row
  std::map<std::string, double> metadata;   ///< '# key: value' lines before the header

  bool Has(const std::string& column) const;
  const std::vector<double>& Column(const std::string& column) const;  ///< throws if absent
  std::size_t rows() const { return lines.size(); }
  double step_s() const;  ///< the uniform sample period
};

/// Reads and checks a log with the given required and optional columns (time_s is required).
CsvLog ReadCsvLog(const std::string& path, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional);

struct PlantLog {
  std::string source;
  double step_s = 0.0;
  std::vector<double> machine_moment_nm, side_moment_nm, omega_machine_rad_s;
  std::vector<double> omega_hub_rad_s;  ///< empty: no hub speed measured
  std::size_t size() const { return omega_machine_rad_s.size(); }
};

struct BatteryLog {
  std::string source;
  double step_s = 0.0;
  std::vector<double> current_a, voltage_v, soc;
  std::size_t size() const { return voltage_v.size(); }
};

struct CoastdownLog {
  std::string source;
  double step_s = 0.0;
  std::vector<double> speed_m_s;
  std::optional<double> mass_kg, rotational_mass_factor;  ///< from the metadata, if given
  std::size_t size() const { return speed_m_s.size(); }
};

PlantLog ReadPlantLog(const std::string& path);
BatteryLog ReadBatteryLog(const std::string& path);  ///< also checks 0 <= soc <= 1
CoastdownLog ReadCoastdownLog(const std::string& path);

/// Writers with the same columns (shortest round-trip numbers); `comments` go first as '# ' lines.
void WritePlantLog(const std::string& path, const PlantLog& log, const std::vector<std::string>& comments = {});
void WriteBatteryLog(const std::string& path, const BatteryLog& log, const std::vector<std::string>& comments = {});
void WriteCoastdownLog(const std::string& path, const CoastdownLog& log, const std::vector<std::string>& comments = {});

}  // namespace velbench::fit
