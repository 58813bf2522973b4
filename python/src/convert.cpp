// SPDX-License-Identifier: Apache-2.0
#include <nanobind/ndarray.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "bindings.hpp"
#include "velbench/io/text_fields.hpp"
#include "velbench/version.hpp"

namespace velbench::python {
namespace {

std::string YamlText(nb::handle value) {
  if (nb::isinstance<nb::bool_>(value)) return nb::cast<bool>(value) ? "true" : "false";
  if (nb::isinstance<nb::int_>(value)) return nb::cast<std::string>(nb::str(value));
  if (nb::isinstance<nb::float_>(value)) {
    const double x = nb::cast<double>(value);
    if (std::isnan(x)) return ".nan";
    if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
    return io::FormatShortest(x);
  }
  if (nb::isinstance<nb::str>(value)) return nb::cast<std::string>(value);
  if (nb::isinstance<nb::list>(value) || nb::isinstance<nb::tuple>(value)) {
    std::string text = "[";
    bool first = true;
    for (nb::handle item : value) {
      text += (first ? "" : ", ") + YamlText(item);
      first = false;
    }
    return text + "]";
  }
  throw nb::type_error(("override value of type " + nb::cast<std::string>(nb::str(value.type())) +
                        ": give a str (YAML text), bool, int, float or a list of them")
                           .c_str());
}

}  // namespace

nb::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return nb::none();
    case nlohmann::json::value_t::boolean:
      return nb::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return nb::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return nb::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return nb::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return nb::str(j.get_ref<const std::string&>().c_str());
    case nlohmann::json::value_t::array: {
      nb::list out;
      for (const auto& item : j) out.append(JsonToPython(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      nb::dict out;
      for (const auto& [key, item] : j.items()) out[key.c_str()] = JsonToPython(item);
      return out;
    }
    default:
      return nb::none();  // binary, discarded: no summary has them
  }
}

nb::object SummaryToPython(nlohmann::json summary) {
  summary["version"] = kVersion;
  return JsonToPython(summary);
}

nb::dict SeriesToPython(core::TimeSeries&& series) {
  auto* owned = new core::TimeSeries(std::move(series));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<core::TimeSeries*>(p); });
  const std::size_t columns = owned->columns.size();
  const std::size_t shape[1] = {owned->rows()};
  const std::int64_t strides[1] = {static_cast<std::int64_t>(columns)};  // row-major: a column is strided
  nb::dict out;
  for (std::size_t c = 0; c < columns; ++c) {
    nb::ndarray<nb::numpy, const double, nb::ndim<1>> column(owned->values.data() + c, 1, shape, owner, strides);
    out[owned->columns[c].c_str()] = column.cast();
  }
  return out;
}

io::ConfigOverrides OverridesFromPython(const std::optional<nb::dict>& overrides) {
  io::ConfigOverrides out;
  if (!overrides) return out;
  for (const auto& [key, value] : *overrides) {
    if (!nb::isinstance<nb::str>(key)) throw nb::type_error("override keys are dotted paths (str): 'plant.J_W_kgm2'");
    out.push_back({nb::cast<std::string>(key), YamlText(value)});
  }
  return out;
}

loop::BenchConfig ConfigOrDefault(const std::optional<loop::BenchConfig>& config) {
  return config ? *config : loop::LoadBenchConfig(loop::DefaultBenchConfigPath());
}

}  // namespace velbench::python
