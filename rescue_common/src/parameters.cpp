#include "rescue_common/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace rescue_common {

ParameterValue ParameterValue::of(bool v) {
  ParameterValue p;
  p.kind = BOOL;
  p.boolean = v;
  return p;
}
ParameterValue ParameterValue::of(int v) { return of(static_cast<long>(v)); }
ParameterValue ParameterValue::of(long v) {
  ParameterValue p;
  p.kind = INT;
  p.integer = v;
  p.number = static_cast<double>(v);
  return p;
}
ParameterValue ParameterValue::of(double v) {
  ParameterValue p;
  p.kind = DOUBLE;
  p.number = v;
  return p;
}
ParameterValue ParameterValue::of(const std::string& v) {
  ParameterValue p;
  p.kind = STRING;
  p.text = v;
  return p;
}
ParameterValue ParameterValue::of(const std::vector<double>& v) {
  ParameterValue p;
  p.kind = DOUBLE_LIST;
  p.numbers = v;
  return p;
}
ParameterValue ParameterValue::of(const std::vector<std::string>& v) {
  ParameterValue p;
  p.kind = STRING_LIST;
  p.texts = v;
  return p;
}

namespace {
std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
}  // namespace

std::string ParameterValue::describe() const {
  switch (kind) {
    case BOOL: return boolean ? "true" : "false";
    case INT: return std::to_string(integer);
    case DOUBLE: return formatNumber(number);
    case STRING: return "\"" + text + "\"";
    case DOUBLE_LIST: {
      std::string s = "[";
      for (size_t i = 0; i < numbers.size(); ++i) s += (i ? ", " : "") + formatNumber(numbers[i]);
      return s + "]";
    }
    case STRING_LIST: {
      std::string s = "[";
      for (size_t i = 0; i < texts.size(); ++i) s += (i ? ", \"" : "\"") + texts[i] + "\"";
      return s + "]";
    }
    case OTHER: break;
  }
  return "(a value of another type)";
}

namespace {
std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += "\n  " + l;
  return s;
}
}  // namespace

ParameterError::ParameterError(const std::string& owner, const std::vector<std::string>& problems)
    : std::runtime_error(owner + ": " + std::to_string(problems.size()) + " bad parameter" +
                         (problems.size() == 1 ? "" : "s") + join(problems)),
      problems_(problems) {}

std::string ParameterDeclaration::expected() const {
  std::string s;
  switch (kind_) {
    case ParameterValue::BOOL: s = "true or false"; break;
    case ParameterValue::INT: s = "an integer"; break;
    case ParameterValue::DOUBLE: s = "a number"; break;
    case ParameterValue::STRING: s = "a string"; break;
    case ParameterValue::DOUBLE_LIST:
      s = size_ >= 0 ? "a list of " + std::to_string(size_) + " numbers" : "a list of numbers";
      break;
    case ParameterValue::STRING_LIST: s = "a list of strings"; break;
    case ParameterValue::OTHER: s = "?"; break;
  }
  if (!choices_.empty()) {
    s = "one of";
    for (size_t i = 0; i < choices_.size(); ++i) s += (i ? ", " : " ") + choices_[i];
  }
  const bool has_lo = std::isfinite(lo_), has_hi = std::isfinite(hi_);
  if (has_lo && has_hi)
    s += std::string(" in ") + (lo_open_ ? "(" : "[") + formatNumber(lo_) + ", " + formatNumber(hi_) + "]";
  else if (has_lo)
    s += (lo_open_ ? " > " : " >= ") + formatNumber(lo_);
  else if (has_hi)
    s += " <= " + formatNumber(hi_);
  if (!unit_.empty()) s += " (" + unit_ + ")";
  return s;
}

