#pragma once
// Python classes of clfnav's parameter structs, generated from their field
// lists (core/fields.hpp): every field is an attribute with its unit, range
// and meaning as its docstring; enumerations are their YAML names.
#include <deque>
#include <string>
#include <string_view>

#include <pybind11/pybind11.h>

#include <clfnav/core/fields.hpp>

namespace clfnav::python {

namespace py = pybind11;

/// Reads (get) or writes (set) the field named key: a visitor that acts on one field.
struct FieldAccess {
  std::string_view key;
  py::object* get{nullptr};        ///< where a read puts the value.
  const py::handle* set{nullptr};  ///< the value a write takes.

  /// The value to write as T; a TypeError naming the field when it is not one.
  template <class T>
  T cast(std::string_view k, const char* what) const {
    try {
      return set->cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(std::string(k) + ": expected " + what);
    }
  }

  void number(std::string_view k, auto& value, std::string_view, Range, std::string_view) {
    if (k != key) return;
    using T = std::decay_t<decltype(value)>;
    if (get != nullptr) {
      *get = py::cast(value);
      return;
    }
    const char* what = std::is_same_v<T, bool> ? "True or False"
                       : std::is_integral_v<T> ? "an integer"
                                               : "a number";
    value = cast<T>(k, what);
  }
  void boolean(std::string_view k, bool& value, std::string_view doc) {
    number(k, value, {}, {}, doc);
  }
  void choice(std::string_view k, auto& value, const auto& names, std::string_view) {
    if (k != key) return;
    if (get != nullptr) {
      *get = py::str(std::string(choice_name(names, value)));
      return;
    }
    const auto text = cast<std::string>(k, "a name");
    if (const auto v = parse_choice(names, text)) {
      value = *v;
      return;
    }
    throw py::value_error(std::string(k) + ": '" + text + "' is not " + choice_list(names));
  }
};

/// A Python class for params struct P with one attribute per field of
/// P::fields (the same names as the scenario section P::kSection), validate()
/// and a repr listing every field.
template <class P>
py::class_<P> bind_params(py::module_& m, const char* name, const char* doc) {
  // Docstrings live as long as the module (pybind11 keeps the pointers).
  static std::deque<std::string> texts;
  py::class_<P> cls(m, name, doc);
  cls.def(py::init<>());
  P defaults{};
  for (FieldEntry& e : field_entries(defaults)) {
    const std::string& key = texts.emplace_back(e.key);
    const std::string& help = texts.emplace_back("[" + e.unit + "] " + e.doc + "; " + e.range +
                                                 " (default " + e.default_text + "; scenario " +
                                                 std::string(P::kSection) + "." + e.key + ")");
    cls.def_property(
        key.c_str(),
        [key](P& self) {
          py::object out;
          P::fields(self, FieldAccess{key, &out, nullptr});
          return out;
        },
        [key](P& self, py::handle value) {
          P::fields(self, FieldAccess{key, nullptr, &value});
        },
        help.c_str());
  }
  cls.def(
      "validate", [](const P& p) { throw_if_invalid(p.validate()); },
      "Raises ValueError naming the field when a value is invalid.");
  cls.def("__repr__", [name](P& p) {
    std::string out = std::string(name) + "(";
    bool first = true;
    for (const FieldEntry& e : field_entries(p)) {
      out += (first ? "" : ", ") + e.key + "=" + e.get();
      first = false;
    }
    return out + ")";
  });
  return cls;
}

}  // namespace clfnav::python
