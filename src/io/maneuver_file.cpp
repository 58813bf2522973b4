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
};

constexpr ColumnSpec kColumns[] = {
    {"t_s", Column::kTime, true},
    {"omega_ref_fl_rad_s", Column::kOmegaFl, true},
    {"omega_ref_fr_rad_s", Column::kOmegaFr, true},
    {"drive_moment_ref_nm", Column::kDriveMoment, false},
    {"pedal_pct", Column::kPedal, false},
    {"brake_moment_nm", Column::kBrake, false},
    {"slope_pct", Column::kSlope, false},
    {"speed_m_s", Column::kSpeed, false},
};
constexpr std::size_t kColumnCount = std::size(kColumns);

// A decoded pedal of exactly 100 % may come out a few ulps above it (raw * 0.1).
constexpr double kPedalSlack_pct = 1e-9;
// candump writes microseconds; two log times 1.7e9 s apart in a double differ from the written
// difference by up to ~2.4e-7 s. Half a microsecond keeps a frame logged at a sample's time in
// that sample.
constexpr double kLogTimeTolerance_s = 0.5e-6;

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

Maneuver LoadManeuverCsv(const std::string& path, const ManeuverReadOptions& options) {
  if (!(options.max_gap_s > 0.0)) {
    throw ManeuverFileError(path, 0, "max_gap_s must be > 0, got " + FormatShortest(options.max_gap_s));
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ManeuverFileError(path, 0, "no such file");
  if (fs::is_directory(path, ec)) throw ManeuverFileError(path, 0, "is a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ManeuverFileError(path, 0, "cannot open for reading");

  // Read into locals, returned only once the whole file has passed.
  std::string header_line;  // owns the text `header` points into
  std::vector<std::string_view> header;
  std::vector<Column> kind;                       // per header cell
  std::vector<double> values[kColumnCount];       // per Column, in kColumns order
  int present[kColumnCount];                      // header index of each column, -1: absent
  std::fill(std::begin(present), std::end(present), -1);
  std::string prev_time_text;
  int prev_line = 0;

  int line_no = 0;
  auto error = [&](const std::string& problem) { return ManeuverFileError(path, line_no, problem); };
  SignificantLines lines(in);
  std::string_view text;
  while (lines.Next(text)) {
    line_no = lines.line();

    if (header.empty()) {
      header_line = std::string(text);
      header = SplitCells(header_line);
      double dummy = 0.0;
      if (ParseNumber(header.front(), dummy)) {
        throw error("no header row: the first line is data; expected column names, e.g. "
                    "t_s,omega_ref_fl_rad_s,omega_ref_fr_rad_s,drive_moment_ref_nm (accepted: " + Accepted() + ")");
      }
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string name = Lower(header[i]);
        const auto spec = std::find_if(std::begin(kColumns), std::end(kColumns),
                                       [&](const ColumnSpec& c) { return c.name == name; });
        if (spec == std::end(kColumns)) {
          throw error("unknown column '" + std::string(header[i]) + "'; accepted: " + Accepted());
        }
        const auto index = static_cast<std::size_t>(spec - std::begin(kColumns));
        if (present[index] >= 0) {
          throw error("column '" + std::string(spec->name) + "' appears twice (cells " +
                      std::to_string(present[index] + 1) + " and " + std::to_string(i + 1) + ")");
        }
        present[index] = static_cast<int>(i);
        kind.push_back(spec->column);
      }
      for (std::size_t c = 0; c < kColumnCount; ++c) {
        if (kColumns[c].required && present[c] < 0) {
          throw error("missing required column '" + std::string(kColumns[c].name) +
                      "' (required: t_s, omega_ref_fl_rad_s, omega_ref_fr_rad_s)");
        }
      }
      if (present[static_cast<std::size_t>(Column::kDriveMoment)] < 0 &&
          present[static_cast<std::size_t>(Column::kPedal)] < 0) {
        throw error("needs drive_moment_ref_nm or pedal_pct (or both): neither column is present");
      }
      continue;
    }

    const auto cells = SplitCells(text);
    if (cells.size() != header.size()) {
      throw error("row has " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    }
    double row[kColumnCount] = {};
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string column(header[i]);
      double x = 0.0;
      if (cells[i].empty()) throw error(column + ": empty cell (a gap in the data)");
      if (!ParseNumber(cells[i], x)) throw error(column + ": '" + std::string(cells[i]) + "' is not a number");
      if (!std::isfinite(x)) throw error(column + ": '" + std::string(cells[i]) + "' is not finite");
      if (kind[i] == Column::kPedal && !(x >= 0.0 && x <= 100.0)) {
        throw error(column + ": " + std::string(cells[i]) + " is outside 0..100 %");
      }
      if (kind[i] == Column::kBrake && x < 0.0) {
        throw error(column + ": " + std::string(cells[i]) + " is negative; a brake moment is >= 0");
      }
      row[static_cast<std::size_t>(kind[i])] = x;
    }
    const double time = row[static_cast<std::size_t>(Column::kTime)];
    const std::string time_text(cells[static_cast<std::size_t>(present[static_cast<std::size_t>(Column::kTime)])]);
    std::vector<double>& t = values[static_cast<std::size_t>(Column::kTime)];
    if (!t.empty()) {
      const std::string previous = " (line " + std::to_string(prev_line) + ")";
      if (time == t.back()) {
        throw error("duplicate time " + time_text + " s: the same as the previous row" + previous);
      }
      if (time < t.back()) {
        throw error("unsorted time: " + time_text + " s comes after " + prev_time_text + " s" + previous +
                    "; time must increase strictly");
      }
      if (time - t.back() > options.max_gap_s) {
        throw error("gap in time of " + FormatShortest(time - t.back()) + " s after t=" + prev_time_text + " s" +
                    previous + "; max_gap_s is " + FormatShortest(options.max_gap_s));
      }
    }
    prev_time_text = time_text;
    prev_line = line_no;
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      if (present[c] >= 0) values[c].push_back(row[c]);
    }
  }
  if (in.bad()) throw error("read error");
  if (header.empty()) throw ManeuverFileError(path, 0, "empty file: no header and no data");
  const std::size_t n = values[static_cast<std::size_t>(Column::kTime)].size();
  if (n < 2) {
    throw ManeuverFileError(path, 0, "a maneuver needs at least two rows, found " + std::to_string(n));
  }

  auto take = [&](Column c) { return std::move(values[static_cast<std::size_t>(c)]); };
  auto has = [&](Column c) { return present[static_cast<std::size_t>(c)] >= 0; };
  Maneuver m;
  m.name = fs::path(path).stem().string();
  m.source = path;
  m.has_drive_moment = has(Column::kDriveMoment);
  m.has_pedal = has(Column::kPedal);
  m.has_speed = has(Column::kSpeed);
  m.t_s = take(Column::kTime);
  m.omega_ref_fl_rad_s = take(Column::kOmegaFl);
  m.omega_ref_fr_rad_s = take(Column::kOmegaFr);
  m.drive_moment_ref_nm = take(Column::kDriveMoment);
  m.pedal = take(Column::kPedal);
  for (double& p : m.pedal) p /= 100.0;
  m.brake_moment_nm = has(Column::kBrake) ? take(Column::kBrake) : std::vector<double>(n, 0.0);
  m.slope_rad = take(Column::kSlope);
  for (double& s : m.slope_rad) s = std::atan(s / 100.0);
  if (!has(Column::kSlope)) m.slope_rad.assign(n, 0.0);
  m.speed_m_s = take(Column::kSpeed);
  return m;
}

