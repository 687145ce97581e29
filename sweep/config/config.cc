#include "sweep/config/config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>

#include "core/balance_analysis.h"
#include "core/integrator.h"
#include "figure_spec/colormaps.h"
#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/result_schema.h"

namespace atlas {
namespace {

// A problem with one key: which key, and what is wrong with it.
struct KeyProblem {
  std::string key;
  std::string message;
  // A problem of two keys (time and dt) names this one instead of `key`
  // when it was set later (see LoadSweepConfig).
  std::string other_key = "";
};

using Reader = std::function<bool(const toml::node&, SweepConfig&, std::string*)>;
using Writer = std::function<std::string(const SweepConfig&)>;

struct KeySpec {
  std::string table;
  std::string name;
  Reader read;
  Writer write;
  std::string Dotted() const { return table + "." + name; }
};

std::string FormatDouble(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  std::string s = text;
  // A TOML float needs a '.', an exponent, or inf/nan.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::optional<double> AsNumber(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

bool ReadNumber(const toml::node& node, double* out, std::string* why) {
  std::optional<double> value = AsNumber(node);
  if (!value) {
    *why = "expected a number, got " + TypeName(node);
    return false;
  }
  if (std::isnan(*value)) {
    *why = "must be a number, got nan";
    return false;
  }
  if (std::isinf(*value)) {
    *why = std::string("must be finite, got ") + (*value > 0 ? "inf" : "-inf");
    return false;
  }
  if (std::fpclassify(*value) == FP_SUBNORMAL) {
    *why = "is subnormal (nonzero but below 2.2e-308 in magnitude), got " + FormatDouble(*value);
    return false;
  }
  *out = *value;
  return true;
}

// A double with a lower bound (exclusive when `strict`).
KeySpec DoubleKey(std::string table, std::string name, double SweepConfig::*member, double lower,
                  bool strict) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    double value = 0;
    if (!ReadNumber(node, &value, why)) return false;
    if (strict ? !(value > lower) : !(value >= lower)) {
      *why = std::string("must be ") + (strict ? "> " : ">= ") + FormatDouble(lower) + ", got " +
             FormatDouble(value);
      return false;
    }
    c.*member = value;
    return true;
  };
  Writer write = [=](const SweepConfig& c) { return FormatDouble(c.*member); };
  return {table, name, read, write};
}

KeySpec UnboundedDoubleKey(std::string table, std::string name, double SweepConfig::*member) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    return ReadNumber(node, &(c.*member), why);
  };
  Writer write = [=](const SweepConfig& c) { return FormatDouble(c.*member); };
  return {table, name, read, write};
}

KeySpec IntKey(std::string table, std::string name, int SweepConfig::*member, std::int64_t lower,
               std::int64_t upper) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    const auto* integer = node.as_integer();
    if (integer == nullptr) {
      *why = "expected an integer, got " + TypeName(node);
      return false;
    }
    const std::int64_t value = integer->get();
    if (value < lower || value > upper) {
      *why = "must be in [" + std::to_string(lower) + ", " + std::to_string(upper) + "], got " +
             std::to_string(value);
      return false;
    }
    c.*member = static_cast<int>(value);
    return true;
  };
  Writer write = [=](const SweepConfig& c) { return std::to_string(c.*member); };
  return {table, name, read, write};
}

KeySpec BoolKey(std::string table, std::string name, bool SweepConfig::*member) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    const auto* boolean = node.as_boolean();
    if (boolean == nullptr) {
      *why = "expected true or false, got " + TypeName(node);
      return false;
    }
    c.*member = boolean->get();
    return true;
  };
  Writer write = [=](const SweepConfig& c) { return std::string(c.*member ? "true" : "false"); };
  return {table, name, read, write};
}

// [lo, hi] with 0 < lo ≤ hi: a range of inertia ratios.
KeySpec RangeKey(std::string table, std::string name, std::array<double, 2> SweepConfig::*member) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    const auto* array = node.as_array();
    if (array == nullptr || array->size() != 2) {
      *why = "expected an array of two numbers [min, max], got " +
             (array ? std::to_string(array->size()) + " elements" : TypeName(node));
      return false;
    }
    std::array<double, 2> range;
    for (int k = 0; k < 2; ++k) {
      if (!ReadNumber(*array->get(k), &range[k], why)) return false;
    }
    if (!(range[0] > 0) || !(range[0] <= range[1])) {
      *why = "must satisfy 0 < min <= max, got [" + FormatDouble(range[0]) + ", " +
             FormatDouble(range[1]) + "]";
      return false;
    }
    c.*member = range;
    return true;
  };
  Writer write = [=](const SweepConfig& c) {
    return "[" + FormatDouble((c.*member)[0]) + ", " + FormatDouble((c.*member)[1]) + "]";
  };
  return {table, name, read, write};
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

