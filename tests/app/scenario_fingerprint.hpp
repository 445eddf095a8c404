#pragma once
// A scenario's drawn part (duration, start, goals, every obstacle's geometry) as text at full
// precision: two scenarios with the same fingerprint fly the same world.

#include <sstream>
#include <string>
#include <variant>

#include "geoflight/scenario/scenario.hpp"

namespace geoflight::test {

inline std::string world_fingerprint(const scenario::Scenario& sc) {
  std::ostringstream s;
  s.precision(17);
  s << "T " << sc.duration_s << " start " << sc.start.p.transpose() << " R " << sc.start.R.row(0) << "\n";
  for (const auto& g : sc.mission.goals) s << "goal " << g.transpose() << "\n";
  for (const auto& o : sc.obstacles) {
    s << o.name << ":";
    if (const auto* c = std::get_if<world::CylinderSpec>(&o.shape)) {
      s << " cyl " << c->x_m << " " << c->y_m << " " << c->radius_m << " " << c->height_m << " " << c->base_z_m;
    } else if (const auto* b = std::get_if<world::BoxSpec>(&o.shape)) {
      s << " box " << b->center_m.transpose() << " " << b->size_m.transpose() << " " << b->R.row(0) << " "
        << b->R.row(1) << " " << b->R.row(2);
    } else {
      const auto& m = std::get<world::MeshShape>(o.shape);
      s << " mesh " << m.source << " " << m.closed << " " << m.mesh.vertices.size();
      for (const auto& v : m.mesh.vertices) s << " " << v.transpose();
      for (const auto& t : m.mesh.triangles) s << " " << t.transpose();
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace geoflight::test
