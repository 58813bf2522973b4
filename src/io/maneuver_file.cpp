// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/maneuver_file.hpp"
#include "velbench/io/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace velbench::io {
namespace {

namespace fs = std::filesystem;

enum class Column { kTime, kOmegaFl, kOmegaFr, kDriveMoment, kPedal, kBrake, kSlope, kSpeed };

struct ColumnSpec {
  std::string_view name;
  Column column;
  bool required;
  double min, max;        // the physical range (maneuver_file.hpp)
  std::string_view unit;  // for the range in messages
};

constexpr ColumnSpec kColumns[] = {
    {"t_s", Column::kTime, true, -kManeuverMaxAbsTime_s, kManeuverMaxAbsTime_s, "s"},
    {"omega_ref_fl_rad_s", Column::kOmegaFl, true, -kManeuverMaxWheelSpeed_rad_s, kManeuverMaxWheelSpeed_rad_s,
     "rad/s"},
    {"omega_ref_fr_rad_s", Column::kOmegaFr, true, -kManeuverMaxWheelSpeed_rad_s, kManeuverMaxWheelSpeed_rad_s,
     "rad/s"},
    {"drive_moment_ref_nm", Column::kDriveMoment, false, -kManeuverMaxMoment_nm, kManeuverMaxMoment_nm, "N*m"},
    {"pedal_pct", Column::kPedal, false, 0.0, 100.0, "%"},
    {"brake_moment_nm", Column::kBrake, false, 0.0, kManeuverMaxMoment_nm, "N*m"},
    {"slope_pct", Column::kSlope, false, -kManeuverMaxSlope_pct, kManeuverMaxSlope_pct, "%"},
    {"speed_m_s", Column::kSpeed, false, -kManeuverMaxSpeed_m_s, kManeuverMaxSpeed_m_s, "m/s"},
};
constexpr std::size_t kColumnCount = std::size(kColumns);
// kColumns[c] describes Column c: rows are indexed by Column.
constexpr bool InColumnOrder() {
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    if (static_cast<std::size_t>(kColumns[i].column) != i) return false;
  }
  return true;
}
static_assert(InColumnOrder(), "kColumns must list the columns in Column order");

// A decoded pedal of exactly 100 % may come out a few ulps above it (raw * 0.1).
constexpr double kPedalSlack_pct = 1e-9;
// candump writes microseconds; two log times 1.7e9 s apart in a double differ from the written
// difference by up to ~2.4e-7 s. Half a microsecond keeps a frame logged at a sample's time in
// that sample.
constexpr double kLogTimeTolerance_s = 0.5e-6;

// One cell of a data row into `x`: what is wrong with it (without file and line, which the
// caller adds), or "" when it is a finite number within its column's physical range.
std::string CellProblem(const ColumnSpec& spec, std::string_view header_name, std::string_view cell, double& x) {
  const std::string column(header_name);
  if (cell.empty()) return column + ": empty cell (a gap in the data)";
  if (!ParseNumber(cell, x)) return column + ": " + Quote(cell) + " is not a number";
  if (!std::isfinite(x)) return column + ": " + Quote(cell) + " is not finite";
  if (spec.column == Column::kBrake && x < 0.0)
    return column + ": " + Shorten(cell) + " is negative; a brake moment is >= 0";
  if (x >= spec.min && x <= spec.max) return {};
  return column + ": " + Shorten(cell) + " is outside " + FormatShortest(spec.min) + ".." + FormatShortest(spec.max) +
         " " + std::string(spec.unit) +
         (spec.column == Column::kPedal ? "" : " (the limit for any car: a typo or a unit slip?)");
}

std::string Accepted() {
  std::string out;
  for (const auto& c : kColumns) {
    out += out.empty() ? "" : ", ";
    out += c.name;
  }
  return out;
}

}  // namespace

ManeuverFileError::ManeuverFileError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(ErrorText(file, line, message)), file_(file), line_(line) {}

double Maneuver::duration_s() const { return t_s.size() < 2 ? 0.0 : t_s.back() - t_s.front(); }

namespace {

// LoadManeuverCsv's state: read into it, returned only once the whole file has passed.
struct ManeuverCsvReader {
  ManeuverCsvReader(const std::string& file, const ManeuverReadOptions& read_options)
      : path(file), options(read_options) {
    std::fill(std::begin(present), std::end(present), -1);
  }

  const std::string& path;
  const ManeuverReadOptions& options;
  int line_no = 0;
  std::string header_line;  // owns the text `header` points into
  std::vector<std::string_view> header;
  std::vector<Column> kind;                  // per header cell
  std::vector<double> values[kColumnCount];  // per Column, in kColumns order
  int present[kColumnCount];                 // header index of each column, -1: absent
  std::string prev_time_text;
  int prev_line = 0;

