// obstacles: the true world's shapes; disturbances: the forces and torques on the plant.

#include "data_paths.hpp"
#include "geoflight/world/mesh_io.hpp"
#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

world::CylinderSpec read_cylinder(const Section& o) {
  world::CylinderSpec c;
  const std::vector<double> xy = o.numbers_or("center_m", 2, 2, {});
  if (xy.empty()) o.fail("center_m", "[x, y] of the axis (required)");
  c.x_m = xy[0];
  c.y_m = xy[1];
  c.radius_m = o.number("radius_m", 1e-6, kBig);
  c.height_m = o.number("height_m", 1e-6, kBig);
  c.base_z_m = o.number_or("base_z_m", 0.0, -kBig, kBig);
  return c;
}

world::BoxSpec read_box(const Section& o) {
  world::BoxSpec b;
  b.center_m = o.vec3("center_m", -kBig, kBig);
  b.size_m = o.vec3("size_m", 1e-6, kBig);
  const Eigen::Vector3d ypr = o.vec3_or("yaw_pitch_roll_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
  b.R = world::rotation_from_yaw_pitch_roll(ypr(0), ypr(1), ypr(2));
  return b;
}

/// A relative `file` is looked for beside the scenario first (data_paths.hpp).
world::MeshShape read_mesh(const Section& o) {
  world::MeshFileSpec m;
  m.path = o.string_or("file", "");
  if (m.path.empty()) o.fail("file", "a mesh file name (OBJ or binary STL, under data/meshes/)");
  m.pose.translation_m = o.vec3_or("position_m", Eigen::Vector3d::Zero(), -kBig, kBig);
  const Eigen::Vector3d ypr = o.vec3_or("yaw_pitch_roll_deg", Eigen::Vector3d::Zero(), -360, 360) * kDeg;
  m.pose.R = world::rotation_from_yaw_pitch_roll(ypr(0), ypr(1), ypr(2));
  m.pose.scale = o.number_or("scale", 1.0, 1e-6, 1e6);
  const FileLookup found = find_mesh_file(m.path, o.file());
  if (found.path.empty()) o.fail("file", "a mesh file that exists (looked at " + found.tried + ")");
  m.path = found.path;
  try {
    return world::load_mesh(m);
  } catch (const std::exception& e) {
    o.fail("file", std::string("a readable, well-formed mesh (") + e.what() + ")");
  }
}

world::Obstacle read_obstacle(const Section& o, const planning::RepulsiveParams& planner_repulsion) {
  world::Obstacle ob;
  ob.name = o.string_or("name", "");
  const std::string type = o.choice("type", {"cylinder", "box", "mesh"}, nullptr);
  if (type == "cylinder") ob.shape = read_cylinder(o);
  else if (type == "box") ob.shape = read_box(o);
  else ob.shape = read_mesh(o);
  if (const std::optional<Section> a = o.optional_child("apf")) {
    ob.apf = read_repulsive(*a, planner_repulsion);
    a->finish();
  }
  return ob;
}

sim::DisturbanceTerm read_disturbance(const Section& d) {
  sim::DisturbanceTerm t;
  const std::string type = d.choice("type", {"constant", "sinusoid", "wind_drag"}, nullptr);
  t.kind = type == "constant"   ? sim::DisturbanceTerm::Kind::kConstant
           : type == "sinusoid" ? sim::DisturbanceTerm::Kind::kSinusoid
                                : sim::DisturbanceTerm::Kind::kWindDrag;
  t.start_s = d.number_or("start_s", 0.0, 0, 1e6);
  t.end_s = d.number_or("end_s", kInf, 0, kInf);
  if (!(t.end_s > t.start_s)) d.fail("end_s", "a time after start_s");
  t.force_N = d.vec3_or("force_N", Eigen::Vector3d::Zero(), -kBig, kBig);
  t.torque_Nm = d.vec3_or("torque_Nm", Eigen::Vector3d::Zero(), -kBig, kBig);
  t.frequency_hz = d.number_or("frequency_hz", 0.0, 0, 1e4);
  t.phase_rad = d.number_or("phase_deg", 0.0, -360, 360) * kDeg;
  t.wind_mps = d.vec3_or("wind_mps", Eigen::Vector3d::Zero(), -1e3, 1e3);
  t.drag_coefficient_Ns2pm2 = d.number_or("drag_coefficient_Ns2pm2", 0.0, 0, 1e3);
  return t;
}

}  // namespace

void read_obstacles(const Section& top, Scenario& sc) {
  for (const Section& o : top.list("obstacles")) {
    world::Obstacle ob = read_obstacle(o, sc.mission.offline.apf.repulsive);
    o.finish();
    sc.obstacles.push_back(std::move(ob));
  }
}

void read_disturbances(const Section& top, Scenario& sc) {
  for (const Section& d : top.list("disturbances")) {
    const sim::DisturbanceTerm t = read_disturbance(d);
    d.finish();
    // A term's fields are the section's keys: report at the one that failed, if given.
    ParamError error;
    if (!sc.disturbances.add(t, error)) d.fail(d.has(error.field) ? error.field : "type", describe(error));
  }
}

}  // namespace geoflight::scenario::detail
