// SPDX-License-Identifier: Apache-2.0
#include "velbench/narx/narx_model.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "velbench/core/fnv1a.hpp"
#include "velbench/io/text_fields.hpp"

namespace velbench::narx {

std::string RegressorName(int index) {
  static const char* const kNames[] = {"vx_m_s", "pedal_pct", "omega_rad_s"};
  if (index < 0 || index >= kRegressors) throw std::out_of_range("regressor index");
  if (index < 3 * kInputLags)
    return std::string(kNames[index / kInputLags]) + "[t-" + std::to_string(index % kInputLags) + "]";
  return "me_nm[t-" + std::to_string(index - 3 * kInputLags + 1) + "]";
}

NarxModel NarxModel::Zero(int units) {
  NarxModel m;
  m.scale.fill(1.0);
  m.dilation.assign(units, Regressors{});
  m.translation.assign(units, 0.0);
  m.output_weight.assign(units, 0.0);
  return m;
}

void NarxModel::Validate() const {
  auto finite = [](double x) { return std::isfinite(x); };
  if (!(sample_period_s > 0.0) || !finite(sample_period_s))
    throw std::invalid_argument("NARX model: sample period must be > 0");
  if (dilation.size() != output_weight.size() || translation.size() != output_weight.size())
    throw std::invalid_argument("NARX model: unit arrays of different sizes");
  for (int j = 0; j < kRegressors; ++j) {
    if (!finite(mean[j]) || !finite(linear[j])) throw std::invalid_argument("NARX model: non-finite parameter");
    if (!(scale[j] > 0.0) || !finite(scale[j]))
      throw std::invalid_argument("NARX model: scale of " + RegressorName(j) + " must be > 0");
  }
  if (!finite(y0)) throw std::invalid_argument("NARX model: non-finite y0");
  for (int i = 0; i < units(); ++i) {
    if (!finite(translation[i]) || !finite(output_weight[i]))
      throw std::invalid_argument("NARX model: non-finite unit parameter");
    for (double s : dilation[i])
      if (!finite(s)) throw std::invalid_argument("NARX model: non-finite dilation");
  }
}

double NarxModel::OutputNormalised(const Regressors& z) const {
  double y = y0;
  for (int j = 0; j < kRegressors; ++j) y += linear[j] * z[j];
  const int n = units();
  for (int i = 0; i < n; ++i) {
    const Regressors& s = dilation[i];
    double a = translation[i];
    for (int j = 0; j < kRegressors; ++j) a += s[j] * z[j];
    y += output_weight[i] * Logistic(a);
  }
  return y;
}

double NarxModel::Output(const Regressors& r) const {
  Regressors z;
  // Multiply by 1/scale as NarxEvaluator does, so both give the same bits.
  for (int j = 0; j < kRegressors; ++j) z[j] = (r[j] - mean[j]) * (1.0 / scale[j]);
  return OutputNormalised(z);
}

NarxFileError::NarxFileError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(io::ErrorText(file, line, message)), file_(file), line_(line) {}

namespace {

constexpr std::string_view kMagic = "velbench-narx";
constexpr int kVersion = 1;

// The metadata lines are fixed strings: a model whose inputs are in other units (km/h, motor
// speed) must not load silently (spec §12.12, §12.23).
const char* const kInputVx = "vx m/s vehicle_speed";
const char* const kInputPedal = "pedal % accelerator_pedal_0_100";
const char* const kInputOmega = "omega rad/s mean_driven_wheel_speed";
const char* const kOutput = "me N*m motor_moment";
const char* const kInitial = "first_sample_hold";

void AppendNumbers(std::string& out, const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    out += ' ';
    out += io::FormatShortest(v[i]);
  }
}

std::string RegressorList() {
  std::string s = std::to_string(kRegressors);
  for (int j = 0; j < kRegressors; ++j) {
    s += ' ';
    s += RegressorName(j);
  }
  return s;
}

}  // namespace

