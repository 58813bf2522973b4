// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/drive_cycle.hpp"
#include "velbench/io/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string_view>

#include "velbench/io/config_path.hpp"
#include "velbench/io/physical_limits.hpp"

namespace velbench::io {
namespace {

namespace fs = std::filesystem;

// The dissertation's "WLTP class 2" on the roller bench is the 3-phase version (low, medium,
// high): class 2 up to the standstill at 1477 s, without the extra-high phase.
constexpr double kClass2ThreePhaseEnd_s = 1477.0;
constexpr const char* kClass2ThreePhase = "wltc_class2_3phase";

// Physical limits of a drive cycle: io/physical_limits.hpp (docs/drive-cycles.md).
const double kMaxSlope_rad = std::atan(kMaxGradePct / 100.0);

std::string GradeText(double slope_rad) {
  return FormatShortest(std::round(1000.0 * std::tan(slope_rad)) / 10.0) + " %";
}

enum class Quantity { kTime, kSpeed, kRoad };
enum class Road { kNone, kSlopePct, kSlopeRad, kElevation };

struct ColumnKind {
  std::string_view name;
  Quantity quantity;
  double to_si;  ///< factor to s or m/s (road columns convert themselves)
  Road road;
};

// km/h and mph are exact by definition (1 mph = 1609.344 m / 3600 s).
constexpr ColumnKind kColumns[] = {
    {"time_s", Quantity::kTime, 1.0, Road::kNone},
    {"time_min", Quantity::kTime, 60.0, Road::kNone},
    {"speed_kmh", Quantity::kSpeed, 1.0 / 3.6, Road::kNone},
    {"speed_mps", Quantity::kSpeed, 1.0, Road::kNone},
    {"speed_mph", Quantity::kSpeed, 1609.344 / 3600.0, Road::kNone},
    {"slope_pct", Quantity::kRoad, 1.0, Road::kSlopePct},
    {"slope_rad", Quantity::kRoad, 1.0, Road::kSlopeRad},
    {"elevation_m", Quantity::kRoad, 1.0, Road::kElevation},
};

std::string Accepted(Quantity q) {
  std::string out;
  for (const auto& c : kColumns) {
    if (c.quantity != q) continue;
    if (!out.empty()) out += ", ";
    out += c.name;
  }
  return out;
}

std::string AllAccepted() {
  return Accepted(Quantity::kTime) + ", " + Accepted(Quantity::kSpeed) + ", " + Accepted(Quantity::kRoad);
}

std::string JoinQuoted(const std::vector<std::string_view>& cells) {
  std::string out;
  for (const auto& c : cells) {
    if (!out.empty()) out += ", ";
    out += Quote(c);
  }
  return out;
}

// Index i of the interval [t_i, t_{i+1}) holding x; the last interval also holds t_n.
// Requires t.size() >= 2 and t_0 <= x <= t_n.
std::size_t IntervalIndex(const std::vector<double>& t, double x) {
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t after = static_cast<std::size_t>(it - t.begin());
  return std::min(after == 0 ? 0 : after - 1, t.size() - 2);
}

double Interpolate(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (y.empty()) return 0.0;
  if (y.size() == 1 || x <= t.front()) return y.front();
  if (x >= t.back()) return y.back();
  const std::size_t i = IntervalIndex(t, x);
  const double w = (x - t[i]) / (t[i + 1] - t[i]);
  return y[i] + w * (y[i + 1] - y[i]);
}

// Elevation -> slope angle per interval, over the distance travelled in it (trapezoidal, the same
// rule as DistanceM). Where the vehicle stands (zero distance) the gradient is undefined: 0 there.
// Each interval's slope is stored at the sample that starts it; the last sample repeats the last
// interval's slope. A grade beyond kMaxGradePct is an error naming the row that ends the interval.
std::vector<double> SlopeFromElevation(const std::string& path, const std::vector<int>& lines,
                                       const std::vector<double>& t, const std::vector<double>& v,
                                       const std::vector<double>& h) {
  std::vector<double> slope(t.size(), 0.0);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double ds = 0.5 * (v[i] + v[i + 1]) * (t[i + 1] - t[i]);
    slope[i] = ds > 0.0 ? std::atan((h[i + 1] - h[i]) / ds) : 0.0;
    if (std::abs(slope[i]) > kMaxSlope_rad) {
      throw DriveCycleError(path, lines[i + 1],
                            "elevation_m: " + FormatShortest(h[i]) + " -> " + FormatShortest(h[i + 1]) + " m over " +
                                FormatShortest(std::round(10.0 * ds) / 10.0) + " m travelled (line " +
                                std::to_string(lines[i]) + " to this one) is a grade of " + GradeText(slope[i]) +
                                "; grades beyond " + FormatShortest(kMaxGradePct) +
                                " % are more than a car climbs (a typo, or elevation noise to smooth)");
    }
  }
  slope.back() = slope[slope.size() - 2];
  return slope;
}

}  // namespace

DriveCycleError::DriveCycleError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(ErrorText(file, line, message)), file_(file), line_(line) {}