bool Known(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

// A string that must be one of `allowed`: else "expected <expected>, got
// <type>" or "unknown <what> 'n' (known: ...)".
bool ReadChoice(const toml::node& node, const std::vector<std::string>& allowed,
                const std::string& what, const std::string& expected, std::string* out,
                std::string* why) {
  const auto* name = node.as_string();
  if (name == nullptr) {
    *why = "expected " + expected + ", got " + TypeName(node);
    return false;
  }
  if (!Known(allowed, name->get())) {
    *why = "unknown " + what + " '" + name->get() + "' (known: " + JoinNames(allowed) + ")";
    return false;
  }
  *out = name->get();
  return true;
}

// An array of distinct strings, each one that `known` accepts (else it says why).
bool ReadNameList(const toml::node& node,
                  const std::function<bool(const std::string&, std::string*)>& known,
                  std::vector<std::string>* out, std::string* why) {
  const auto* array = node.as_array();
  if (array == nullptr || array->empty()) {
    *why = "expected a non-empty array of names, got " +
           (array ? std::string("an empty array") : TypeName(node));
    return false;
  }
  std::vector<std::string> names;
  for (const toml::node& item : *array) {
    const auto* name = item.as_string();
    if (name == nullptr) {
      *why = "expected names (strings), got " + TypeName(item);
      return false;
    }
    if (!known(name->get(), why)) return false;
    if (Known(names, name->get())) {
      *why = "'" + name->get() + "' is listed twice";
      return false;
    }
    names.push_back(name->get());
  }
  *out = names;
  return true;
}

// One of `allowed`.
std::function<bool(const std::string&, std::string*)> OneOf(std::vector<std::string> allowed) {
  return [allowed = std::move(allowed)](const std::string& name, std::string* why) {
    if (Known(allowed, name)) return true;
    *why = "unknown name '" + name + "' (known: " + JoinNames(allowed) + ")";
    return false;
  };
}

// A layer the figures can draw: a drawable column of the result schema.
bool DrawableName(const std::string& name, std::string* why) {
  return FindDrawableLayer(name, why).has_value();
}

std::string WriteNameList(const std::vector<std::string>& names) {
  std::string text = "[";
  for (std::size_t k = 0; k < names.size(); ++k) text += (k ? ", " : "") + Quoted(names[k]);
  return text + "]";
}

// A number and its unit, scaled: the first of `units` that ends `text`
// must follow a number that takes all the rest and is finite (the product
// may not be). `range_error`: strtod said ERANGE (an underflow, say).
bool ParseWithUnit(const std::string& text,
                   std::initializer_list<std::pair<const char*, double>> units, double* value,
                   bool* range_error) {
  for (const auto& [unit, scale] : units) {
    const std::size_t n = std::string(unit).size();
    if (text.size() <= n || text.compare(text.size() - n, n, unit) != 0) continue;
    const std::string number = text.substr(0, text.size() - n);
    char* end = nullptr;
    errno = 0;
    const double parsed = std::strtod(number.c_str(), &end);
    *range_error = errno == ERANGE;
    if (end == number.c_str() || *end != '\0' || !std::isfinite(parsed)) return false;
    *value = parsed * scale;
    return true;
  }
  return false;
}

// A figure width: a number and its unit, "7in", "180mm", "18cm" or "504pt"
// (within the doubles' normal range, as std::stod reads it).
bool ParseLength(const std::string& text, double* points) {
  bool range_error = false;
  return ParseWithUnit(text, {{"in", 72.0}, {"mm", 72.0 / 25.4}, {"cm", 72.0 / 2.54}, {"pt", 1.0}},
                       points, &range_error) &&
         !range_error;
}

// "auto" (0) or a size in bytes with a binary unit: "512MiB", "2GiB", "1.5TiB".
bool ParseMemorySize(const std::string& text, double* bytes) {
  if (text == "auto") {
    *bytes = 0;
    return true;
  }
  bool range_error = false;  // a subnormal size is refused as below 1MiB
  return ParseWithUnit(text,
                       {{"KiB", 1024.0},
                        {"MiB", 1048576.0},
                        {"GiB", 1073741824.0},
                        {"TiB", 1099511627776.0},
                        {"B", 1.0}},
                       bytes, &range_error) &&
         *bytes > 0 && std::isfinite(*bytes);
}

KeySpec RenderIntKey(std::string name, int RenderSettings::*member, std::int64_t lower,
                     std::int64_t upper) {
  Reader read = [=](const toml::node& node, SweepConfig& c, std::string* why) {
    const auto* integer = node.as_integer();
    if (integer == nullptr || integer->get() < lower || integer->get() > upper) {
      *why =
          "expected an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
      return false;
    }
    c.render.*member = static_cast<int>(integer->get());
    return true;
  };
  Writer write = [=](const SweepConfig& c) { return std::to_string(c.render.*member); };
  return {"render", name, read, write};
}

// The most slices of an energy axis: each is a whole atlas.
constexpr int kMaxEnergySlices = 4096;

std::vector<KeySpec> RenderSchema() {
  std::vector<KeySpec> schema;
  schema.push_back({"render", "width",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* text = node.as_string();
                      double points = 0;
                      if (text == nullptr || !ParseLength(text->get(), &points)) {
                        *why =
                            "expected a length such as \"7in\", \"180mm\", \"18cm\" or \"504pt\"";
                        return false;
                      }
                      if (!(points >= 144 && points <= 2880)) {
                        *why = "must lie in 2…40 in, got " + text->get();
                        return false;
                      }
                      c.render.width = text->get();
                      c.render.width_pt = points;
                      return true;
                    },
                    [](const SweepConfig& c) { return Quoted(c.render.width); }});
  schema.push_back(RenderIntKey("dpi", &RenderSettings::dpi, 30, 2400));
  schema.push_back(RenderIntKey("columns", &RenderSettings::columns, 1, 12));
  schema.push_back(RenderIntKey("slice", &RenderSettings::slice, 0, kMaxEnergySlices - 1));
  schema.push_back({"render", "layers",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      return ReadNameList(node, DrawableName, &c.render.layers, why);
                    },
                    [](const SweepConfig& c) { return WriteNameList(c.render.layers); }});
  schema.push_back({"render", "formats",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      return ReadNameList(node, OneOf(FigureFormatNames()), &c.render.formats, why);
                    },
                    [](const SweepConfig& c) { return WriteNameList(c.render.formats); }});
  schema.push_back({"render", "percentiles",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* array = node.as_array();
                      std::array<double, 2> p{};
                      if (array == nullptr || array->size() != 2 ||
                          !ReadNumber(*array->get(0), &p[0], why) ||
                          !ReadNumber(*array->get(1), &p[1], why) ||
                          !(p[0] >= 0 && p[0] < p[1] && p[1] <= 100)) {
                        *why = "expected [low, high] with 0 <= low < high <= 100";
                        return false;
                      }
                      c.render.percentiles = p;
                      return true;
                    },
                    [](const SweepConfig& c) {
                      return "[" + FormatDouble(c.render.percentiles[0]) + ", " +
                             FormatDouble(c.render.percentiles[1]) + "]";
                    }});
  schema.push_back({"render", "limits",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* table = node.as_table();
                      if (table == nullptr) {
                        *why = "expected a table of layer = [low, high], got " + TypeName(node);
                        return false;
                      }
                      std::map<std::string, std::pair<double, double>> limits;
                      for (auto&& [key, value] : *table) {
                        const std::string layer(key.str());
                        const auto* array = value.as_array();
                        double lo = 0, hi = 0;
                        if (!DrawableName(layer, why)) return false;
                        if (array == nullptr || array->size() != 2 ||
                            !ReadNumber(*array->get(0), &lo, why) ||
                            !ReadNumber(*array->get(1), &hi, why) || !(lo < hi)) {
                          *why = layer + ": expected [low, high] with low < high";
                          return false;
                        }
                        limits[layer] = {lo, hi};
                      }
                      c.render.limits = limits;
                      return true;
                    },
                    [](const SweepConfig& c) {
                      std::string text = "{";
                      for (const auto& [layer, l] : c.render.limits) {
                        text += (text.size() > 1 ? ", " : " ") + layer + " = [" +
                                FormatDouble(l.first) + ", " + FormatDouble(l.second) + "]";
                      }
                      return text + (text.size() > 1 ? " }" : "}");
                    }});
  schema.push_back({"render", "colormaps",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* table = node.as_table();
                      if (table == nullptr) {
                        *why = "expected a table of layer = \"colour map\", got " + TypeName(node);
                        return false;
                      }
                      std::map<std::string, std::string> maps;
                      for (auto&& [key, value] : *table) {
                        const std::string layer(key.str());
                        const auto* name = value.as_string();
                        if (!DrawableName(layer, why)) return false;
                        if (name == nullptr || !Known(ColormapNames(), name->get())) {
                          *why = layer + ": expected one of " + JoinNames(ColormapNames());
                          return false;
                        }
                        maps[layer] = name->get();
                      }
                      c.render.colormaps = maps;
                      return true;
                    },
                    [](const SweepConfig& c) {
                      std::string text = "{";
                      for (const auto& [layer, map] : c.render.colormaps) {
                        text += (text.size() > 1 ? ", " : " ") + layer + " = " + Quoted(map);
                      }
                      return text + (text.size() > 1 ? " }" : "}");
                    }});
  return schema;
}