std::string FormatNarxModel(const NarxModel& m) {
  m.Validate();
  std::string out;
  out += std::string(kMagic) + " " + std::to_string(kVersion) + "\n";
  out += "sample_period_s " + io::FormatShortest(m.sample_period_s) + "\n";
  out += std::string("input ") + kInputVx + "\n";
  out += std::string("input ") + kInputPedal + "\n";
  out += std::string("input ") + kInputOmega + "\n";
  out += std::string("output ") + kOutput + "\n";
  out += std::string("initial_history ") + kInitial + "\n";
  out += "regressors " + RegressorList() + "\n";
  std::string desc = m.description;
  for (char& c : desc)
    if (c == '\n' || c == '\r') c = ' ';
  out += "description " + desc + "\n";
  out += "mean";
  AppendNumbers(out, m.mean.data(), kRegressors);
  out += "\nscale";
  AppendNumbers(out, m.scale.data(), kRegressors);
  out += "\ny0 " + io::FormatShortest(m.y0) + "\nlinear";
  AppendNumbers(out, m.linear.data(), kRegressors);
  out += "\nunits " + std::to_string(m.units()) + "\n";
  for (int i = 0; i < m.units(); ++i) {
    out += "unit " + std::to_string(i) + " " + io::FormatShortest(m.translation[i]) + " " +
           io::FormatShortest(m.output_weight[i]);
    AppendNumbers(out, m.dilation[i].data(), kRegressors);
    out += "\n";
  }
  out += "checksum fnv1a64 " + core::Fnv1a64Hex(out) + "\n";
  return out;
}

namespace {

struct Line {
  int number;
  std::string_view text;
  std::size_t begin;  // offset of the line in the file
};

constexpr const char* kLimitWhy = " (the limit for any car, narx_model.hpp): a degenerate or edited model";

std::vector<std::string_view> Words(std::string_view s) {
  std::vector<std::string_view> w;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) w.push_back(s.substr(i, j - i));
    i = j;
  }
  return w;
}

// Where each group of a model's numbers is in its file (1-based lines).
struct ModelLines {
  int mean = 0, scale = 0, y0 = 0, linear = 0, units = 0;
  std::vector<int> unit;  // per sigmoid unit
};

// The magnitude a regressor of any car stays within, and its unit (narx_model.hpp).
double RegressorLimit(int j) {
  if (j < PedalIndex(0)) return kNarxMaxSpeed_m_s;
  if (j < OmegaIndex(0)) return kNarxMaxPedal_pct;
  if (j < MomentIndex(1)) return kNarxMaxWheelSpeed_rad_s;
  return kNarxMaxMoment_nm;
}

std::string RegressorUnit(int j) {
  if (j < PedalIndex(0)) return "m/s";
  if (j < OmegaIndex(0)) return "%";
  if (j < MomentIndex(1)) return "rad/s";
  return "N*m";
}

// "<what> = <v> <unit> is outside <lo>..<hi> <unit>" for a number beyond its limit.
std::string Outside(const std::string& what, double v, double lo, double hi, const std::string& unit) {
  const std::string u = unit.empty() ? "" : " " + unit;
  return what + " = " + io::FormatShortest(v) + u + " is outside " + io::FormatShortest(lo) + ".." +
         io::FormatShortest(hi) + u;
}

// The largest |pole| of the output feedback of the model's linear part,
// M_e(t) = sum_k a_k M_e(t-k) + ..., a_k = L_k / scale_k (k = 1..4): the sigmoid units are
// bounded, so the free run stays bounded if and only if (generically) this is below 1.
double FeedbackPoleRadius(const NarxModel& m) {
  Eigen::Matrix<double, kOutputLags, kOutputLags> companion = Eigen::Matrix<double, kOutputLags, kOutputLags>::Zero();
  for (int k = 1; k <= kOutputLags; ++k) companion(0, k - 1) = m.linear[MomentIndex(k)] / m.scale[MomentIndex(k)];
  for (int k = 1; k < kOutputLags; ++k) companion(k, k - 1) = 1.0;
  return Eigen::EigenSolver<decltype(companion)>(companion, false).eigenvalues().cwiseAbs().maxCoeff();
}

void CheckRegressorNumbers(const NarxModel& m, const ModelLines& at, const std::string& file) {
  for (int j = 0; j < kRegressors; ++j) {
    const double limit = RegressorLimit(j);
    if (!(std::abs(m.mean[j]) <= limit))
      throw NarxFileError(
          file, at.mean,
          Outside("mean of " + RegressorName(j), m.mean[j], -limit, limit, RegressorUnit(j)) + kLimitWhy);
    if (!(m.scale[j] >= kNarxMinScale && m.scale[j] <= limit))
      throw NarxFileError(
          file, at.scale,
          Outside("scale of " + RegressorName(j), m.scale[j], kNarxMinScale, limit, RegressorUnit(j)) + kLimitWhy);
    if (!(std::abs(m.linear[j]) <= kNarxMaxMoment_nm))
      throw NarxFileError(
          file, at.linear,
          Outside("linear weight of " + RegressorName(j), m.linear[j], -kNarxMaxMoment_nm, kNarxMaxMoment_nm, "N*m") +
              kLimitWhy);
  }
  if (!(std::abs(m.y0) <= kNarxMaxMoment_nm))
    throw NarxFileError(file, at.y0, Outside("y0", m.y0, -kNarxMaxMoment_nm, kNarxMaxMoment_nm, "N*m") + kLimitWhy);
}