CandumpPedalStats ApplyCandumpPedal(Maneuver& maneuver, const CandumpReadResult& log, const DbcDatabase& dbc,
                                    const std::string& message, const std::string& signal) {
  const DbcMessage* msg = dbc.FindMessage(message);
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
    throw ManeuverFileError(dbc.source, sig->line, "pedal signal '" + message + "." + signal + "' has unit '" +
                                                       sig->unit + "'; a pedal signal in % is expected");
  }

  CandumpPedalStats stats;
  std::vector<double> frame_t, frame_pct;
  const double t0 = log.frames.empty() ? 0.0 : log.frames.front().time_s;
  for (const CanFrame& f : log.frames) {
    if (f.id != msg->id || f.extended != msg->extended || f.remote) continue;
    if (f.len < sig->BytesNeeded()) {
      ++stats.short_frames;
      continue;
    }
    const double pct = sig->Decode(f.data.data(), f.len);
    const double rel = f.time_s - t0;
    if (!(pct >= -kPedalSlack_pct && pct <= 100.0 + kPedalSlack_pct)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s.%s = %g %% at %.6f s (log time %.6f) is outside 0..100 %%",
                    message.c_str(), signal.c_str(), pct, rel, f.time_s);
      throw ManeuverFileError(log.source, 0, buf);
    }
    frame_t.push_back(rel);
    frame_pct.push_back(std::clamp(pct, 0.0, 100.0));
  }
  if (frame_t.empty()) {
    char id[16];
    std::snprintf(id, sizeof id, msg->extended ? "0x%08X" : "0x%03X", static_cast<unsigned>(msg->id));
    std::string why = "no frame of pedal message '" + message + "' (id " + id + (msg->extended ? ", extended" : "") +
                      ") in the log (" + std::to_string(log.frames.size()) + " frames read)";
    if (stats.short_frames > 0) {
      why += "; " + std::to_string(stats.short_frames) + " of its frames are shorter than the " +
             std::to_string(sig->BytesNeeded()) + " bytes '" + signal + "' needs";
    }
    throw ManeuverFileError(log.source, 0, why);
  }
  // candump writes in receive order, but a log merged from several sources may not be.
  if (!std::is_sorted(frame_t.begin(), frame_t.end())) {
    std::vector<std::size_t> order(frame_t.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return frame_t[a] < frame_t[b]; });
    std::vector<double> t_sorted, p_sorted;
    for (const std::size_t i : order) {
      t_sorted.push_back(frame_t[i]);
      p_sorted.push_back(frame_pct[i]);
    }
    frame_t = std::move(t_sorted);
    frame_pct = std::move(p_sorted);
  }
  stats.frames_used = static_cast<int>(frame_t.size());
  stats.first_frame_s = frame_t.front();
  stats.last_frame_s = frame_t.back();

  std::vector<double> pedal(maneuver.t_s.size());
  for (std::size_t i = 0; i < maneuver.t_s.size(); ++i) {
    const double t = maneuver.t_s[i];
    const auto after = std::upper_bound(frame_t.begin(), frame_t.end(), t + kLogTimeTolerance_s);
    const std::size_t k = after == frame_t.begin() ? 0 : static_cast<std::size_t>(after - frame_t.begin()) - 1;
    if (after == frame_t.begin()) ++stats.samples_before_log;
    if (t > frame_t.back() + kLogTimeTolerance_s) ++stats.samples_after_log;
    pedal[i] = frame_pct[k] / 100.0;
  }
  maneuver.pedal = std::move(pedal);
  maneuver.has_pedal = true;
  return stats;
}

}  // namespace velbench::io