// A key added after results were first written: its line is left out of
// the canonical text (and so of the config hash) while it has its default,
// so that a result written before the key existed keeps its identity.
KeySpec OmittedAtDefault(KeySpec spec) {
  const std::string default_text = spec.write(SweepConfig{});
  Writer write = [write = spec.write, default_text](const SweepConfig& c) {
    std::string text = write(c);
    return text == default_text ? std::string() : text;
  };
  spec.write = write;
  return spec;
}

// ensemble.energy: a number, an array of increasing numbers, or a range
// { from, to, count, spacing = "linear" | "log" } (sweep/config/energy_axis.h).
bool ReadEnergyRange(const toml::table& table, EnergyRange* range, std::string* why) {
  bool has_from = false, has_to = false, has_count = false;
  for (auto&& [key, value] : table) {
    const std::string name(key.str());
    if (name == "from" || name == "to") {
      double number = 0;
      if (!ReadNumber(value, &number, why)) {
        *why = name + ": " + *why;
        return false;
      }
      (name == "from" ? range->from : range->to) = number;
      (name == "from" ? has_from : has_to) = true;
    } else if (name == "count") {
      const auto* count = value.as_integer();
      if (count == nullptr || count->get() < 2 || count->get() > kMaxEnergySlices) {
        *why = "count: expected an integer in [2, " + std::to_string(kMaxEnergySlices) +
               "] (one energy is a number), got " +
               (count ? std::to_string(count->get()) : TypeName(value));
        return false;
      }
      range->count = static_cast<int>(count->get());
      has_count = true;
    } else if (name == "spacing") {
      const auto* spacing = value.as_string();
      if (spacing == nullptr || (spacing->get() != "linear" && spacing->get() != "log")) {
        *why = "spacing: expected \"linear\" or \"log\"";
        return false;
      }
      range->logarithmic = spacing->get() == "log";
    } else {
      *why = "unknown key '";
      *why += name;
      *why += "' of the range (from, to, count, spacing)";
      return false;
    }
  }
  if (!has_from || !has_to || !has_count) {
    *why = "a range needs from, to and count";
    return false;
  }
  if (!(range->from < range->to)) {
    *why = "a range needs from < to, got from = " + FormatDouble(range->from) +
           ", to = " + FormatDouble(range->to);
    return false;
  }
  if (range->logarithmic && !(range->from > 0)) {
    *why = "spacing \"log\" needs from > 0, got " + FormatDouble(range->from);
    return false;
  }
  return true;
}