void CheckUnitNumbers(const NarxModel& m, const ModelLines& at, const std::string& file) {
  double reach = 0.0;  // how far the sigmoid part can move the output: sum |d_i|
  for (int i = 0; i < m.units(); ++i) {
    const int line = at.unit[static_cast<std::size_t>(i)];
    const std::string unit = "unit " + std::to_string(i);
    if (!(std::abs(m.translation[i]) <= kNarxMaxUnitWeight))
      throw NarxFileError(
          file, line,
          Outside(unit + " translation", m.translation[i], -kNarxMaxUnitWeight, kNarxMaxUnitWeight, "") + kLimitWhy);
    if (!(std::abs(m.output_weight[i]) <= kNarxMaxMoment_nm))
      throw NarxFileError(
          file, line,
          Outside(unit + " output weight", m.output_weight[i], -kNarxMaxMoment_nm, kNarxMaxMoment_nm, "N*m") +
              kLimitWhy);
    for (int j = 0; j < kRegressors; ++j) {
      if (!(std::abs(m.dilation[i][j]) <= kNarxMaxUnitWeight))
        throw NarxFileError(file, line,
                            Outside(unit + " dilation of " + RegressorName(j), m.dilation[i][j], -kNarxMaxUnitWeight,
                                    kNarxMaxUnitWeight, "") +
                                kLimitWhy);
    }
    reach += std::abs(m.output_weight[i]);
  }
  if (!(reach <= 2.0 * kNarxMaxMoment_nm))
    throw NarxFileError(file, at.units,
                        "the sigmoid units' output weights add up to " + io::FormatShortest(reach) +
                            " N*m, more than the whole moment range " + io::FormatShortest(2.0 * kNarxMaxMoment_nm) +
                            " N*m" + kLimitWhy);
}

// The numbers of a model that parsed: within the limits of narx_model.hpp, and a free run that
// stays bounded. A checksum proves the file is unchanged, not that its numbers make sense.
void CheckModelNumbers(const NarxModel& m, const ModelLines& at, const std::string& file) {
  CheckRegressorNumbers(m, at, file);
  CheckUnitNumbers(m, at, file);
  const double radius = FeedbackPoleRadius(m);
  if (!(radius < 1.0)) {
    char magnitude[32];
    std::snprintf(magnitude, sizeof magnitude, "%.4g", radius);
    throw NarxFileError(
        file, at.linear,
        "the free run is unstable: the output feedback of the linear part (me_nm[t-1..4] "
        "weights / scales) has a pole of magnitude " +
            std::string(magnitude) +
            " >= 1, so the motor moment grows without bound (the bounded sigmoid units cannot stop it)");
  }
}

// The file's lines, with their offsets for the checksum (all bytes before the checksum line).
std::vector<Line> SplitLines(const std::string& text, const std::string& file) {
  std::vector<Line> lines;
  std::size_t pos = 0;
  std::string_view t;
  bool ended = false;
  for (std::size_t begin = 0; io::NextLine(text, pos, t, &ended); begin = pos) {
    lines.push_back({static_cast<int>(lines.size()) + 1, t, begin});
    // A last line without newline: the file was cut (the writer always ends with '\n').
    if (!ended) throw NarxFileError(file, lines.back().number, "truncated file (last line has no end of line)");
  }
  if (lines.empty()) throw NarxFileError(file, 0, "empty file (expected '" + std::string(kMagic) + " 1')");
  return lines;
}

void CheckMagicLine(const Line& first, const std::string& file) {
  const auto w = Words(first.text);
  if (w.size() != 2 || w[0] != kMagic)
    throw NarxFileError(
        file, 1, "not a NARX model file (expected '" + std::string(kMagic) + " " + std::to_string(kVersion) + "')");
  if (w[1] != std::to_string(kVersion))
    throw NarxFileError(file, 1,
                        "version mismatch: file is version " + io::Shorten(w[1]) + ", this build reads version " +
                            std::to_string(kVersion));
}

// The lines after the magic line, one at a time: the model so far, which groups have been read
// and where (for CheckModelNumbers), and at the end whether anything is missing.
class NarxParser {
 public:
  NarxParser(const std::string& text, const std::string& file) : text_(text), file_(file) {}
  void Read(const Line& l);
  NarxModel Finish(int last_line);

