// Operators' marks on the map (IncidentCommander's map editing): blocked, free and hazardous areas as polygons in the
// map frame, kept by the station (AnnotationStore, a YAML file so that a restart loses none) and burnt into every
// robot's planning grid over what its sensors say (applyAnnotations). ROS-free: Eigen, yaml-cpp.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace rescue_mapping {

enum AnnotationType : int { ANNOTATION_BLOCKED = 0, ANNOTATION_FREE = 1, ANNOTATION_HAZARD = 2 };
const char* annotationTypeName(int type);

struct Annotation {
  uint32_t id = 0;
  int type = ANNOTATION_BLOCKED;
  std::vector<Eigen::Vector2d> polygon;  // m, map frame
  std::string label, author;
  double created = 0.0;  // s, when it was marked (the station's clock)
};

// At least 3 finite points, a known type, an area of at least 1e-4 m^2; false and *why otherwise.
bool validAnnotation(const Annotation& a, std::string* why);
// Even-odd rule; points on an edge may fall either way.
bool insidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);
double polygonArea(const std::vector<Eigen::Vector2d>& polygon);  // m^2, unsigned

class AnnotationStore {
 public:
  // Returns the new id (from 1), 0 and *why for an invalid annotation.
  uint32_t add(Annotation a, std::string* why);
  bool remove(uint32_t id, std::string* why);
  void clear() { annotations_.clear(); }
  const std::vector<Annotation>& annotations() const { return annotations_; }
  // YAML: {next_id, annotations: [{id, type: blocked|free|hazard, label, author, created, polygon: [[x, y], ...]}]}.
  // save() writes a temporary file and renames it (never a half-written file); load() of a missing file is an empty
  // store, of a malformed one false and *why with the file and the reason (the store then unchanged).
  bool save(const std::string& path, std::string* why) const;
  bool load(const std::string& path, std::string* why);

 private:
  std::vector<Annotation> annotations_;
  uint32_t next_id_ = 1;
};

// Burns annotations into a planning grid (values 0..100, -1 unknown; row-major, cell (0, 0) with its corner at
// origin, in the robot's odom frame): a cell whose centre, taken into the map by map_from_odom, lies in a polygon
// becomes 100 (BLOCKED), 0 (FREE) or at least hazard_cost (HAZARD). Blocked wins over free and hazard where they
// overlap. Returns the number of cells changed.
int applyAnnotations(std::vector<int8_t>* values, int width, int height, double resolution,
                     const Eigen::Vector2d& origin, const Eigen::Isometry2d& map_from_odom,
                     const std::vector<Annotation>& annotations, int hazard_cost = 70);

}  // namespace rescue_mapping