  [[nodiscard]] ManeuverFileError Error(const std::string& problem) const {
    return ManeuverFileError(path, line_no, problem);
  }
  [[nodiscard]] bool Has(Column c) const { return present[static_cast<std::size_t>(c)] >= 0; }

  void ReadHeader(std::string_view text) {
    header_line = std::string(text);
    header = SplitCells(header_line);
    double dummy = 0.0;
    if (ParseNumber(header.front(), dummy)) {
      throw Error(
          "no header row: the first line is data; expected column names, e.g. "
          "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm (accepted: " +
          Accepted() + ")");
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      const std::string name = Lower(header[i]);
      const auto spec =
          std::find_if(std::begin(kColumns), std::end(kColumns), [&](const ColumnSpec& c) { return c.name == name; });
      if (spec == std::end(kColumns)) throw Error("unknown column " + Quote(header[i]) + "; accepted: " + Accepted());
      const auto index = static_cast<std::size_t>(spec - std::begin(kColumns));
      if (present[index] >= 0) {
        throw Error("column '" + std::string(spec->name) + "' appears twice (cells " +
                    std::to_string(present[index] + 1) + " and " + std::to_string(i + 1) + ")");
      }
      present[index] = static_cast<int>(i);
      kind.push_back(spec->column);
    }
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      if (kColumns[c].required && present[c] < 0) {
        throw Error("missing required column '" + std::string(kColumns[c].name) +
                    "' (required: t_s, omega_ref_fl_rad_s, omega_ref_fr_rad_s)");
      }
    }
    if (!Has(Column::kDriveMoment) && !Has(Column::kPedal)) {
      throw Error("needs drive_moment_ref_nm or pedal_pct (or both): neither column is present");
    }
  }

  // The row's time against the previous row's: strictly later, by at most options.max_gap_s.
  void CheckTime(double time, const std::string& time_text) const {
    const std::vector<double>& t = values[static_cast<std::size_t>(Column::kTime)];
    if (t.empty()) return;
    const std::string previous = " (line " + std::to_string(prev_line) + ")";
    if (time == t.back()) throw Error("duplicate time " + time_text + " s: the same as the previous row" + previous);
    if (time < t.back()) {
      throw Error("unsorted time: " + time_text + " s comes after " + prev_time_text + " s" + previous +
                  "; time must increase strictly");
    }
    if (time - t.back() > options.max_gap_s) {
      throw Error("gap in time of " + FormatShortest(time - t.back()) + " s after t=" + prev_time_text + " s" +
                  previous + "; max_gap_s is " + FormatShortest(options.max_gap_s));
    }
  }

  void ReadRow(std::string_view text) {
    const auto cells = SplitCells(text);
    if (cells.size() != header.size()) {
      throw Error("row has " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    }
    double row[kColumnCount] = {};
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto c = static_cast<std::size_t>(kind[i]);
      if (const std::string problem = CellProblem(kColumns[c], header[i], cells[i], row[c]); !problem.empty()) {
        throw Error(problem);
      }
    }
    const double time = row[static_cast<std::size_t>(Column::kTime)];
    const std::string time_text =
        Shorten(cells[static_cast<std::size_t>(present[static_cast<std::size_t>(Column::kTime)])]);
    CheckTime(time, time_text);
    prev_time_text = time_text;
    prev_line = line_no;
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      if (present[c] >= 0) values[c].push_back(row[c]);
    }
  }

  Maneuver Finish(std::size_t n) {
    auto take = [&](Column c) { return std::move(values[static_cast<std::size_t>(c)]); };
    Maneuver m;
    m.name = fs::path(path).stem().string();
    m.source = path;
    m.has_drive_moment = Has(Column::kDriveMoment);
    m.has_pedal = Has(Column::kPedal);
    m.has_speed = Has(Column::kSpeed);
    m.t_s = take(Column::kTime);
    m.omega_ref_fl_rad_s = take(Column::kOmegaFl);
    m.omega_ref_fr_rad_s = take(Column::kOmegaFr);
    m.drive_moment_ref_nm = take(Column::kDriveMoment);
    m.pedal = take(Column::kPedal);
    for (double& p : m.pedal) p /= 100.0;
    m.brake_moment_nm = Has(Column::kBrake) ? take(Column::kBrake) : std::vector<double>(n, 0.0);
    m.slope_rad = take(Column::kSlope);
    for (double& s : m.slope_rad) s = std::atan(s / 100.0);
    if (!Has(Column::kSlope)) m.slope_rad.assign(n, 0.0);
    m.speed_m_s = take(Column::kSpeed);
    return m;
  }
};

}  // namespace