 private:
  using WordList = std::vector<std::string_view>;
  bool ReadMetadata(const Line& l, const WordList& w);
  bool ReadParameters(const Line& l, const WordList& w);
  void ReadInput(const Line& l, std::string_view r);
  void ReadUnits(const Line& l, const WordList& w);
  void ReadUnit(const Line& l, const WordList& w);
  void ReadChecksum(const Line& l, const WordList& w);
  void Numbers(const Line& l, const WordList& w, std::size_t first, std::size_t count, double* out) const;
  static std::string_view Rest(const Line& l, std::string_view key) { return io::Trim(l.text.substr(key.size())); }

  const std::string& text_;
  const std::string& file_;
  NarxModel m_;
  bool have_period_ = false, have_mean_ = false, have_scale_ = false, have_y0_ = false, have_linear_ = false;
  bool have_regressors_ = false, have_initial_ = false, have_output_ = false, have_checksum_ = false;
  int inputs_seen_ = 0;
  int declared_units_ = -1;
  ModelLines at_;
};

void NarxParser::Read(const Line& l) {
  if (have_checksum_) throw NarxFileError(file_, l.number, "content after the checksum line");
  const auto w = Words(l.text);
  if (w.empty()) throw NarxFileError(file_, l.number, "empty line");
  if (ReadMetadata(l, w) || ReadParameters(l, w)) return;
  if (w[0] == "checksum") {
    ReadChecksum(l, w);
    return;
  }
  throw NarxFileError(file_, l.number, "unknown key " + io::Quote(w[0]));
}

// sample_period_s, input, output, initial_history, regressors, description.
bool NarxParser::ReadMetadata(const Line& l, const WordList& w) {
  const std::string_view key = w[0];
  if (key == "sample_period_s") {
    Numbers(l, w, 1, 1, &m_.sample_period_s);
    if (!(m_.sample_period_s > 0.0)) throw NarxFileError(file_, l.number, "sample_period_s must be > 0");
    have_period_ = true;
  } else if (key == "input") {
    ReadInput(l, Rest(l, key));
  } else if (key == "output") {
    if (Rest(l, key) != kOutput) throw NarxFileError(file_, l.number, "output must be '" + std::string(kOutput) + "'");
    have_output_ = true;
  } else if (key == "initial_history") {
    if (Rest(l, key) != kInitial)
      throw NarxFileError(file_, l.number, "initial_history must be '" + std::string(kInitial) + "'");
    have_initial_ = true;
  } else if (key == "regressors") {
    if (Rest(l, key) != RegressorList())
      throw NarxFileError(file_, l.number,
                          "regressor list differs from this build's 19 regressors (" + RegressorList() + ")");
    have_regressors_ = true;
  } else if (key == "description") {
    m_.description = std::string(Rest(l, key));
  } else {
    return false;
  }
  return true;
}

void NarxParser::ReadInput(const Line& l, std::string_view r) {
  const char* const expected[] = {kInputVx, kInputPedal, kInputOmega};
  if (inputs_seen_ >= 3) throw NarxFileError(file_, l.number, "more than 3 'input' lines");
  if (r != expected[inputs_seen_])
    throw NarxFileError(file_, l.number,
                        "input " + std::to_string(inputs_seen_ + 1) + " is " + io::Quote(r) + ", this build needs '" +
                            expected[inputs_seen_] + "' (units and the wheel-speed definition must match)");
  ++inputs_seen_;
}

// mean, scale, y0, linear, units, unit.
bool NarxParser::ReadParameters(const Line& l, const WordList& w) {
  const std::string_view key = w[0];
  if (key == "mean") {
    Numbers(l, w, 1, kRegressors, m_.mean.data());
    have_mean_ = true;
    at_.mean = l.number;
  } else if (key == "scale") {
    Numbers(l, w, 1, kRegressors, m_.scale.data());
    for (double s : m_.scale)
      if (!(s > 0.0)) throw NarxFileError(file_, l.number, "scale values must be > 0");
    have_scale_ = true;
    at_.scale = l.number;
  } else if (key == "y0") {
    Numbers(l, w, 1, 1, &m_.y0);
    have_y0_ = true;
    at_.y0 = l.number;
  } else if (key == "linear") {
    Numbers(l, w, 1, kRegressors, m_.linear.data());
    have_linear_ = true;
    at_.linear = l.number;
  } else if (key == "units") {
    ReadUnits(l, w);
  } else if (key == "unit") {
    ReadUnit(l, w);
  } else {
    return false;
  }
  return true;
}

