// The MRF victim detector on a robot (thesis 7.3; rescue_victim/mrf.h): each "victim/evidence" array becomes a graph
// of the loaded model (model_file), MAP by min-cut or GLPK's LP; victim frames within cluster_distance form one
// detection, placed in the robot's odom frame through tf. Frames that could not be placed never make a detection.
// Detections are tracked (track_distance) and each track is reported every report_period on "victim/detections"
// (rescue_msgs/VictimReport, PENDING) with its colour and thermal crops and the tag the robot read last
// ("rfid/detections"), the offset from it, so that the station can attach the victim to the RFID graph.
#include <deque>
#include <memory>
#include <mutex>
#include <numeric>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/EvidenceFrameArray.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/VictimReport.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_victim/mrf.h"
#include "rescue_victim/node_options.h"
#include "victim_conversions.h"

namespace rescue_victim {

class VictimDetectorNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, victimDetectorParameters());
    std::string error;
    if (o_.model_file.empty()) throw std::runtime_error("victim_detector: model_file is required");
    if (!loadModel(o_.model_file, &model_, &error)) throw std::runtime_error("victim_detector: " + error);
    if (!mapSolverFromName(o_.solver, &solver_))
      throw std::runtime_error("victim_detector: unknown solver " + o_.solver);
    const std::string prefix = rescue_common::tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix.empty() ? std::string("robot") : prefix;
    odom_frame_ = rescue_common::prefixedFrame(prefix, o_.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(prefix, o_.base_frame);
    tf_.reset(new tf2_ros::Buffer(ros::Duration(10.0)));
    listener_.reset(new tf2_ros::TransformListener(*tf_));
    pub_ = nh.advertise<rescue_msgs::VictimReport>("victim/detections", 20);
    evidence_sub_ = nh.subscribe("victim/evidence", 10, &VictimDetectorNodelet::onEvidence, this);
    color_sub_ = nh.subscribe("camera_color/image_raw", 3, &VictimDetectorNodelet::onColor, this);
    thermal_sub_ = nh.subscribe("camera_thermal/image_raw", 3, &VictimDetectorNodelet::onThermal, this);
    rfid_sub_ = nh.subscribe("rfid/detections", 20, &VictimDetectorNodelet::onRfid, this);
    NODELET_INFO("victim_detector: model %s, edge types %s, solver %s", o_.model_file.c_str(),
                 activeNames(model_.vocabulary, model_.active).c_str(), o_.solver.c_str());
    diag_.setHardwareID(nh.getNamespace() + " victim_detector");
    diag_.add("victim detection", this, &VictimDetectorNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_.update(); });
  }

 private:
  struct Track {
    uint32_t id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // odom
    ros::Time last_report;
    uint32_t detections = 0;
  };

  void onColor(const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    color_.push_back(m);
    while (color_.size() > 3) color_.pop_front();
  }
  void onThermal(const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    thermal_.push_back(m);
    while (thermal_.size() > 3) thermal_.pop_front();
  }
  void onRfid(const rescue_msgs::RfidDetectionConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_tag_ = m;
  }

  static sensor_msgs::ImageConstPtr nearest(const std::deque<sensor_msgs::ImageConstPtr>& q, const ros::Time& t) {
    sensor_msgs::ImageConstPtr best;
    for (const auto& m : q)
      if (!best || std::abs((m->header.stamp - t).toSec()) < std::abs((best->header.stamp - t).toSec())) best = m;
    return best && std::abs((best->header.stamp - t).toSec()) < 0.3 ? best : sensor_msgs::ImageConstPtr();
  }

  sensor_msgs::Image crop(const sensor_msgs::ImageConstPtr& img, cv::Rect box) const {
    if (!img || box.area() <= 0) return sensor_msgs::Image();
    try {
      cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(img);
      box = cv::Rect(box.x - o_.crop_margin, box.y - o_.crop_margin, box.width + 2 * o_.crop_margin,
                     box.height + 2 * o_.crop_margin) &
            cv::Rect(0, 0, cv->image.cols, cv->image.rows);
      if (box.area() <= 0) return sensor_msgs::Image();
      cv_bridge::CvImage out(img->header, img->encoding, cv->image(box).clone());
      return *out.toImageMsg();
    } catch (const std::exception&) { return sensor_msgs::Image(); }
  }

  void onEvidence(const rescue_msgs::EvidenceFrameArrayConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++arrays_;
    const Eigen::Matrix3d frame_from_optical = toOptical(m->header.frame_id).transpose();
    std::vector<Evidence> frames;
    for (const auto& f : m->frames) {
      if (f.type > COLOR_FACE) {
        ++bad_frames_;
        continue;
      }
      frames.push_back(fromMsg(f, frame_from_optical));
    }
    if (frames.empty()) return;
    const auto color = nearest(color_, m->header.stamp);
    const int width = color ? static_cast<int>(color->width) : 320,
              height = color ? static_cast<int>(color->height) : 240;
    const MrfGraph g = buildGraph(frames, width, height, model_.vocabulary, model_.active, model_.options);
    const Potentials p = potentials(g, model_.weights);
    std::vector<int> y = solver_ == MapSolver::LP ? mapLp(g, p) : mapMinCut(g, p);
    if (y.size() != g.nodes.size()) y = mapMinCut(g, p);  // GLPK failed: the exact cut
    const std::vector<double> conf = nodeConfidence(g, p, y);
    // Victim frames that are placed, clustered by distance (union-find).
    std::vector<int> idx, parent;
    for (size_t i = 0; i < frames.size(); ++i)
      if (y[i] == 1) {
        if (frames[i].placed())
          idx.push_back(static_cast<int>(i));
        else
          ++unplaced_victim_frames_;
      }
    parent.resize(idx.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> root = [&](int a) { return parent[a] == a ? a : parent[a] = root(parent[a]); };
    for (size_t a = 0; a < idx.size(); ++a)
      for (size_t b = a + 1; b < idx.size(); ++b)
        if ((frames[idx[a]].center - frames[idx[b]].center).norm() <= o_.cluster_distance) parent[root(a)] = root(b);
    std::map<int, std::vector<int>> clusters;
    for (size_t a = 0; a < idx.size(); ++a) clusters[root(a)].push_back(idx[a]);
    if (clusters.empty()) return;
    Eigen::Isometry3d odom_from_camera;
    try {
      odom_from_camera = tf2::transformToEigen(
          tf_->lookupTransform(odom_frame_, m->header.frame_id, m->header.stamp, ros::Duration(0.1)));
    } catch (const tf2::TransformException& e) {
      ++no_transform_;
      NODELET_WARN_THROTTLE(10.0, "victim_detector: no transform %s <- %s: %s; detection dropped", odom_frame_.c_str(),
                            m->header.frame_id.c_str(), e.what());
      return;
    }
    // The robot's pose at the images: the registry places the victim along the corrected trajectory with it. Without
    // it (NaN) the registry falls back to the last tag's shift, so the detection is still reported.
    geometry_msgs::Pose2D robot_pose;
    robot_pose.x = robot_pose.y = robot_pose.theta = std::numeric_limits<double>::quiet_NaN();
    try {
      const geometry_msgs::TransformStamped b = tf_->lookupTransform(odom_frame_, base_frame_, m->header.stamp);
      robot_pose.x = b.transform.translation.x, robot_pose.y = b.transform.translation.y;
      robot_pose.theta = tf2::getYaw(b.transform.rotation);
    } catch (const tf2::TransformException& e) {
      ++no_robot_pose_;
      NODELET_WARN_THROTTLE(10.0, "victim_detector: no robot pose %s <- %s: %s", odom_frame_.c_str(),
                            base_frame_.c_str(), e.what());
    }
    const auto thermal = nearest(thermal_, m->header.stamp);
    for (const auto& kv : clusters) {
      double best_conf = 0.0;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      cv::Rect color_box, thermal_box;
      for (int i : kv.second) {
        best_conf = std::max(best_conf, conf[i]);
        c += frames[i].center / double(kv.second.size());
        color_box = color_box.area() ? (color_box | frames[i].box_color) : frames[i].box_color;
        if (isThermalType(frames[i].type))
          thermal_box = thermal_box.area() ? (thermal_box | frames[i].box) : frames[i].box;
      }
      if (best_conf < o_.min_confidence || static_cast<int>(kv.second.size()) < o_.min_cluster_frames) continue;
      const Eigen::Vector3d pos = odom_from_camera * (frame_from_optical * c);
      if (!pos.allFinite()) continue;
      Track* track = nullptr;
      for (Track& t : tracks_)
        if ((t.position - pos).norm() <= o_.track_distance) track = &t;
      if (!track) {
        tracks_.push_back(Track());
        track = &tracks_.back();
        track->id = next_id_++;
        track->position = pos;
      }
      ++track->detections;
      track->position += (pos - track->position) / std::min<double>(track->detections, 20.0);
      if (track->detections > 1 && (m->header.stamp - track->last_report).toSec() < o_.report_period) continue;
      track->last_report = m->header.stamp;
      rescue_msgs::VictimReport r;
      r.header.stamp = m->header.stamp;
      r.header.frame_id = odom_frame_;
      r.id = track->id;
      r.agent = agent_;
      r.position.header = r.header;
      r.position.point.x = track->position.x(), r.position.point.y = track->position.y();
      r.position.point.z = track->position.z();
      r.confidence = static_cast<float>(best_conf);
      r.state = rescue_msgs::VictimReport::PENDING;
      for (int i : kv.second) r.evidence.push_back(m->frames[i]);
      if (thermal_box.area() <= 0 && thermal && color) {
        // No thermal frame in the cluster: the colour box in the thermal image (co-located cameras, same field of
        // view in the simulator; a crop for the operator, not a measurement).
        const double sx = double(thermal->width) / color->width, sy = double(thermal->height) / color->height;
        thermal_box = cv::Rect(int(color_box.x * sx), int(color_box.y * sy), std::max(1, int(color_box.width * sx)),
                               std::max(1, int(color_box.height * sy)));
      }
      r.color = crop(color, color_box);
      r.thermal = crop(thermal, thermal_box);
      r.detections = track->detections;
      r.robot_pose = robot_pose;
      r.corrected.point.x = r.corrected.point.y = r.corrected.point.z = std::numeric_limits<double>::quiet_NaN();
      if (last_tag_) {
        r.tag_uid = last_tag_->uid;
        r.tag_offset.x = track->position.x() - last_tag_->pose.pose.position.x;
        r.tag_offset.y = track->position.y() - last_tag_->pose.pose.position.y;
        r.tag_offset.z = 0.0;
      }
      pub_.publish(r);
      ++reports_;
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (arrays_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no evidence yet");
    else if (no_transform_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "detections dropped: no transform");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "detecting");
    s.add("evidence arrays", arrays_);
    s.add("victim tracks", tracks_.size());
    s.add("reports", reports_);
    s.add("victim frames not placed (never reported)", unplaced_victim_frames_);
    s.add("frames of unknown type", bad_frames_);
    s.add("detections dropped for want of a transform", no_transform_);
    s.add("reports without the robot's pose", no_robot_pose_);
    s.add("model", o_.model_file);
    s.add("edge types", activeNames(model_.vocabulary, model_.active));
  }

  VictimDetectorNodeOptions o_;
  MrfModel model_;
  MapSolver solver_ = MapSolver::MINCUT;
  std::string agent_, odom_frame_, base_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Publisher pub_;
  ros::Subscriber evidence_sub_, color_sub_, thermal_sub_, rfid_sub_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  std::mutex mutex_;
  std::deque<sensor_msgs::ImageConstPtr> color_, thermal_;
  rescue_msgs::RfidDetectionConstPtr last_tag_;
  std::vector<Track> tracks_;
  uint32_t next_id_ = 1;
  long arrays_ = 0, reports_ = 0, unplaced_victim_frames_ = 0, bad_frames_ = 0, no_transform_ = 0, no_robot_pose_ = 0;
};

}  // namespace rescue_victim

PLUGINLIB_EXPORT_CLASS(rescue_victim::VictimDetectorNodelet, nodelet::Nodelet)