Maneuver LoadManeuverCsv(const std::string& path, const ManeuverReadOptions& options) {
  if (!(options.max_gap_s > 0.0)) {
    throw ManeuverFileError(path, 0, "max_gap_s must be > 0, got " + FormatShortest(options.max_gap_s));
  }
  std::string why;
  std::ifstream in = OpenCsvFile(path, why);
  if (!why.empty()) throw ManeuverFileError(path, 0, why);
  ManeuverCsvReader reader(path, options);
  ReadHeaderAndRows(in, reader);
  if (in.bad()) throw reader.Error("read error");
  if (reader.header.empty()) throw ManeuverFileError(path, 0, "empty file: no header and no data");
  const std::size_t n = reader.values[static_cast<std::size_t>(Column::kTime)].size();
  if (n < 2) throw ManeuverFileError(path, 0, "a maneuver needs at least two rows, found " + std::to_string(n));
  return reader.Finish(n);
}

namespace {

// The pedal signal, checked: in the DBC, in its message, in %.
const DbcSignal& PedalSignal(const DbcDatabase& dbc, const std::string& message, const std::string& signal,
                             const DbcMessage*& msg) {
  msg = dbc.FindMessage(message);
  if (msg == nullptr) {
    std::string names;
    for (const auto& m : dbc.messages) names += (names.empty() ? "" : ", ") + m.name;
    throw ManeuverFileError(dbc.source, 0, "pedal message '" + message + "' is not in the DBC; it has: " + names);
  }
  const DbcSignal* sig = msg->FindSignal(signal);
  if (sig == nullptr) {
    std::string names;
    for (const auto& s : msg->signals) names += (names.empty() ? "" : ", ") + s.name;
    throw ManeuverFileError(dbc.source, msg->line,
                            "pedal signal '" + signal + "' is not in message '" + message + "'; it has: " + names);
  }
  // The unit is the one check that a wrong signal name (a torque, a counter) cannot pass.
  if (sig->unit != "%") {
    throw ManeuverFileError(
        dbc.source, sig->line,
        "pedal signal '" + message + "." + signal + "' has unit '" + sig->unit + "'; a pedal signal in % is expected");
  }
  return *sig;
}

// A decoded pedal outside 0..100 %: blamed on the log and on the signal's definition, since a
// wrong start bit, byte order or scale in the DBC gives such values from a good log.
ManeuverFileError PedalOutOfRange(const CandumpReadResult& log, const DbcDatabase& dbc, const DbcMessage& msg,
                                  const DbcSignal& sig, double pct, double rel_s, double log_time_s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s.%s = %g %% at %.6f s (log time %.6f) is outside 0..100 %%", msg.name.c_str(),
                sig.name.c_str(), pct, rel_s, log_time_s);
  return ManeuverFileError(log.source, 0,
                           std::string(buf) + "; decoded as the DBC defines it, " +
                               ErrorText(dbc.source, sig.line, "SG_ " + sig.name + " : " + sig.Definition()) +
                               ": check the start bit, length, byte order (@1 Intel, @0 Motorola), sign and scale "
                               "against the log");
}

struct PedalFrames {
  std::vector<double> t_s;  // after the log's first frame, sorted
  std::vector<double> pct;
};

// The message's frames decoded; throws if none can be, or one is outside 0..100 %.
PedalFrames DecodePedalFrames(const CandumpReadResult& log, const DbcDatabase& dbc, const DbcMessage& msg,
                              const DbcSignal& sig, CandumpPedalStats& stats) {
  PedalFrames out;
  const double t0 = log.frames.empty() ? 0.0 : log.frames.front().time_s;
  for (const CanFrame& f : log.frames) {
    if (f.id != msg.id || f.extended != msg.extended || f.remote) continue;
    if (f.len < sig.BytesNeeded()) {
      ++stats.short_frames;
      continue;
    }
    const double pct = sig.Decode(f.data.data(), f.len);
    if (!(pct >= -kPedalSlack_pct && pct <= 100.0 + kPedalSlack_pct)) {
      throw PedalOutOfRange(log, dbc, msg, sig, pct, f.time_s - t0, f.time_s);
    }
    out.t_s.push_back(f.time_s - t0);
    out.pct.push_back(std::clamp(pct, 0.0, 100.0));
  }
  if (out.t_s.empty()) {
    char id[16];
    std::snprintf(id, sizeof id, msg.extended ? "0x%08X" : "0x%03X", static_cast<unsigned>(msg.id));
    std::string why = "no frame of pedal message '" + msg.name + "' (id " + id + (msg.extended ? ", extended" : "") +
                      ") in the log (" + std::to_string(log.frames.size()) + " frames read)";
    if (stats.short_frames > 0) {
      why += "; " + std::to_string(stats.short_frames) + " of its frames are shorter than the " +
             std::to_string(sig.BytesNeeded()) + " bytes '" + sig.name + "' needs";
    }
    throw ManeuverFileError(log.source, 0, why);
  }
  // candump writes in receive order, but a log merged from several sources may not be.
  if (!std::is_sorted(out.t_s.begin(), out.t_s.end())) {
    std::vector<std::size_t> order(out.t_s.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return out.t_s[a] < out.t_s[b]; });
    PedalFrames sorted;
    for (const std::size_t i : order) {
      sorted.t_s.push_back(out.t_s[i]);
      sorted.pct.push_back(out.pct[i]);
    }
    out = std::move(sorted);
  }
  return out;
}

