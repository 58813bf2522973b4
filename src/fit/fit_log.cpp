// SPDX-License-Identifier: Apache-2.0
// Identification logs: strict CSV reading (rules and columns in fit_log.hpp).
#include "velbench/fit/fit_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <utility>

#include "velbench/io/physical_limits.hpp"
#include "velbench/io/text_fields.hpp"

namespace velbench::fit {
namespace {

namespace fs = std::filesystem;

// A step further than this from the median step is a gap or a duplicate (fit_log.hpp).
constexpr double kStepTolerance = 0.01;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void WriteLog(const std::string& path, const std::vector<std::string>& comments,
              const std::vector<std::string>& columns, const std::vector<const std::vector<double>*>& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FitLogError(path, 0, "cannot open for writing");
  for (const auto& c : comments) out << "# " << c << '\n';
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  const std::size_t n = data.front()->size();
  std::string row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    for (std::size_t c = 0; c < data.size(); ++c) {
      if (c) row += ',';
      row += io::FormatShortest((*data[c])[i]);
    }
    row += '\n';
    out << row;
  }
  out.flush();
  if (!out) throw FitLogError(path, 0, "write failed");
}

}  // namespace

FitLogError::FitLogError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(io::ErrorText(file, line, message)), file_(file), line_(line) {}

bool CsvLog::Has(const std::string& column) const {
  return std::find(columns.begin(), columns.end(), column) != columns.end();
}

const std::vector<double>& CsvLog::Column(const std::string& column) const {
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) throw FitLogError(source, 0, "no column '" + column + "'");
  return values[static_cast<std::size_t>(it - columns.begin())];
}

double CsvLog::step_s() const {
  const auto& t = Column("time_s");
  return (t.back() - t.front()) / static_cast<double>(t.size() - 1);
}

namespace {

// ReadCsvLog's state: the log being read, its accepted columns and the current line.
struct CsvLogReader {
  const std::string& path;
  std::size_t required_count;  // time_s and the required columns lead `accepted`
  std::vector<std::string> accepted;
  CsvLog log;
  int line_no = 0;
  bool header_done = false;

  [[nodiscard]] FitLogError Error(const std::string& problem) const { return FitLogError(path, line_no, problem); }

  // Metadata only before the header; later comments are plain comments.
  void ReadComment(std::string_view text) {
    const auto colon = text.find(':');
    if (header_done || colon == std::string_view::npos) return;
    const std::string key = io::Lower(io::Trim(text.substr(1, colon - 1)));
    double value = 0.0;
    // Prose with a colon is a comment: a metadata line is one word, a colon and a finite number.
    // (A misspelt value then goes missing and the fit that needs it says so by name.)
    if (key.empty() || key.find(' ') != std::string::npos) return;
    if (!io::ParseNumber(io::Trim(text.substr(colon + 1)), value) || !std::isfinite(value)) return;
    log.metadata[key] = value;
  }

  void ReadHeader(const std::vector<std::string_view>& cells) {
    double dummy = 0.0;
    if (io::ParseNumber(cells.front(), dummy)) {
      throw Error("no header row: the first line is data; expected the columns " + JoinNames(accepted));
    }
    for (const auto cell : cells) {
      const std::string name = io::Lower(cell);
      if (std::find(accepted.begin(), accepted.end(), name) == accepted.end()) {
        throw Error("unknown column " + io::Quote(cell) + "; accepted: " + JoinNames(accepted));
      }
      if (log.Has(name)) throw Error("column " + io::Quote(name) + " appears twice");
      log.columns.push_back(name);
    }
    std::vector<std::string> missing;
    for (std::size_t r = 0; r < required_count; ++r) {
      if (!log.Has(accepted[r])) missing.push_back(accepted[r]);
    }
    if (!missing.empty()) throw Error("missing column(s) " + JoinNames(missing));
    log.values.resize(log.columns.size());
    header_done = true;
  }

  void ReadRow(const std::vector<std::string_view>& cells) {
    if (cells.size() != log.columns.size()) {
      throw Error("expected " + std::to_string(log.columns.size()) + " cells, found " + std::to_string(cells.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double value = 0.0;
      if (!io::ParseNumber(cells[c], value)) {
        throw Error("column " + log.columns[c] + ": " + io::Quote(cells[c]) + " is not a number");
      }
      if (!std::isfinite(value))
        throw Error("column " + log.columns[c] + ": value is not finite (" + io::Shorten(cells[c]) + ")");
      log.values[c].push_back(value);
    }
    log.lines.push_back(line_no);
  }
};

// Time: |t| <= io::kMaxAbsTraceTime_s (steps and the period stay finite: -1e308..1e308 gave an
// infinite sample period), strictly increasing, then uniform within kStepTolerance of the median step.
void CheckUniformTime(const std::string& path, const CsvLog& log) {
  const auto& t = log.Column("time_s");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::abs(t[i]) > io::kMaxAbsTraceTime_s) {
      throw FitLogError(path, log.lines[i],
                        "time_s " + io::FormatShortest(t[i]) + " is outside +-" +
                            io::FormatShortest(io::kMaxAbsTraceTime_s) + " s (31.7 years: a typo or a unit slip?)");
    }
  }
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    steps[i - 1] = t[i] - t[i - 1];
    if (!(steps[i - 1] > 0.0)) {
      throw FitLogError(path, log.lines[i],
                        "time_s not increasing (" + io::FormatShortest(t[i]) + " after " +
                            io::FormatShortest(t[i - 1]) + " on line " + std::to_string(log.lines[i - 1]) + ")");
    }
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (std::abs(steps[i] - median) > kStepTolerance * median) {
      throw FitLogError(path, log.lines[i + 1],
                        "time step " + io::FormatShortest(steps[i]) + " s (from line " + std::to_string(log.lines[i]) +
                            ") differs from the sample period " + io::FormatShortest(median) +
                            " s: gap or irregular sampling; the fits need uniformly sampled logs");
    }
  }
}

}  // namespace