double DriveCycle::duration_s() const { return time_s.size() < 2 ? 0.0 : time_s.back() - time_s.front(); }

double DriveCycle::DistanceM() const {
  double d = 0.0;
  for (std::size_t i = 0; i + 1 < time_s.size(); ++i) {
    d += 0.5 * (speed_mps[i] + speed_mps[i + 1]) * (time_s[i + 1] - time_s[i]);
  }
  return d;
}

double DriveCycle::SpeedAt(double t_s) const { return Interpolate(time_s, speed_mps, t_s); }

double DriveCycle::AccelerationAt(double t_s) const {
  // Outside the cycle the speed holds, so the acceleration is 0 (the NaN test keeps NaN out).
  if (time_s.size() < 2 || !(t_s >= time_s.front() && t_s <= time_s.back())) return 0.0;
  const std::size_t i = IntervalIndex(time_s, t_s);
  return (speed_mps[i + 1] - speed_mps[i]) / (time_s[i + 1] - time_s[i]);
}

double DriveCycle::SlopeAt(double t_s) const { return Interpolate(time_s, slope_rad, t_s); }

DriveCycle DriveCycle::Truncated(double end_s, const std::string& new_name) const {
  const auto keep = static_cast<std::size_t>(std::upper_bound(time_s.begin(), time_s.end(), end_s) - time_s.begin());
  if (keep < 2) {
    throw DriveCycleError(source, 0,
                          "'" + name + "' truncated at " + FormatShortest(end_s) + " s keeps fewer than two samples");
  }
  DriveCycle out;
  out.name = new_name;
  out.source = source;
  out.time_s.assign(time_s.begin(), time_s.begin() + static_cast<std::ptrdiff_t>(keep));
  out.speed_mps.assign(speed_mps.begin(), speed_mps.begin() + static_cast<std::ptrdiff_t>(keep));
  if (!slope_rad.empty()) {
    out.slope_rad.assign(slope_rad.begin(), slope_rad.begin() + static_cast<std::ptrdiff_t>(keep));
  }
  return out;
}

std::vector<std::string> ShippedDriveCycles() {
  return {"wltc_class1", "wltc_class2", kClass2ThreePhase, "wltc_class3a", "wltc_class3b", "nedc"};
}

namespace {

// One data row's values in SI units (road: slope in rad, or elevation in m until all speeds are known).
struct CycleRow {
  double time_s = 0.0, speed_m_s = 0.0, road = 0.0;
};

// LoadDriveCycleCsv's state: everything is read into it and only returned once the whole file has
// passed, so a caller never sees a half-read cycle.
struct CycleCsvReader {
  explicit CycleCsvReader(const std::string& file) : path(file) {}

  const std::string& path;
  int line_no = 0;
  std::vector<std::string_view> header;
  std::string header_line;               // owns the text `header` points into
  std::vector<const ColumnKind*> kinds;  // per header column
  int time_col = -1, speed_col = -1, road_col = -1;
  std::vector<double> t, v, road;
  std::vector<int> lines_of_rows;  // the file line of each sample, for errors found after reading
  std::string prev_time_text;
  int prev_line = 0;

  [[nodiscard]] DriveCycleError Error(const std::string& problem) const {
    return DriveCycleError(path, line_no, problem);
  }

  void ReadHeader(std::string_view text) {
    header_line = std::string(text);
    header = SplitCells(header_line);
    double dummy = 0.0;
    if (ParseNumber(header.front(), dummy)) {
      throw Error(
          "no header row: the first line is data; expected column names, e.g. time_s,speed_kmh "
          "(accepted: " +
          AllAccepted() + ")");
    }
    std::vector<std::string_view> unknown;
    for (std::size_t i = 0; i < header.size(); ++i) {
      const std::string name = Lower(header[i]);
      const auto kind =
          std::find_if(std::begin(kColumns), std::end(kColumns), [&](const ColumnKind& c) { return c.name == name; });
      kinds.push_back(kind == std::end(kColumns) ? nullptr : kind);
      if (kind == std::end(kColumns)) {
        unknown.push_back(header[i]);
        continue;
      }
      int& col = kind->quantity == Quantity::kTime    ? time_col
                 : kind->quantity == Quantity::kSpeed ? speed_col
                                                      : road_col;
      if (col >= 0) {
        throw Error("columns '" + std::string(header[static_cast<std::size_t>(col)]) + "' and '" +
                    std::string(header[i]) + "' give the same quantity; keep one");
      }
      col = static_cast<int>(i);
    }
    // Missing time/speed first: an unknown column is most often the misspelt missing one.
    if (time_col < 0 || speed_col < 0) {
      const Quantity q = time_col < 0 ? Quantity::kTime : Quantity::kSpeed;
      throw Error(std::string("no ") + (q == Quantity::kTime ? "time" : "speed") + " column; found " +
                  JoinQuoted(header) + "; accepted: " + Accepted(q));
    }
    // Rejected rather than ignored: a misspelt road column would silently mean a level road.
    if (!unknown.empty()) throw Error("unknown column " + JoinQuoted(unknown) + "; accepted: " + AllAccepted());
  }

