// Typed parameters of an options struct: each key declared once, with its field, its unit and the values it may
// take. The same declaration loads the parameter server (rescue_common/ros_parameters.h), checks a shipped
// config/*.yaml against the struct's defaults (tests), and refuses what is wrong with one message that names every
// bad key: an unknown key (a typo) with the nearest valid name, a value of the wrong type, a value out of range.
// ROS-free: yaml-cpp for files.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace rescue_common {

// A parameter's value as it comes from a YAML file or from the parameter server.
struct ParameterValue {
  enum Kind { BOOL, INT, DOUBLE, STRING, DOUBLE_LIST, STRING_LIST, OTHER };
  Kind kind = OTHER;
  bool boolean = false;
  long integer = 0;
  double number = 0.0;
  std::string text;
  std::vector<double> numbers;
  std::vector<std::string> texts;

  static ParameterValue of(bool v);
  static ParameterValue of(int v);
  static ParameterValue of(long v);
  static ParameterValue of(double v);
  static ParameterValue of(const std::string& v);
  static ParameterValue of(const char* v) { return of(std::string(v)); }
  static ParameterValue of(const std::vector<double>& v);
  static ParameterValue of(const std::vector<std::string>& v);
  std::string describe() const;  // for messages: `3.5`, `"laser"`, `[1, 2]`
};

// Every problem found while applying parameters, one per line.
class ParameterError : public std::runtime_error {
 public:
  ParameterError(const std::string& owner, const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// The kind a field of type T takes; a static_assert refuses any other type.
template <class T>
constexpr ParameterValue::Kind kindOf() {
  if constexpr (std::is_same_v<T, bool>)
    return ParameterValue::BOOL;
  else if constexpr (std::is_same_v<T, int>)
    return ParameterValue::INT;
  else if constexpr (std::is_same_v<T, double>)
    return ParameterValue::DOUBLE;
  else if constexpr (std::is_same_v<T, std::string>)
    return ParameterValue::STRING;
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return ParameterValue::DOUBLE_LIST;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return ParameterValue::STRING_LIST;
  else
    static_assert(!sizeof(T), "parameters are bool, int, double, std::string or vectors of double or string");
}

// What one key may hold and how it maps onto its field. Ranges are in the file's units (before `scale`).
class ParameterDeclaration {
 public:
  ParameterDeclaration(std::string name, ParameterValue::Kind kind) : name_(std::move(name)), kind_(kind) {}
  // Inclusive bounds.
  ParameterDeclaration& range(double lo, double hi) {
    lo_ = lo, hi_ = hi;
    return *this;
  }
  ParameterDeclaration& min(double lo) {
    lo_ = lo;
    return *this;
  }
  ParameterDeclaration& max(double hi) {
    hi_ = hi;
    return *this;
  }
  // Strictly above lo (rates, periods, standard deviations).
  ParameterDeclaration& above(double lo) {
    lo_ = lo, lo_open_ = true;
    return *this;
  }
  ParameterDeclaration& positive() { return above(0.0); }
  ParameterDeclaration& probability() { return range(0.0, 1.0); }
  ParameterDeclaration& oneOf(std::vector<std::string> values) {
    choices_ = std::move(values);
    return *this;
  }
  ParameterDeclaration& size(size_t n) {
    size_ = static_cast<long>(n);
    return *this;
  }
  // field = file value x factor, e.g. M_PI / 180 for a key in degrees whose field is in radians.
  ParameterDeclaration& scale(double factor) {
    scale_ = factor;
    return *this;
  }
  ParameterDeclaration& unit(std::string u) {
    unit_ = std::move(u);
    return *this;
  }
  // Not in the shipped config file: set per robot or per run (a device path, a model file, a start pose).
  ParameterDeclaration& optional() {
    optional_ = true;
    return *this;
  }

  const std::string& name() const { return name_; }
  ParameterValue::Kind kind() const { return kind_; }
  double scaleFactor() const { return scale_; }
  const std::string& unitName() const { return unit_; }
  bool isOptional() const { return optional_; }
  // The value converted to this key's kind (an int for a double, an integral double for an int), checked against
  // the declaration; "" or the reason it is refused.
  std::string check(const ParameterValue& v, ParameterValue* converted) const;
  std::string expected() const;  // "a number in [0, 1] (m)", for messages

 private:
  std::string name_;
  ParameterValue::Kind kind_;
  double lo_ = -std::numeric_limits<double>::infinity(), hi_ = std::numeric_limits<double>::infinity();
  bool lo_open_ = false;
  std::vector<std::string> choices_;
  long size_ = -1;
  double scale_ = 1.0;
  std::string unit_;
  bool optional_ = false;
};

// The nearest of `candidates` to `name` by edit distance, or "" if none is close.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

template <class Options>
class ParameterSet {
 public:
  // owner names the node in messages ("scan_matcher: ...").
  explicit ParameterSet(std::string owner) : owner_(std::move(owner)) {}

  // A key bound to a field of Options, or to a field of one of its members (nested options struct).
  template <class T>
  ParameterDeclaration& add(const std::string& name, T Options::*field) {
    return bind<T>(name, [field](Options& o) -> T& { return o.*field; });
  }
  template <class Inner, class T>
  ParameterDeclaration& add(const std::string& name, Inner Options::*inner, T Inner::*field) {
    return bind<T>(name, [inner, field](Options& o) -> T& { return (o.*inner).*field; });
  }
  // A key bound through an accessor, for fields nested deeper: add<int>("n", [](O& o) -> int& { return o.a.b.n; }).
  template <class T, class Accessor>
  ParameterDeclaration& add(const std::string& name, Accessor access) {
    return bind<T>(name, access);
  }

  const std::string& owner() const { return owner_; }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : entries_) n.push_back(e.declaration->name());
    return n;
  }
  const ParameterDeclaration* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.declaration->name() == name) return e.declaration.get();
    return nullptr;
  }
  // The value of a key in `options`, in the file's units.
  ParameterValue get(const Options& options, const std::string& name) const {
    for (const auto& e : entries_)
      if (e.declaration->name() == name) return e.get(const_cast<Options&>(options));
    throw std::out_of_range(owner_ + ": no parameter '" + name + "'");
  }

  // Applies `values` (key -> value) over `defaults`. Keys in `ignored` are left alone (the ROS-wide ones such as
  // tf_prefix). Throws ParameterError listing every unknown key and every refused value; nothing is applied then.
  Options apply(const std::map<std::string, ParameterValue>& values, Options defaults = Options(),
                const std::set<std::string>& ignored = {}) const {
    std::vector<std::string> problems;
    for (const auto& kv : values) {
      if (ignored.count(kv.first)) continue;
      const Entry* e = entry(kv.first);
      if (!e) {
        const std::string near = nearestName(kv.first, names());
        problems.push_back("unknown parameter '" + kv.first + "'" +
                           (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        continue;
      }
      ParameterValue v;
      const std::string why = e->declaration->check(kv.second, &v);
      if (!why.empty()) {
        problems.push_back("'" + kv.first + "' = " + kv.second.describe() + ": " + why);
        continue;
      }
      e->set(defaults, v);
    }
    if (!problems.empty()) throw ParameterError(owner_, problems);
    return defaults;
  }

 private:
  struct Entry {
    std::unique_ptr<ParameterDeclaration> declaration;
    std::function<ParameterValue(Options&)> get;
    std::function<void(Options&, const ParameterValue&)> set;
  };
  const Entry* entry(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.declaration->name() == name) return &e;
    return nullptr;
  }
  template <class T, class Ref>
  ParameterDeclaration& bind(const std::string& name, Ref ref) {
    for (const auto& e : entries_)
      if (e.declaration->name() == name) throw std::logic_error(owner_ + ": parameter '" + name + "' declared twice");
    Entry e;
    e.declaration.reset(new ParameterDeclaration(name, kindOf<T>()));
    const ParameterDeclaration* d = e.declaration.get();
    e.get = [ref, d](Options& o) -> ParameterValue {
      const T& field = ref(o);
      if constexpr (std::is_same_v<T, double>)
        return ParameterValue::of(field / d->scaleFactor());
      else
        return ParameterValue::of(field);
    };
    e.set = [ref, d](Options& o, const ParameterValue& v) {
      T& field = ref(o);
      if constexpr (std::is_same_v<T, bool>)
        field = v.boolean;
      else if constexpr (std::is_same_v<T, int>)
        field = static_cast<int>(v.integer);
      else if constexpr (std::is_same_v<T, double>)
        field = v.number * d->scaleFactor();
      else if constexpr (std::is_same_v<T, std::string>)
        field = v.text;
      else if constexpr (std::is_same_v<T, std::vector<double>>)
        field = v.numbers;
      else
        field = v.texts;
    };
    entries_.push_back(std::move(e));
    return *entries_.back().declaration;
  }

  std::string owner_;
  std::vector<Entry> entries_;
};

