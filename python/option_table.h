// Keyword arguments -> an options struct, by a table of the CLI's flag
// names. One line per option (Add), so a new field of ElevationSolverOptions
// or DiagnosisOptions takes one line in bind_options.cc.
#ifndef FLS3D_PYTHON_OPTION_TABLE_H_
#define FLS3D_PYTHON_OPTION_TABLE_H_

#include <pybind11/pybind11.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fls3d {
namespace python {

namespace py = pybind11;

// The value of keyword `name` as a T, or ValueError worded as gflags words a
// bad flag value ("illegal value 'abc' specified for double flag 'beta'").
// Python's bool is an int: a bool is accepted only for bool options, and an
// int for double ones (as --beta=1 is).
template <typename T>
T OptionValue(const std::string& name, const py::handle& value);
template <>
bool OptionValue<bool>(const std::string& name, const py::handle& value);
template <>
int OptionValue<int>(const std::string& name, const py::handle& value);
template <>
double OptionValue<double>(const std::string& name, const py::handle& value);
template <>
std::string OptionValue<std::string>(const std::string& name,
                                     const py::handle& value);

template <typename Options>
class OptionTable {
 public:
  // Option `name` sets the field `access(options)` returns a reference to.
  template <typename T, typename Access>
  OptionTable& Add(const std::string& name, Access access) {
    names_.push_back(name);
    setters_[name] = [name, access](Options* options, const py::handle& v) {
      access(*options) = OptionValue<T>(name, v);
    };
    getters_[name] = [access](const Options& options) {
      return py::cast(access(const_cast<Options&>(options)));
    };
    return *this;
  }
  // An option in other units than its field: `set(options, value)` and
  // `get(options)` convert (e.g. degrees on the CLI, radians in the field).
  template <typename T, typename Set, typename Get>
  OptionTable& Converted(const std::string& name, Set set, Get get) {
    names_.push_back(name);
    setters_[name] = [name, set](Options* options, const py::handle& v) {
      set(*options, OptionValue<T>(name, v));
    };
    getters_[name] = [get](const Options& options) {
      return py::cast(get(options));
    };
    return *this;
  }
  // A plain member: Member("beta", &ElevationSolverOptions::beta).
  template <typename T>
  OptionTable& Member(const std::string& name, T Options::*member) {
    return Add<T>(name, [member](Options& o) -> T& { return o.*member; });
  }

  // Sets every option of `kwargs` this table knows, and removes it from
  // `unused` (the names not yet consumed).
  void Apply(const py::dict& kwargs, Options* options,
             std::vector<std::string>* unused) const {
    for (auto item : kwargs) {
      const std::string name = py::str(item.first);
      const auto it = setters_.find(name);
      if (it == setters_.end()) continue;
      it->second(options, item.second);
      for (auto u = unused->begin(); u != unused->end(); ++u) {
        if (*u == name) {
          unused->erase(u);
          break;
        }
      }
    }
  }
  // name -> value of every option in `options` (e.g. the defaults).
  py::dict Values(const Options& options) const {
    py::dict values;
    for (const std::string& name : names_) {
      values[py::str(name)] = getters_.at(name)(options);
    }
    return values;
  }
  const std::vector<std::string>& names() const { return names_; }
  // The value of option `name` in `options` as the CLI would spell it
  // (for the CLI's bounds check of integer flags, apps/flag_bounds.cc).
  std::string Text(const Options& options, const std::string& name) const {
    return py::str(getters_.at(name)(options));
  }

 private:
  std::vector<std::string> names_;
  std::map<std::string, std::function<void(Options*, const py::handle&)>>
      setters_;
  std::map<std::string, std::function<py::object(const Options&)>> getters_;
};

// The keyword names of `kwargs`, for Apply's `unused`.
std::vector<std::string> KeywordNames(const py::dict& kwargs);
// TypeError "FUNCTION() got an unexpected keyword argument 'x' (options: ...)"
// unless `unused` is empty.
void RejectUnusedKeywords(const std::string& function,
                          const std::vector<std::string>& unused,
                          const std::vector<std::string>& known);

}  // namespace python
}  // namespace fls3d

#endif  // FLS3D_PYTHON_OPTION_TABLE_H_
