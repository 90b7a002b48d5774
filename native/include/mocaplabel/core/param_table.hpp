// The one description of a labeler's tunables. A parameter struct's own
// initialisers are its defaults; its table gives each member a name, the
// values it may take and one line of help. validate(), the bindings'
// properties and docstrings, the typing stub, the add-on's panel and the docs
// table are made from (or checked against) the table, so none of them can
// drift from the code.
#pragma once

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

template <class P>
struct ParamInfo {
  const char* name;
  std::variant<bool P::*, int P::*, double P::*> member;
  double min = 0.0, max = 0.0;  // the values a number may take (unused for a bool) ...
  bool min_open = false, max_open = false;  // ... with the bound itself excluded where open
  const char* help = "";

  bool is_bool() const { return std::holds_alternative<bool P::*>(member); }
  bool is_int() const { return std::holds_alternative<int P::*>(member); }
  double value(const P& params) const {
    return std::visit([&](auto m) { return static_cast<double>(params.*m); }, member);
  }
  bool accepts(double v) const {
    if (is_bool()) return true;
    if (!std::isfinite(v)) return false;  // NaN and the infinities fail every range
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  // "in (0, 1)", "in [1, 1000]": the range as the error messages and docs say it.
  std::string range() const {
    if (is_bool()) return "True or False";
    auto number = [&](double v) {
      if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
      if (is_int() || v == std::floor(v)) return std::to_string(static_cast<long long>(v));
      std::string s = std::to_string(v);
      s.erase(s.find_last_not_of('0') + 1);
      return s;
    };
    return std::string("in ") + (min_open ? "(" : "[") + number(min) + ", " + number(max) + (max_open ? ")" : "]");
  }
};

// Throws InvalidArgument naming the first value outside its range:
// "RobustParams.track_gate = 2: must be in (0, 1) (...help...)".
template <class P>
void validate_params(const P& params, const std::vector<ParamInfo<P>>& table, const char* struct_name) {
  for (const auto& info : table) {
    const double v = info.value(params);
    if (!info.accepts(v)) {
      std::string shown = std::to_string(v);
      if (info.is_int()) shown = std::to_string(static_cast<long long>(v));
      throw InvalidArgument(std::string(struct_name) + "." + info.name + " = " + shown + ": must be " + info.range() +
                            " (" + info.help + ")");
    }
  }
}

}  // namespace mocaplabel