std::string ParameterDeclaration::check(const ParameterValue& v, ParameterValue* out) const {
  ParameterValue c;
  c.kind = kind_;
  auto inRange = [this](double x) {
    if (!std::isfinite(x)) return false;
    if (lo_open_ ? !(x > lo_) : !(x >= lo_)) return false;
    return x <= hi_;
  };
  switch (kind_) {
    case ParameterValue::BOOL:
      if (v.kind != ParameterValue::BOOL) return "expected " + expected();
      c.boolean = v.boolean;
      break;
    case ParameterValue::INT:
      if (v.kind == ParameterValue::INT)
        c.integer = v.integer;
      else if (v.kind == ParameterValue::DOUBLE && std::isfinite(v.number) && v.number == std::floor(v.number) &&
               std::abs(v.number) < 2e9)
        c.integer = static_cast<long>(v.number);
      else
        return "expected " + expected();
      if (c.integer < -2147483647L || c.integer > 2147483647L || !inRange(static_cast<double>(c.integer)))
        return "expected " + expected();
      c.number = static_cast<double>(c.integer);
      break;
    case ParameterValue::DOUBLE:
      if (v.kind != ParameterValue::DOUBLE && v.kind != ParameterValue::INT) return "expected " + expected();
      c.number = v.number;
      if (!inRange(c.number)) return "expected " + expected();
      break;
    case ParameterValue::STRING:
      if (v.kind != ParameterValue::STRING) return "expected " + expected();
      c.text = v.text;
      if (!choices_.empty() && std::find(choices_.begin(), choices_.end(), c.text) == choices_.end())
        return "expected " + expected();
      break;
    case ParameterValue::DOUBLE_LIST: {
      // An empty list from the parameter server has no element type: it is whatever the key wants.
      const bool empty_other = v.kind == ParameterValue::STRING_LIST && v.texts.empty();
      if (v.kind != ParameterValue::DOUBLE_LIST && !empty_other) return "expected " + expected();
      if (!empty_other) c.numbers = v.numbers;
      if (size_ >= 0 && static_cast<long>(c.numbers.size()) != size_) return "expected " + expected();
      for (double x : c.numbers)
        if (!inRange(x)) return "expected " + expected();
      break;
    }
    case ParameterValue::STRING_LIST: {
      const bool empty_other = v.kind == ParameterValue::DOUBLE_LIST && v.numbers.empty();
      if (v.kind != ParameterValue::STRING_LIST && !empty_other) return "expected " + expected();
      if (!empty_other) c.texts = v.texts;
      for (const auto& t : c.texts)
        if (!choices_.empty() && std::find(choices_.begin(), choices_.end(), t) == choices_.end())
          return "expected " + expected();
      break;
    }
    case ParameterValue::OTHER: return "undeclared kind";
  }
  *out = c;
  return "";
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
  // Levenshtein distance; a candidate counts as near within a third of the name's length.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = distance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

bool sameValue(const ParameterValue& a, const ParameterValue& b) {
  auto close = [](double x, double y) {
    return x == y || std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  };
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case ParameterValue::BOOL: return a.boolean == b.boolean;
    case ParameterValue::INT: return a.integer == b.integer;
    case ParameterValue::DOUBLE: return close(a.number, b.number);
    case ParameterValue::STRING: return a.text == b.text;
    case ParameterValue::DOUBLE_LIST:
      if (a.numbers.size() != b.numbers.size()) return false;
      for (size_t i = 0; i < a.numbers.size(); ++i)
        if (!close(a.numbers[i], b.numbers[i])) return false;
      return true;
    case ParameterValue::STRING_LIST: return a.texts == b.texts;
    case ParameterValue::OTHER: return false;
  }
  return false;
}

namespace {
// A scalar of a YAML file as the kind it is declared with; OTHER if it is not one.
ParameterValue fromYaml(const YAML::Node& n, ParameterValue::Kind kind) {
  ParameterValue v;
  try {
    switch (kind) {
      case ParameterValue::BOOL: {
        // yaml-cpp takes yes/no/on/off too; a ROS parameter server takes only true/false.
        const std::string s = n.as<std::string>();
        if (s == "true" || s == "True" || s == "false" || s == "False") return ParameterValue::of(n.as<bool>());
        break;
      }
      case ParameterValue::INT:
      case ParameterValue::DOUBLE: {
        if (!n.IsScalar()) break;
        const std::string s = n.as<std::string>();
        if (s.find_first_of(".eE") == std::string::npos) {
          long i;
          if (YAML::convert<long>::decode(n, i)) return ParameterValue::of(i);
        }
        return ParameterValue::of(n.as<double>());
      }
      case ParameterValue::STRING:
        if (n.IsScalar()) return ParameterValue::of(n.as<std::string>());
        break;
      case ParameterValue::DOUBLE_LIST: {
        if (!n.IsSequence()) break;
        std::vector<double> out;
        for (const auto& e : n) out.push_back(e.as<double>());
        return ParameterValue::of(out);
      }
      case ParameterValue::STRING_LIST: {
        if (!n.IsSequence()) break;
        std::vector<std::string> out;
        for (const auto& e : n) out.push_back(e.as<std::string>());
        return ParameterValue::of(out);
      }
      case ParameterValue::OTHER: break;
    }
  } catch (const YAML::Exception&) {}
  return v;
}
}  // namespace

std::map<std::string, ParameterValue> readYamlParameters(const std::string& path,
                                                         const std::map<std::string, ParameterValue::Kind>& kinds) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) { throw std::runtime_error(path + ": " + e.what()); }
  std::map<std::string, ParameterValue> out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw std::runtime_error(path + ": not a map of parameters");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    auto k = kinds.find(key);
    out[key] = k == kinds.end() ? ParameterValue() : fromYaml(kv.second, k->second);
  }
  return out;
}

}  // namespace rescue_common