bool sameValue(const ParameterValue& a, const ParameterValue& b);

// The keys of a flat YAML map file, each as a value of the kind `kinds` gives it (the YAML text alone does not say
// whether `1` is meant as a number or a word). Keys absent from `kinds` come as OTHER. Throws std::runtime_error
// naming the file on a parse error.
std::map<std::string, ParameterValue> readYamlParameters(const std::string& path,
                                                         const std::map<std::string, ParameterValue::Kind>& kinds);

// Differences between a shipped YAML file and the defaults of `set`: keys missing from either (optional keys may be
// absent), values that differ (numbers to a relative 1e-9). Empty if the file equals the defaults.
template <class Options>
std::vector<std::string> compareWithDefaults(const std::string& yaml_path, const ParameterSet<Options>& set,
                                             const Options& defaults = Options()) {
  std::map<std::string, ParameterValue::Kind> kinds;
  for (const auto& n : set.names()) kinds[n] = set.find(n)->kind();
  const auto file = readYamlParameters(yaml_path, kinds);
  std::vector<std::string> diff;
  for (const auto& n : set.names()) {
    auto it = file.find(n);
    const ParameterValue def = set.get(defaults, n);
    if (it == file.end()) {
      if (set.find(n)->isOptional()) continue;
      diff.push_back("'" + n + "' is missing from the file (default " + def.describe() + ")");
      continue;
    }
    ParameterValue v;
    const std::string why = set.find(n)->check(it->second, &v);
    if (!why.empty())
      diff.push_back("'" + n + "' = " + it->second.describe() + ": " + why);
    else if (!sameValue(v, def))
      diff.push_back("'" + n + "' = " + v.describe() + " but the default is " + def.describe());
  }
  for (const auto& kv : file)
    if (!set.find(kv.first)) diff.push_back("'" + kv.first + "' is in the file but not a parameter");
  return diff;
}

}  // namespace rescue_common