std::string FormatSeconds(double t_s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", t_s);
  return buf;
}

// The part of the maneuver's time range the frames cover: an error when it is none, a warning in
// stats.coverage_warning when it is not all.
void CheckCoverage(const Maneuver& m, const CandumpReadResult& log, CandumpPedalStats& stats) {
  const double t0 = m.t_s.front(), t1 = m.t_s.back();
  stats.covered_from_s = std::max(stats.first_frame_s, t0);
  stats.covered_to_s = std::min(stats.last_frame_s, t1);
  const std::string frames = "the pedal frames lie at " + FormatSeconds(stats.first_frame_s) + ".." +
                             FormatSeconds(stats.last_frame_s) + " s after the log's first frame";
  const std::string maneuver = "the maneuver's " + FormatSeconds(t0) + ".." + FormatSeconds(t1) + " s";
  if (!(stats.covered_to_s - stats.covered_from_s > kLogTimeTolerance_s)) {
    throw ManeuverFileError(log.source, 0,
                            "the log covers none of " + maneuver + " (" + frames + "): every sample would hold one " +
                                "frame's pedal; log times count from the log's first frame, as t_s must");
  }
  if (stats.samples_before_log == 0 && stats.samples_after_log == 0) return;
  const double share = 100.0 * (stats.covered_to_s - stats.covered_from_s) / (t1 - t0);
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.1f %%", share);
  std::string w = "pedal log covers only " + FormatSeconds(stats.covered_from_s) + ".." +
                  FormatSeconds(stats.covered_to_s) + " s of " + maneuver + " (" + pct + ")";
  if (stats.samples_before_log > 0) {
    w += "; " + std::to_string(stats.samples_before_log) + " samples before it take its first frame's pedal";
  }
  if (stats.samples_after_log > 0) {
    w += "; " + std::to_string(stats.samples_after_log) + " samples after it hold its last frame's pedal";
  }
  stats.coverage_warning = w;
}

}  // namespace

CandumpPedalStats ApplyCandumpPedal(Maneuver& maneuver, const CandumpReadResult& log, const DbcDatabase& dbc,
                                    const std::string& message, const std::string& signal) {
  const DbcMessage* msg = nullptr;
  const DbcSignal& sig = PedalSignal(dbc, message, signal, msg);
  CandumpPedalStats stats;
  const PedalFrames frames = DecodePedalFrames(log, dbc, *msg, sig, stats);
  stats.frames_used = static_cast<int>(frames.t_s.size());
  stats.first_frame_s = frames.t_s.front();
  stats.last_frame_s = frames.t_s.back();

  std::vector<double> pedal(maneuver.t_s.size());
  for (std::size_t i = 0; i < maneuver.t_s.size(); ++i) {
    const double t = maneuver.t_s[i];
    const auto after = std::upper_bound(frames.t_s.begin(), frames.t_s.end(), t + kLogTimeTolerance_s);
    const std::size_t k = after == frames.t_s.begin() ? 0 : static_cast<std::size_t>(after - frames.t_s.begin()) - 1;
    if (after == frames.t_s.begin()) ++stats.samples_before_log;
    if (t > frames.t_s.back() + kLogTimeTolerance_s) ++stats.samples_after_log;
    pedal[i] = frames.pct[k] / 100.0;
  }
  CheckCoverage(maneuver, log, stats);
  maneuver.pedal = std::move(pedal);
  maneuver.has_pedal = true;
  return stats;
}

}  // namespace velbench::io
