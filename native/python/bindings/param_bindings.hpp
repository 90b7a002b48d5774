// A parameter struct's Python face, made from its table (core/param_table.hpp):
// one property per member with its help, default and range as the docstring,
// and `<Struct>.table()`, the table itself for the typing-stub test, the
// add-on's panel and the docs.
#pragma once

#include <algorithm>
#include <list>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "mocaplabel/core/param_table.hpp"

namespace mocaplabel::bindings {

template <class P>
py::object param_value(const ParamInfo<P>& info, const P& params) {
  return std::visit([&](auto member) { return py::cast(params.*member); }, info.member);
}

template <class P>
void define_params(py::class_<P>& cls, const std::vector<ParamInfo<P>>& table) {
  static std::list<std::string> docs;  // docstrings must outlive the module's classes
  // P(name=value, ...): the defaults with the values given; values are checked when used.
  cls.def(py::init([table](const py::kwargs& values) {
            P params{};
            for (const auto& [key, value] : values) {
              const std::string name = py::str(key);
              const auto it = std::find_if(table.begin(), table.end(), [&](const auto& i) { return name == i.name; });
              if (it == table.end()) throw InvalidArgument("unknown parameter '" + name + "'");
              std::visit(
                  [&](auto member) { params.*member = value.template cast<std::decay_t<decltype(params.*member)>>(); },
                  it->member);
            }
            return params;
          }),
          "The defaults, with any parameter given by name; values are checked when used.");
  const P defaults{};
  for (const auto& info : table) {
    const std::string shown = py::str(param_value(info, defaults));
    docs.push_back(std::string(info.help) + " (default " + shown + "; " + info.range() + ").");
    std::visit([&](auto member) { cls.def_readwrite(info.name, member, docs.back().c_str()); }, info.member);
  }
  cls.def_static(
      "table",
      [table]() {
        const P defaults{};
        py::list rows;
        for (const auto& info : table) {
          py::dict row;
          row["name"] = info.name;
          row["type"] = info.is_bool() ? "bool" : info.is_int() ? "int" : "float";
          row["default"] = param_value(info, defaults);
          row["min"] = info.is_bool() ? py::object(py::none()) : py::cast(info.min);
          row["max"] = info.is_bool() ? py::object(py::none()) : py::cast(info.max);
          row["min_open"] = info.min_open;
          row["max_open"] = info.max_open;
          row["range"] = info.range();
          row["help"] = info.help;
          rows.append(row);
        }
        return rows;
      },
      "Every parameter in declaration order: dicts with name, type ('bool', 'int', 'float'), default, min, max, "
      "min_open, max_open, range (as text) and help.");
  const std::string struct_name = py::str(cls.attr("__name__"));
  cls.def("__repr__", [table, struct_name](const P& params) {
    std::string out = struct_name + "(";
    for (size_t k = 0; k < table.size(); ++k)
      out += (k ? ", " : "") + std::string(table[k].name) + "=" + std::string(py::repr(param_value(table[k], params)));
    return out + ")";
  });
}

}  // namespace mocaplabel::bindings
