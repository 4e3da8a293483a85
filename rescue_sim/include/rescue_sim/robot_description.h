// Sensor mounts from a robot's URDF (rescue_description): the one source of the extrinsics that the simulator
// simulates and that robot_state_publisher broadcasts. ROS-free: urdfdom parses, Eigen composes.
#pragma once

#include <map>
#include <string>

#include "rescue_sim/scenario.h"

namespace rescue_sim {

// base_link -> every link of a URDF, through its joints' origins with the movable joints at 0.
// Throws std::runtime_error when the XML is no valid URDF or its root link is not base_link.
std::map<std::string, Mount> mountsFromUrdf(const std::string& urdf_xml);

// The frame (URDF link) a simulated laser publishes in: "scan" -> laser, "scan_tilt" -> laser_tilt, else its name.
std::string laserFrame(const LaserSpec& laser);

// The agent's tilting laser (frame laser_tilt: the Lurker's elevation laser), or nullptr.
const LaserSpec* tiltingLaser(const AgentSpec& agent);

// Places an agent's sensors as its URDF says: every laser, the IMU, the RFID antenna, the tag releaser and, on the
// robots, the colour, thermal and (Lurker) side cameras. A laser's pitch becomes the mount's pitch plus the
// scenario's tilt (its servo angle). Throws std::runtime_error naming the first link the agent needs that the URDF
// lacks, or a mount the simulator cannot model (a laser or front camera rolled, or a front camera pitched).
void applyDescription(const std::string& urdf_xml, const std::string& source, AgentSpec* agent);

}  // namespace rescue_sim