bool ReadEnergyAxis(const toml::node& node, SweepConfig& c, std::string* why) {
  std::vector<double> values;
  std::optional<EnergyRange> range;
  if (const auto* table = node.as_table()) {
    range.emplace();
    if (!ReadEnergyRange(*table, &*range, why)) return false;
    values = EnergyRangeValues(*range);
  } else if (const auto* array = node.as_array()) {
    if (array->empty() || array->size() > kMaxEnergySlices) {
      *why = "expected 1 to " + std::to_string(kMaxEnergySlices) + " energies, got " +
             std::to_string(array->size());
      return false;
    }
    for (std::size_t k = 0; k < array->size(); ++k) {
      double value = 0;
      if (!ReadNumber(*array->get(k), &value, why)) {
        *why = "energy " + std::to_string(k) + ": " + *why;
        return false;
      }
      if (!values.empty() && !(value > values.back())) {
        *why = "the energies must increase, got " + FormatDouble(value) + " after " +
               FormatDouble(values.back());
        return false;
      }
      values.push_back(value);
    }
  } else {
    double value = 0;
    if (!AsNumber(node)) {
      *why = "expected a number, an array of numbers or a range {from, to, count, spacing}, got " +
             TypeName(node);
      return false;
    }
    if (!ReadNumber(node, &value, why)) return false;
    values = {value};
  }
  c.energy = values;
  c.energy_range = range;
  return true;
}

std::string WriteEnergyAxis(const SweepConfig& c) {
  if (c.energy_range) {
    return "{ from = " + FormatDouble(c.energy_range->from) +
           ", to = " + FormatDouble(c.energy_range->to) +
           ", count = " + std::to_string(c.energy_range->count) +
           ", spacing = " + (c.energy_range->logarithmic ? "\"log\"" : "\"linear\"") + " }";
  }
  if (c.energy.size() == 1) return FormatDouble(c.energy[0]);
  std::string text = "[";
  for (std::size_t k = 0; k < c.energy.size(); ++k) {
    if (k > 0) text += ", ";
    text += FormatDouble(c.energy[k]);
  }
  return text + "]";
}