  // Cell i of a row, already a finite number x, converted and range-checked into `row`.
  void ReadCell(std::size_t i, std::string_view cell, double x, CycleRow& row) const {
    const std::string column(header[i]);
    const ColumnKind& kind = *kinds[i];
    if (static_cast<int>(i) == time_col) {
      row.time_s = x * kind.to_si;
      if (!(std::abs(row.time_s) <= kMaxAbsTraceTime_s)) {
        throw Error(column + ": " + Shorten(cell) + " is " + FormatShortest(row.time_s) +
                    " s; times must lie within +-1e9 s (31.7 years)");
      }
    } else if (static_cast<int>(i) == speed_col) {
      if (x < 0.0) throw Error(column + ": " + Shorten(cell) + " is negative; speed must be >= 0");
      row.speed_m_s = x * kind.to_si;
      if (!(row.speed_m_s <= kMaxVehicleSpeed_m_s)) {
        throw Error(column + ": " + Shorten(cell) + " is above 540 km/h (150 m/s), more than a road vehicle drives");
      }
    } else if (kind.road == Road::kSlopePct || kind.road == Road::kSlopeRad) {
      row.road = kind.road == Road::kSlopePct ? std::atan(x / 100.0) : x;
      if (!(std::abs(row.road) <= kMaxSlope_rad)) {
        throw Error(
            column + ": " + Shorten(cell) + " is a grade of " +
            (std::abs(x) < std::numbers::pi / 2 || kind.road == Road::kSlopePct ? GradeText(row.road) : "over 100 %") +
            "; grades beyond " + FormatShortest(kMaxGradePct) + " % are more than a car climbs");
      }
    } else {
      row.road = x;  // elevation: turned into slope once all speeds are known
    }
  }

  void ReadRow(std::string_view text) {
    const auto cells = SplitCells(text);
    if (cells.size() != header.size()) {
      throw Error("row has " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    }
    CycleRow row;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string column(header[i]);
      double x = 0.0;
      if (!ParseNumber(cells[i], x)) throw Error(column + ": " + Quote(cells[i]) + " is not a number");
      if (!std::isfinite(x)) throw Error(column + ": " + Quote(cells[i]) + " is not finite");
      ReadCell(i, cells[i], x, row);
    }
    // Compared in seconds, the unit every later division by dt uses.
    const std::string time_text = Shorten(cells[static_cast<std::size_t>(time_col)]);
    if (!t.empty() && !(row.time_s > t.back())) {
      throw Error("time " + time_text + " is not after the previous row's " + prev_time_text + " (line " +
                  std::to_string(prev_line) + "); time must increase strictly");
    }
    prev_time_text = time_text;
    prev_line = line_no;
    lines_of_rows.push_back(line_no);
    t.push_back(row.time_s);
    v.push_back(row.speed_m_s);
    if (road_col >= 0) road.push_back(row.road);
  }

  DriveCycle Finish() {
    DriveCycle c;
    c.name = fs::path(path).stem().string();
    c.source = path;
    if (road_col >= 0) {
      const bool elevation = kinds[static_cast<std::size_t>(road_col)]->road == Road::kElevation;
      c.slope_rad = elevation ? SlopeFromElevation(path, lines_of_rows, t, v, road) : std::move(road);
    }
    c.time_s = std::move(t);
    c.speed_mps = std::move(v);
    return c;
  }
};

}  // namespace

DriveCycle LoadDriveCycleCsv(const std::string& path) {
  std::string why;
  std::ifstream in = OpenCsvFile(path, why);
  if (!why.empty()) throw DriveCycleError(path, 0, why);
  CycleCsvReader reader(path);
  ReadHeaderAndRows(in, reader);
  if (in.bad()) throw reader.Error("read error");
  if (reader.header.empty()) throw DriveCycleError(path, 0, "empty file: no header and no data");
  if (reader.t.size() < 2) {
    throw DriveCycleError(path, 0,
                          "a drive cycle needs at least two samples, found " + std::to_string(reader.t.size()));
  }
  return reader.Finish();
}

DriveCycle LoadDriveCycle(const std::string& name_or_path) {
  const auto shipped = ShippedDriveCycles();
  if (name_or_path == kClass2ThreePhase) {
    // Derived, not shipped as a file: one copy of the class 2 data, no second file to drift.
    return LoadDriveCycleCsv(ConfigPath("cycles/wltc_class2.csv")).Truncated(kClass2ThreePhaseEnd_s, kClass2ThreePhase);
  }
  if (std::find(shipped.begin(), shipped.end(), name_or_path) != shipped.end()) {
    DriveCycle c = LoadDriveCycleCsv(ConfigPath("cycles/" + name_or_path + ".csv"));
    c.name = name_or_path;
    return c;
  }
  std::error_code ec;
  if (fs::exists(name_or_path, ec)) return LoadDriveCycleCsv(name_or_path);
  std::string names;
  for (const auto& n : shipped) names += (names.empty() ? "" : ", ") + n;
  throw DriveCycleError(name_or_path, 0, "neither a shipped drive cycle (" + names + ") nor an existing file");
}

}  // namespace velbench::io
