// Command-line options of the offline tools: --key value pairs and --flags, with a usage line on error.
#pragma once

#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>

namespace rescue_victim {

class ToolArgs {
 public:
  ToolArgs(int argc, char** argv, const std::set<std::string>& values, const std::set<std::string>& flags,
           const std::string& usage) {
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      if (flags.count(k)) {
        flags_.insert(k);
      } else if (values.count(k) && i + 1 < argc) {
        values_[k] = argv[++i];
      } else {
        std::cerr << (values.count(k) ? k + " needs a value" : "unknown option " + k) << "\nusage: " << usage << "\n";
        std::exit(2);
      }
    }
  }
  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string get(const std::string& k, const std::string& d = "") const {
    auto it = values_.find(k);
    return it == values_.end() ? d : it->second;
  }
  double number(const std::string& k, double d) const { return has(k) ? std::atof(get(k).c_str()) : d; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace rescue_victim

#include "rescue_victim/learning.h"

namespace rescue_victim {

static const std::string kDefaultCascade = FaceOptions().cascade;

// Loads a labelled data set (evidence extracted with the default options) or exits with the reason.
inline std::vector<LabelledImage> loadDataOrExit(const std::string& dir, const std::string& cascade) {
  DatasetOptions o;
  o.extractor.face.cascade = cascade.empty() ? kDefaultCascade : cascade;
  std::vector<LabelledImage> data;
  std::string error;
  if (!loadDataset(dir, o, &data, &error)) {
    std::cerr << "error: " << error << "\n";
    std::exit(1);
  }
  return data;
}

// "heat-skin,heat-face" -> bits of the vocabulary; "all", "none" too. Exits on an unknown name.
inline uint32_t edgeMaskOrExit(const EdgeVocabulary& v, const std::string& list) {
  if (list == "all") return (1u << v.size()) - 1u;
  if (list == "none" || list.empty()) return 0u;
  uint32_t m = 0;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    const int c = v.find(name);
    if (c < 0) {
      std::cerr << "error: unknown edge type '" << name << "'\n";
      std::exit(2);
    }
    m |= 1u << c;
    start = end + 1;
  }
  return m;
}

}  // namespace rescue_victim