std::vector<KeySpec> BuildSchema() {
  std::vector<KeySpec> schema;
  schema.push_back(RangeKey("grid", "x", &SweepConfig::x));
  schema.push_back(RangeKey("grid", "y", &SweepConfig::y));
  schema.push_back(IntKey("grid", "nx", &SweepConfig::nx, 1, 1 << 20));
  schema.push_back(IntKey("grid", "ny", &SweepConfig::ny, 1, 1 << 20));

  schema.push_back(DoubleKey("body", "I1", &SweepConfig::I1, 0.0, true));
  schema.push_back({"body", "mu",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* panels = node.as_array();
                      if (panels == nullptr || panels->empty()) {
                        *why = "expected a non-empty array of [m1, m2, m3] arrays, got " +
                               (panels ? std::string("an empty array") : TypeName(node));
                        return false;
                      }
                      std::vector<Vec3> mu;
                      for (std::size_t p = 0; p < panels->size(); ++p) {
                        const auto* vector = panels->get(p)->as_array();
                        if (vector == nullptr || vector->size() != 3) {
                          *why = "panel " + std::to_string(p) + ": expected [m1, m2, m3]";
                          return false;
                        }
                        Vec3 m;
                        for (int k = 0; k < 3; ++k) {
                          if (!ReadNumber(*vector->get(k), &m[k], why)) {
                            *why = "panel " + std::to_string(p) + ": " + *why;
                            return false;
                          }
                        }
                        mu.push_back(m);
                      }
                      c.mu = mu;
                      return true;
                    },
                    [](const SweepConfig& c) {
                      std::string text = "[";
                      for (std::size_t p = 0; p < c.mu.size(); ++p) {
                        text += (p ? ", [" : "[") + FormatDouble(c.mu[p][0]) + ", " +
                                FormatDouble(c.mu[p][1]) + ", " + FormatDouble(c.mu[p][2]) + "]";
                      }
                      return text + "]";
                    }});

  schema.push_back(IntKey("ensemble", "samples", &SweepConfig::samples, 1, kMaxSamples));
  schema.push_back({"ensemble", "energy", ReadEnergyAxis, WriteEnergyAxis});
  schema.push_back(
      OmittedAtDefault(BoolKey("ensemble", "energy_relative", &SweepConfig::energy_relative)));
  schema.push_back(OmittedAtDefault(BoolKey("ensemble", "scale_time", &SweepConfig::scale_time)));
  schema.push_back({"ensemble", "seed",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      const auto* integer = node.as_integer();
                      if (integer == nullptr || integer->get() < 0) {
                        *why = integer ? "must be >= 0, got " + std::to_string(integer->get())
                                       : "expected an integer, got " + TypeName(node);
                        return false;
                      }
                      c.seed = static_cast<std::uint64_t>(integer->get());
                      return true;
                    },
                    [](const SweepConfig& c) { return std::to_string(c.seed); }});
  schema.push_back(
      {"ensemble", "measure",
       [](const toml::node& node, SweepConfig& c, std::string* why) {
         std::string name;
         if (!ReadChoice(node, EnsembleMeasureNames(), "measure", "a string", &name, why)) {
           return false;
         }
         c.measure = *EnsembleMeasureFromName(name);
         return true;
       },
       [](const SweepConfig& c) { return Quoted(std::string(EnsembleMeasureName(c.measure))); }});
  // Unset unless the measure is leaf: then the canonical text has no line.
  schema.push_back({"ensemble", "area",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      double value = 0;
                      if (!ReadNumber(node, &value, why)) return false;
                      c.area = value;
                      return true;
                    },
                    [](const SweepConfig& c) { return c.area ? FormatDouble(*c.area) : ""; }});

  schema.push_back({"integration", "integrator",
                    [](const toml::node& node, SweepConfig& c, std::string* why) {
                      std::vector<std::string> known;
                      for (const IntegratorInfo& info : IntegratorTable()) {
                        known.emplace_back(info.name);
                      }
                      return ReadChoice(node, known, "integrator", "a string", &c.integrator, why);
                    },
                    [](const SweepConfig& c) { return "\"" + c.integrator + "\""; }});
  schema.push_back(DoubleKey("integration", "dt", &SweepConfig::dt, 0.0, true));
  schema.push_back(DoubleKey("integration", "time", &SweepConfig::time, 0.0, true));
  schema.push_back(DoubleKey("integration", "rtol", &SweepConfig::rtol, 0.0, true));
  schema.push_back(DoubleKey("integration", "atol", &SweepConfig::atol, 0.0, true));
  schema.push_back(DoubleKey("integration", "blowup_energy_drift",
                             &SweepConfig::blowup_energy_drift, 0.0, true));

  schema.push_back(DoubleKey("indicators", "renormalization_interval",
                             &SweepConfig::renormalization_interval, 0.0, true));
  schema.push_back(DoubleKey("indicators", "transient", &SweepConfig::transient, 0.0, false));
  schema.push_back(
      UnboundedDoubleKey("indicators", "chaos_threshold", &SweepConfig::chaos_threshold));
  schema.push_back(
      DoubleKey("indicators", "rqa_sample_interval", &SweepConfig::rqa_sample_interval, 0.0, true));
  schema.push_back(
      DoubleKey("indicators", "rqa_recurrence_rate", &SweepConfig::rqa_recurrence_rate, 0.0, true));
  schema.push_back(IntKey("indicators", "rqa_theiler", &SweepConfig::rqa_theiler, 1, 100000));
  schema.push_back(
      IntKey("indicators", "rqa_min_diagonal", &SweepConfig::rqa_min_diagonal, 1, 100000));
  schema.push_back(
      IntKey("indicators", "rqa_min_vertical", &SweepConfig::rqa_min_vertical, 1, 100000));
  schema.push_back(IntKey("indicators", "rqa_min_white", &SweepConfig::rqa_min_white, 1, 100000));
  schema.push_back(IntKey("indicators", "gali_k", &SweepConfig::gali_k, 2, 4));
  schema.push_back(
      DoubleKey("indicators", "gali_threshold", &SweepConfig::gali_threshold, 0.0, true));

  schema.push_back(OmittedAtDefault(
      DoubleKey("analysis", "onset_fraction", &SweepConfig::onset_fraction, 0.0, true)));

  schema.push_back(IntKey("balance", "starts", &SweepConfig::balance_starts, 0, kMaxBalanceStarts));

  schema.push_back(BoolKey("layers", "analytic", &SweepConfig::analytic_layer));
  schema.push_back(BoolKey("layers", "balance", &SweepConfig::balance_layer));
  schema.push_back(BoolKey("layers", "indicators", &SweepConfig::indicator_layer));
  schema.push_back(BoolKey("layers", "gali", &SweepConfig::gali_layer));
  schema.push_back(BoolKey("layers", "ofli", &SweepConfig::ofli_layer));

  schema.push_back(IntKey("sweep", "tile", &SweepConfig::tile, 1, 4096));
  schema.push_back(
      {"sweep", "max_memory",
       [](const toml::node& node, SweepConfig& c, std::string* why) {
         const auto* text = node.as_string();
         double bytes = 0;
         if (text == nullptr || !ParseMemorySize(text->get(), &bytes)) {
           *why =
               "expected \"auto\" or a size such as \"512MiB\", \"2GiB\" (B, KiB, MiB, GiB, "
               "TiB), got " +
               (text ? "'" + text->get() + "'" : TypeName(node));
           return false;
         }
         if (text->get() != "auto" && !(bytes >= 1 << 20)) {
           *why = "must be at least 1MiB, got " + text->get();
           return false;
         }
         c.max_memory = text->get();
         c.max_memory_bytes = bytes;
         return true;
       },
       [](const SweepConfig& c) { return Quoted(c.max_memory); }});
  for (KeySpec& spec : RenderSchema()) schema.push_back(std::move(spec));
  return schema;
}