CsvLog ReadCsvLog(const std::string& path, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FitLogError(path, 0, "no such file");
  if (fs::is_directory(path, ec)) throw FitLogError(path, 0, "is a directory, not a CSV log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FitLogError(path, 0, "cannot open for reading");

  CsvLogReader reader{path, 1 + required.size(), {"time_s"}, {}};
  reader.accepted.insert(reader.accepted.end(), required.begin(), required.end());
  reader.accepted.insert(reader.accepted.end(), optional.begin(), optional.end());
  reader.log.source = path;
  io::LineReader lines(in);
  std::string_view raw;
  while (lines.Next(raw)) {
    ++reader.line_no;
    if (reader.line_no == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);
    const std::string_view text = io::Trim(raw);
    if (text.empty()) continue;
    if (text.front() == '#') {
      reader.ReadComment(text);
    } else if (!reader.header_done) {
      reader.ReadHeader(io::SplitCells(text));
    } else {
      reader.ReadRow(io::SplitCells(text));
    }
  }
  if (!reader.header_done) throw FitLogError(path, 0, "empty log: no header row");
  if (reader.log.rows() < 3)
    throw FitLogError(path, 0, "only " + std::to_string(reader.log.rows()) + " data rows; a fit needs many more");
  CheckUniformTime(path, reader.log);
  return std::move(reader.log);
}

PlantLog ReadPlantLog(const std::string& path) {
  const CsvLog csv =
      ReadCsvLog(path, {"machine_moment_nm", "side_moment_nm", "omega_machine_rad_s"}, {"omega_hub_rad_s"});
  PlantLog log;
  log.source = path;
  log.step_s = csv.step_s();
  log.machine_moment_nm = csv.Column("machine_moment_nm");
  log.side_moment_nm = csv.Column("side_moment_nm");
  log.omega_machine_rad_s = csv.Column("omega_machine_rad_s");
  if (csv.Has("omega_hub_rad_s")) log.omega_hub_rad_s = csv.Column("omega_hub_rad_s");
  return log;
}

BatteryLog ReadBatteryLog(const std::string& path) {
  const CsvLog csv = ReadCsvLog(path, {"current_a", "voltage_v", "soc"}, {});
  BatteryLog log;
  log.source = path;
  log.step_s = csv.step_s();
  log.current_a = csv.Column("current_a");
  log.voltage_v = csv.Column("voltage_v");
  log.soc = csv.Column("soc");
  for (std::size_t i = 0; i < log.soc.size(); ++i) {
    if (log.soc[i] < 0.0 || log.soc[i] > 1.0) {
      throw FitLogError(path, csv.lines[i],
                        "soc " + io::FormatShortest(log.soc[i]) + " outside [0, 1] (a fraction, not %)");
    }
  }
  return log;
}

CoastdownLog ReadCoastdownLog(const std::string& path) {
  const CsvLog csv = ReadCsvLog(path, {"speed_m_s"}, {});
  CoastdownLog log;
  log.source = path;
  log.step_s = csv.step_s();
  log.speed_m_s = csv.Column("speed_m_s");
  if (auto it = csv.metadata.find("mass_kg"); it != csv.metadata.end()) log.mass_kg = it->second;
  if (auto it = csv.metadata.find("rotational_mass_factor"); it != csv.metadata.end())
    log.rotational_mass_factor = it->second;
  return log;
}

namespace {
std::vector<double> TimeAxis(std::size_t n, double step_s) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * step_s;
  return t;
}
}  // namespace

void WritePlantLog(const std::string& path, const PlantLog& log, const std::vector<std::string>& comments) {
  const auto t = TimeAxis(log.size(), log.step_s);
  std::vector<std::string> cols = {"time_s", "machine_moment_nm", "side_moment_nm", "omega_machine_rad_s"};
  std::vector<const std::vector<double>*> data = {&t, &log.machine_moment_nm, &log.side_moment_nm,
                                                  &log.omega_machine_rad_s};
  if (!log.omega_hub_rad_s.empty()) {
    cols.emplace_back("omega_hub_rad_s");
    data.push_back(&log.omega_hub_rad_s);
  }
  WriteLog(path, comments, cols, data);
}

void WriteBatteryLog(const std::string& path, const BatteryLog& log, const std::vector<std::string>& comments) {
  const auto t = TimeAxis(log.size(), log.step_s);
  WriteLog(path, comments, {"time_s", "current_a", "voltage_v", "soc"}, {&t, &log.current_a, &log.voltage_v, &log.soc});
}

void WriteCoastdownLog(const std::string& path, const CoastdownLog& log, const std::vector<std::string>& comments) {
  const auto t = TimeAxis(log.size(), log.step_s);
  std::vector<std::string> all = comments;
  if (log.mass_kg) all.push_back("mass_kg: " + io::FormatShortest(*log.mass_kg));
  if (log.rotational_mass_factor)
    all.push_back("rotational_mass_factor: " + io::FormatShortest(*log.rotational_mass_factor));
  WriteLog(path, all, {"time_s", "speed_m_s"}, {&t, &log.speed_m_s});
}

}  // namespace velbench::fit
