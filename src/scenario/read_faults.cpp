// faults: rotor failures, noise and bias on the state the controller sees, lidar faults.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

RotorFault read_rotor_fault(const Section& r) {
  RotorFault rf;
  rf.rotor = r.integer_or("rotor", 0, 1, model::kRotors) - 1;
  if (rf.rotor < 0) r.fail("rotor", "a rotor number 1..4 (required)");
  rf.effectiveness = r.number("effectiveness", 0, 1);
  rf.start_s = r.number_or("start_s", 0, 0, 1e6);
  return rf;
}

StateNoise read_state_noise(const Section& n) {
  StateNoise sn;
  sn.position_sigma_m = n.number_or("position_sigma_m", 0, 0, 100);
  sn.velocity_sigma_mps = n.number_or("velocity_sigma_mps", 0, 0, 100);
  sn.attitude_sigma_rad = n.number_or("attitude_sigma_rad", 0, 0, 1);
  sn.rate_sigma_radps = n.number_or("rate_sigma_radps", 0, 0, 100);
  sn.position_bias_m = n.vec3_or("position_bias_m", Eigen::Vector3d::Zero(), -100, 100);
  sn.velocity_bias_mps = n.vec3_or("velocity_bias_mps", Eigen::Vector3d::Zero(), -100, 100);
  sn.rate_bias_radps = n.vec3_or("rate_bias_radps", Eigen::Vector3d::Zero(), -100, 100);
  return sn;
}

LidarFaults read_lidar_faults(const Section& l) {
  LidarFaults lf;
  lf.dropout_fraction = l.number_or("dropout_fraction", 0, 0, 1);
  lf.spurious_fraction = l.number_or("spurious_fraction", 0, 0, 1);
  return lf;
}

}  // namespace

Faults read_faults(const Section& fs, bool ideal_actuators) {
  Faults f;
  for (const Section& r : fs.list("rotors")) {
    f.rotors.push_back(read_rotor_fault(r));
    r.finish();
  }
  if (ideal_actuators && !f.rotors.empty())
    fs.fail("rotors", "no rotor faults with plant.actuators: ideal (an ideal plant has no rotors to fail)");
  if (const std::optional<Section> n = fs.optional_child("state_noise")) {
    f.state_noise = read_state_noise(*n);
    n->finish();
  }
  if (const std::optional<Section> l = fs.optional_child("lidar")) {
    f.lidar = read_lidar_faults(*l);
    l->finish();
  }
  return f;
}

}  // namespace geoflight::scenario::detail