const std::vector<KeySpec>& Schema() {
  static const std::vector<KeySpec> schema = BuildSchema();
  return schema;
}

// "file:line" of a parsed node.
// "file:line"; a --set assignment is one line of its own, named whole.
std::string Where(std::string_view source, const toml::source_region& region) {
  if (source.rfind("--set ", 0) == 0) return std::string(source);
  return std::string(source) + ":" + std::to_string(region.begin.line);
}

// The schema key nearest to an unknown `dotted` one, if it is a likely typo:
// within an edit distance (Levenshtein: insertions, deletions,
// substitutions) of 2, or of a third of its length for long keys.
std::string NearestKey(const std::string& dotted) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  std::string nearest;
  std::size_t best = std::max<std::size_t>(2, dotted.size() / 3) + 1;
  for (const KeySpec& spec : Schema()) {
    const std::size_t d = distance(dotted, spec.Dotted());
    if (d < best) best = d, nearest = spec.Dotted();
  }
  return nearest;
}

// The size of a sweep, checked before anything is allocated or written: its
// tiles are numbered with ints and are files of one directory, its cells are
// rows of atlas.csv, and its orbits are integrated in steps of dt.
std::optional<KeyProblem> SizeProblem(const SweepConfig& c) {
  const double panels = static_cast<double>(c.mu.size()) * c.EnergyCount();  // (μ, h) slices
  const double tiles = panels * std::ceil(static_cast<double>(c.nx) / c.tile) *
                       std::ceil(static_cast<double>(c.ny) / c.tile);
  if (tiles > static_cast<double>(kMaxSweepTiles)) {
    return KeyProblem{"sweep.tile", "the sweep would have " + Approx(tiles) +
                                        " tiles, more than the " + Approx(kMaxSweepTiles) +
                                        " a result directory holds; raise sweep.tile or lower "
                                        "grid.nx, grid.ny"};
  }
  const double cells = panels * c.nx * c.ny;
  if (cells > static_cast<double>(kMaxSweepCells)) {
    return KeyProblem{"grid.nx", "the sweep would have " + Approx(cells) +
                                     " cells (panels x energies x nx x ny), more than " +
                                     Approx(kMaxSweepCells) + " (the rows of atlas.csv)"};
  }
  std::string why;
  if (!CheckOrbitSteps(c.time, c.dt, &why)) {
    return KeyProblem{"integration.dt", why, "integration.time"};
  }
  if (!CheckCommandSteps(cells * c.samples, "cells x samples", c.time, c.dt, &why)) {
    return KeyProblem{"integration.time", why, "grid.nx"};
  }
  return std::nullopt;
}

