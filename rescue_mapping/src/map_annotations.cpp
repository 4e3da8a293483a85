#include "rescue_mapping/map_annotations.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace rescue_mapping {

const char* annotationTypeName(int type) {
  switch (type) {
    case ANNOTATION_BLOCKED: return "blocked";
    case ANNOTATION_FREE: return "free";
    case ANNOTATION_HAZARD: return "hazard";
    default: return "?";
  }
}

double polygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return std::abs(a) / 2.0;
}

bool validAnnotation(const Annotation& a, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (a.type < ANNOTATION_BLOCKED || a.type > ANNOTATION_HAZARD)
    return fail("unknown annotation type " + std::to_string(a.type));
  if (a.polygon.size() < 3) return fail("a polygon needs 3 points, not " + std::to_string(a.polygon.size()));
  for (const auto& p : a.polygon)
    if (!p.allFinite()) return fail("a polygon point is not finite");
  if (polygonArea(a.polygon) < 1e-4) return fail("the polygon has no area");
  return true;
}

bool insidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) + poly[i].x())
      in = !in;
  return in;
}

uint32_t AnnotationStore::add(Annotation a, std::string* why) {
  if (!validAnnotation(a, why)) return 0;
  a.id = next_id_++;
  annotations_.push_back(a);
  return a.id;
}

bool AnnotationStore::remove(uint32_t id, std::string* why) {
  auto it = std::find_if(annotations_.begin(), annotations_.end(), [id](const Annotation& a) { return a.id == id; });
  if (it == annotations_.end()) {
    if (why) *why = "no annotation with id " + std::to_string(id);
    return false;
  }
  annotations_.erase(it);
  return true;
}

bool AnnotationStore::save(const std::string& path, std::string* why) const {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "next_id" << YAML::Value << next_id_ << YAML::Key << "annotations"
      << YAML::Value << YAML::BeginSeq;
  for (const Annotation& a : annotations_) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << a.id << YAML::Key << "type" << YAML::Value
        << annotationTypeName(a.type) << YAML::Key << "label" << YAML::Value << a.label << YAML::Key << "author"
        << YAML::Value << a.author << YAML::Key << "created" << YAML::Value << a.created << YAML::Key << "polygon"
        << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : a.polygon) out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << out.c_str() << "\n";
    if (!f) {
      if (why) *why = "cannot write " + tmp;
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (why) *why = "cannot rename " + tmp + " to " + path;
    return false;
  }
  return true;
}

bool AnnotationStore::load(const std::string& path, std::string* why) {
  std::ifstream f(path);
  if (!f) {  // none yet: an empty store
    annotations_.clear();
    next_id_ = 1;
    return true;
  }
  try {
    const YAML::Node root = YAML::LoadFile(path);
    std::vector<Annotation> loaded;
    uint32_t next = 1;
    if (root["annotations"])
      for (const YAML::Node& n : root["annotations"]) {
        Annotation a;
        a.id = n["id"].as<uint32_t>();
        const std::string type = n["type"].as<std::string>();
        a.type = type == "blocked"  ? ANNOTATION_BLOCKED
                 : type == "free"   ? ANNOTATION_FREE
                 : type == "hazard" ? ANNOTATION_HAZARD
                                    : -1;
        a.label = n["label"] ? n["label"].as<std::string>() : "";
        a.author = n["author"] ? n["author"].as<std::string>() : "";
        a.created = n["created"] ? n["created"].as<double>() : 0.0;
        for (const YAML::Node& p : n["polygon"]) a.polygon.emplace_back(p[0].as<double>(), p[1].as<double>());
        std::string w;
        if (!validAnnotation(a, &w))
          throw std::runtime_error("annotation " + std::to_string(a.id) + " (line " +
                                   std::to_string(n.Mark().line + 1) + "): " + w);
        next = std::max(next, a.id + 1);
        loaded.push_back(a);
      }
    if (root["next_id"]) next = std::max(next, root["next_id"].as<uint32_t>());
    annotations_ = loaded;
    next_id_ = next;
    return true;
  } catch (const std::exception& e) {
    if (why) *why = path + ": " + e.what();
    return false;
  }
}

int applyAnnotations(std::vector<int8_t>* values, int width, int height, double resolution,
                     const Eigen::Vector2d& origin, const Eigen::Isometry2d& map_from_odom,
                     const std::vector<Annotation>& annotations, int hazard_cost) {
  if (!values || int(values->size()) != width * height || !(resolution > 0.0)) return 0;
  const Eigen::Isometry2d odom_from_map = map_from_odom.inverse();
  int changed = 0;
  // Free and hazard first, blocked last: blocked wins where they overlap.
  for (int pass : {ANNOTATION_FREE, ANNOTATION_HAZARD, ANNOTATION_BLOCKED})
    for (const Annotation& a : annotations) {
      if (a.type != pass || a.polygon.size() < 3) continue;
      // The polygon's bounding box in grid cells (through odom), then the cells whose centres lie inside.
      Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
      for (const auto& p : a.polygon) {
        const Eigen::Vector2d q = odom_from_map * p;
        lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      }
      const int x0 = std::max(0, int(std::floor((lo.x() - origin.x()) / resolution)));
      const int x1 = std::min(width - 1, int(std::floor((hi.x() - origin.x()) / resolution)));
      const int y0 = std::max(0, int(std::floor((lo.y() - origin.y()) / resolution)));
      const int y1 = std::min(height - 1, int(std::floor((hi.y() - origin.y()) / resolution)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2d c = origin + resolution * Eigen::Vector2d(x + 0.5, y + 0.5);
          if (!insidePolygon(map_from_odom * c, a.polygon)) continue;
          int8_t& v = (*values)[size_t(y) * width + x];
          const int8_t want = pass == ANNOTATION_BLOCKED ? 100
                              : pass == ANNOTATION_FREE  ? 0
                                                         : int8_t(std::max<int>(v, hazard_cost));
          if (v != want) v = want, ++changed;
        }
    }
  return changed;
}

}  // namespace rescue_mapping