void NarxParser::ReadUnits(const Line& l, const WordList& w) {
  double n;
  Numbers(l, w, 1, 1, &n);
  if (n < 0 || n > kNarxMaxUnits || n != std::floor(n))
    throw NarxFileError(file_, l.number, "units must be a whole number 0.." + std::to_string(kNarxMaxUnits));
  declared_units_ = static_cast<int>(n);
  at_.units = l.number;
  m_.dilation.reserve(declared_units_);
}

void NarxParser::ReadUnit(const Line& l, const WordList& w) {
  if (declared_units_ < 0) throw NarxFileError(file_, l.number, "'unit' before 'units'");
  const int i = m_.units();
  if (i >= declared_units_)
    throw NarxFileError(file_, l.number, "more 'unit' lines than units " + std::to_string(declared_units_));
  double values[2 + kRegressors + 1];
  Numbers(l, w, 1, 3 + kRegressors, values);
  if (values[0] != i)
    throw NarxFileError(file_, l.number, "unit lines out of order: expected unit " + std::to_string(i));
  m_.translation.push_back(values[1]);
  m_.output_weight.push_back(values[2]);
  Regressors s;
  for (int j = 0; j < kRegressors; ++j) s[j] = values[3 + j];
  m_.dilation.push_back(s);
  at_.unit.push_back(l.number);
}

void NarxParser::ReadChecksum(const Line& l, const WordList& w) {
  if (w.size() != 3 || w[1] != "fnv1a64" || w[2].size() != 16)
    throw NarxFileError(file_, l.number, "checksum line must be 'checksum fnv1a64 <16 hex digits>'");
  std::uint64_t stored = 0;
  const auto res = std::from_chars(w[2].data(), w[2].data() + w[2].size(), stored, 16);
  if (res.ec != std::errc() || res.ptr != w[2].data() + w[2].size())
    throw NarxFileError(file_, l.number, "bad checksum " + io::Quote(w[2]));
  const std::uint64_t actual = core::Fnv1a64(std::string_view(text_).substr(0, l.begin));
  if (actual != stored) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(actual));
    throw NarxFileError(file_, l.number,
                        "checksum mismatch (file says " + std::string(w[2]) + ", content hashes to " + hex +
                            "): the file was changed or corrupted");
  }
  have_checksum_ = true;
}

void NarxParser::Numbers(const Line& l, const WordList& w, std::size_t first, std::size_t count, double* out) const {
  if (w.size() - first != count)
    throw NarxFileError(file_, l.number,
                        "'" + std::string(w[0]) + "': expected " + std::to_string(count) + " numbers, got " +
                            std::to_string(w.size() - first));
  for (std::size_t k = 0; k < count; ++k) {
    double v;
    if (!io::ParseNumber(w[first + k], v))
      throw NarxFileError(file_, l.number, "bad number " + io::Quote(w[first + k]));
    if (!std::isfinite(v)) throw NarxFileError(file_, l.number, "number is not finite: " + io::Quote(w[first + k]));
    out[k] = v;
  }
}

NarxModel NarxParser::Finish(int last) {
  auto require = [&](bool ok, const char* what) {
    if (!ok) throw NarxFileError(file_, last, std::string("truncated file: missing ") + what);
  };
  require(have_period_, "'sample_period_s'");
  require(inputs_seen_ == 3, "'input' lines (3)");
  require(have_output_, "'output'");
  require(have_initial_, "'initial_history'");
  require(have_regressors_, "'regressors'");
  require(have_mean_, "'mean'");
  require(have_scale_, "'scale'");
  require(have_y0_, "'y0'");
  require(have_linear_, "'linear'");
  require(declared_units_ >= 0, "'units'");
  if (m_.units() != declared_units_)
    throw NarxFileError(file_, last,
                        "truncated file: " + std::to_string(m_.units()) + " 'unit' lines, 'units' says " +
                            std::to_string(declared_units_));
  require(have_checksum_, "the final 'checksum' line");
  CheckModelNumbers(m_, at_, file_);
  return std::move(m_);
}

}  // namespace

NarxModel ParseNarxModel(const std::string& text, const std::string& file) {
  const std::vector<Line> lines = SplitLines(text, file);
  CheckMagicLine(lines[0], file);
  NarxParser parser(text, file);
  for (std::size_t k = 1; k < lines.size(); ++k) parser.Read(lines[k]);
  return parser.Finish(lines.back().number);
}

void SaveNarxModel(const NarxModel& model, const std::string& path) {
  const std::string text = FormatNarxModel(model);
  // Write-then-rename: a crash never leaves a half-written model under the final name.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + partial);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw std::runtime_error("write error on " + partial);
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial + " to " + path);
}

NarxModel LoadNarxModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw NarxFileError(path, 0, "cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseNarxModel(ss.str(), path);
}

}  // namespace velbench::narx