std::optional<KeyProblem> CrossKeyProblem(const SweepConfig& c) {
  if (std::optional<KeyProblem> problem = SizeProblem(c)) return problem;
  if (c.rqa_recurrence_rate > 1.0) {
    return KeyProblem{"indicators.rqa_recurrence_rate", "must be <= 1"};
  }
  if (c.rqa_sample_interval * 10 > c.time) {
    return KeyProblem{"indicators.rqa_sample_interval",
                      "must leave at least 10 samples in integration.time"};
  }
  if (c.transient >= c.time) {
    return KeyProblem{"indicators.transient", "must be shorter than integration.time"};
  }
  if (c.gali_threshold >= 1.0) {
    return KeyProblem{"indicators.gali_threshold", "must be < 1 (GALI_k lies in [0, 1])"};
  }
  if (c.gali_layer && !c.indicator_layer) {
    return KeyProblem{"layers.gali",
                      "needs layers.indicators = true (GALI rides on the indicators' orbit)"};
  }
  if (c.ofli_layer && !c.indicator_layer) {
    return KeyProblem{"layers.ofli",
                      "needs layers.indicators = true (OFLI rides on the indicators' orbit)"};
  }
  // The energy surface H = h must meet every panel at every slice: a sample
  // needs ½⟨IΩ,Ω⟩ = h + ⟨μ,Γ⟩ > 0 for some Γ, i.e. h > −|μ|. The slices
  // increase, so the lowest decides.
  if (c.energy_relative) {
    for (std::size_t p = 0; p < c.mu.size(); ++p) {
      if (!(c.mu[p].norm() > 0)) {
        return KeyProblem{"ensemble.energy_relative",
                          "needs |mu| > 0 on every panel, and panel " + std::to_string(p) +
                              " has mu = 0 (no (h + |mu|)/|mu|): give absolute energies"};
      }
    }
    if (!(c.energy[0] > 0)) {
      return KeyProblem{"ensemble.energy",
                        "must exceed 0 with ensemble.energy_relative, got " +
                            FormatDouble(c.energy[0]) +
                            " ((h + |mu|)/|mu| = 0 is the hanging equilibrium alone)",
                        "ensemble.energy_relative"};
    }
  }
  for (std::size_t p = 0; p < c.mu.size() && !c.energy_relative; ++p) {
    if (!(c.energy[0] > -c.mu[p].norm())) {
      std::string message = c.HasEnergyAxis() ? "the lowest slice, " + FormatDouble(c.energy[0]) +
                                                    ", must exceed -|mu| = "
                                              : std::string("must exceed -|mu| = ");
      message += FormatDouble(-c.mu[p].norm());
      message += " of panel " + std::to_string(p);
      message += " (the energy surface is empty)";
      if (c.HasEnergyAxis()) message += "; or set ensemble.energy_relative = true";
      return KeyProblem{"ensemble.energy", message};
    }
  }
  if (c.render.slice >= c.EnergyCount()) {
    return KeyProblem{"render.slice",
                      "must be below the " + std::to_string(c.EnergyCount()) +
                          " slice(s) of ensemble.energy, got " + std::to_string(c.render.slice),
                      "ensemble.energy"};
  }
  // The leaf measure draws on the leaf ensemble.area, and only it has one.
  const bool leaf = c.measure == EnsembleMeasure::kLeaf;
  if (leaf && !c.area) {
    return KeyProblem{"ensemble.measure",
                      "\"leaf\" needs ensemble.area, the leaf's <I omega, gamma> = l"};
  }
  if (!leaf && c.area) {
    return KeyProblem{"ensemble.area", "is the leaf of ensemble.measure = \"leaf\", not of \"" +
                                           std::string(EnsembleMeasureName(c.measure)) + "\""};
  }
  if (leaf) {
    // The leaf meets H = h where h + <mu,Gamma> >= l^2/(2<I Gamma,Gamma>); the
    // left side is at most h + |mu| and <I Gamma,Gamma> at most the grid's
    // largest moment, so beyond that bound no cell of the panel has a state.
    const double largest_moment = c.I1 * std::max({1.0, c.x[1], c.y[1]});
    for (std::size_t p = 0; p < c.mu.size(); ++p) {
      const double lowest = AbsoluteEnergy(c.energy[0], c.energy_relative, c.mu[p].norm());
      const double bound = 2 * (lowest + c.mu[p].norm()) * largest_moment;
      if (!(*c.area * *c.area < bound)) {
        return KeyProblem{"ensemble.area",
                          "l^2 = " + Approx(*c.area * *c.area) +
                              " must be below 2(h + |mu|) max(I) = " + Approx(bound) +
                              " of panel " + std::to_string(p) +
                              " (the leaf misses the energy surface of every cell)",
                          "ensemble.energy"};
      }
    }
  }
  IntegratorOptions integration;
  integration.name = c.integrator;
  integration.dt = c.dt;
  integration.rtol = c.rtol;
  integration.atol = c.atol;
  std::string why;
  if (!integration.IsValid(&why)) return KeyProblem{"integration.integrator", why};
  if (c.indicator_layer && !EnsembleIndicatorOptions(c).IsValid(&why)) {
    return KeyProblem{"indicators.renormalization_interval", why};
  }
  return std::nullopt;
}

// Applies the keys of one parsed document; `where` records the location of
// each key set.
bool ApplyTable(const toml::table& root, std::string_view source, SweepConfig* config,
                std::map<std::string, std::string>* where, std::string* error) {
  for (auto&& [table_key, table_node] : root) {
    const auto* table = table_node.as_table();
    if (table == nullptr) {
      *error = Where(source, table_key.source()) + ": unknown key '" +
               std::string(table_key.str()) + "' (keys live in tables such as [grid])";
      return false;
    }
    for (auto&& [key, node] : *table) {
      const std::string dotted = std::string(table_key.str()) + "." + std::string(key.str());
      const KeySpec* spec = nullptr;
      for (const KeySpec& candidate : Schema()) {
        if (candidate.Dotted() == dotted) spec = &candidate;
      }
      const std::string location = Where(source, key.source());
      if (spec == nullptr) {
        const std::string nearest = NearestKey(dotted);
        *error = location + ": unknown key '" + dotted + "'" +
                 (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)");
        return false;
      }
      std::string why;
      if (!spec->read(node, *config, &why)) {
        *error = location + ": key '" + dotted + "': " + why;
        return false;
      }
      (*where)[dotted] = location;
    }
  }
  return true;
}

// toml++ says a float it cannot hold "could not be interpreted as a value";
// when the quoted text is a number beyond a double's range, say so.
std::string ExplainParseError(std::string_view description) {
  const std::size_t open = description.find('\'');
  const std::size_t close =
      open == std::string_view::npos ? open : description.find('\'', open + 1);
  if (description.find("floating-point") == std::string_view::npos ||
      close == std::string_view::npos) {
    return std::string(description);
  }
  std::string token(description.substr(open + 1, close - open - 1));
  token.erase(std::remove(token.begin(), token.end(), '_'), token.end());  // TOML's 1_000
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno != ERANGE) return std::string(description);
  return "'" + std::string(description.substr(open + 1, close - open - 1)) +
         (std::fabs(value) > 1 ? "' is out of range (beyond +-1.8e308)"
                               : "' is subnormal (nonzero but below 2.2e-308 in magnitude)");
}

bool ParseDocument(std::string_view text, std::string_view source, toml::table* table,
                   std::string* error) {
  try {
    *table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    *error = std::string(source) + ":" + std::to_string(e.source().begin.line) + ": " +
             ExplainParseError(e.description());
    return false;
  }
  return true;
}

}  // namespace

std::int64_t SweepConfig::CellCount() const {
  return static_cast<std::int64_t>(mu.size()) * EnergyCount() * nx * ny;
}

bool SweepConfig::IsValid(std::string* error) const {
  // Re-read the canonical text: it applies every per-key range check.
  SweepConfig copy;
  std::string why;
  if (!LoadSweepConfig(CanonicalToml(*this), "config", {}, &copy, &why)) {
    if (error) *error = why;
    return false;
  }
  return true;
}

bool LoadSweepConfig(std::string_view text, std::string_view source,
                     const std::vector<std::string>& overrides, SweepConfig* config,
                     std::string* error) {
  SweepConfig result;
  std::map<std::string, std::string> where;
  toml::table table;
  if (!ParseDocument(text, source, &table, error)) return false;
  if (!ApplyTable(table, source, &result, &where, error)) return false;
  for (const std::string& assignment : overrides) {
    const std::string label = "--set " + assignment;
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0) {
      *error = label + ": expected key=value";
      return false;
    }
    // One key = value on one line: a newline would start TOML lines of its
    // own (another key, another [table]) that no --set names.
    if (std::any_of(assignment.begin(), assignment.end(),
                    [](char c) { return c == '\n' || c == '\r'; })) {
      *error = label + ": a --set must be one line (it holds a line break)";
      return false;
    }
    const std::string key = assignment.substr(0, equals);
    const std::string value = assignment.substr(equals + 1);
    toml::table override_table;
    std::string why;
    if (!ParseDocument(key + " = " + value, label, &override_table, &why)) {
      if (why.find("out of range") != std::string::npos ||
          why.find("subnormal") != std::string::npos) {
        *error = label + ": " + why.substr(why.find(": ") + 2);
        return false;
      }
      // A bare word is a string: `--set integration.integrator=dopri5`.
      std::string quoted = "\"";
      for (char ch : value) {
        if (ch == '"' || ch == '\\') quoted += '\\';
        quoted += ch;
      }
      quoted += "\"";
      if (!ParseDocument(key + " = " + quoted, label, &override_table, &why)) {
        *error = label + ": " + why.substr(why.find(": ") + 2);
        return false;
      }
    }
    if (!ApplyTable(override_table, label, &result, &where, error)) return false;
  }
  if (std::optional<KeyProblem> problem = CrossKeyProblem(result)) {
    // Of two keys, name the one set last: by --set rather than the file,
    // by the file rather than the default.
    auto rank = [&](const std::string& key) {
      auto found = where.find(key);
      if (found == where.end()) return 0;
      return found->second.rfind("--set ", 0) == 0 ? 2 : 1;
    };
    if (!problem->other_key.empty() && rank(problem->other_key) > rank(problem->key)) {
      problem->key = problem->other_key;
    }
    auto found = where.find(problem->key);
    const std::string location =
        found != where.end() ? found->second : std::string(source) + " (default value)";
    *error = location + ": key '" + problem->key + "': " + problem->message;
    return false;
  }
  *config = result;
  return true;
}

namespace {

bool ReadConfigText(const std::string& path, std::string* text, std::string* error) {
  // A directory would read as empty text (the all-defaults config under the
  // directory's name), a FIFO blocks for ever, /dev/zero never ends: only a
  // regular file of at most kMaxConfigBytes is read (files/owned_files.h).
  InputFile file;
  if (!file.Open(path, error)) {
    if (file.missing()) *error = path + ": cannot read the config file (No such file or directory)";
    return false;
  }
  return file.ReadAll(kMaxConfigBytes, text, error);
}

}  // namespace

bool LoadSweepConfigFile(const std::string& path, const std::vector<std::string>& overrides,
                         SweepConfig* config, std::string* source, std::string* error) {
  std::string text;
  if (path.empty()) {
    *source = "(embedded default)";
    text = std::string(DefaultConfigText());
  } else {
    *source = path;
    if (!ReadConfigText(path, &text, error)) return false;
  }
  return LoadSweepConfig(text, *source, overrides, config, error);
}

std::string CanonicalToml(const SweepConfig& config) {
  std::string text;
  std::string table;
  for (const KeySpec& spec : Schema()) {
    const std::string value = spec.write(config);
    if (value.empty()) continue;  // an unset key; a table of none has no header
    if (spec.table != table) {
      text += (table.empty() ? "[" : "\n[") + spec.table + "]\n";
      table = spec.table;
    }
    text += spec.name + " = " + value + "\n";
  }
  return text;
}

std::uint64_t ConfigHash(const SweepConfig& config) {
  // The [render] table is last and changes no result: cut it off; and so
  // does sweep.max_memory (a run's budget, not its cells), whose line goes.
  std::string text = CanonicalToml(config);
  text = text.substr(0, text.find("\n[render]\n"));
  const std::size_t budget = text.find("\nmax_memory = ");
  if (budget != std::string::npos) text.erase(budget + 1, text.find('\n', budget + 1) - budget);
  return Fnv1a64(text);
}

std::vector<std::string> DefaultLayers() {
  return {"mle_mean", "chaotic_fraction", "megno_mean",
          "rqa_rte",  "n_staude_stable",  "scalar_curvature"};
}

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  for (const KeySpec& spec : Schema()) keys.push_back(spec.Dotted());
  return keys;
}

}  // namespace atlas
