// vehicle: (what the controller is told) and plant: (what the simulator flies) share these keys.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

void read_rotor(const Section& s, model::Rotor& r) {
  r.angle_rad = s.number_or("angle_deg", r.angle_rad / kDeg, -360, 360) * kDeg;
  r.arm_length_m = s.number_or("arm_length_m", r.arm_length_m, 1e-3, 10);
  r.spin_direction = s.integer_or("spin_direction", r.spin_direction, -1, 1);
  if (r.spin_direction == 0) s.fail("spin_direction", "+1 or -1");
  r.c_T = s.number_or("c_T", r.c_T, 1e-12, 1);
  r.c_Q_over_c_T_m = s.number_or("c_Q_over_c_T_m", r.c_Q_over_c_T_m, 1e-6, 1);
  r.speed_min_radps = s.number_or("speed_min_radps", r.speed_min_radps, 0, 1e5);
  r.speed_max_radps = s.number_or("speed_max_radps", r.speed_max_radps, 1, 1e5);
  if (r.speed_max_radps <= r.speed_min_radps) {  // the key the file gave is the one at fault
    if (s.has("speed_max_radps")) s.fail("speed_max_radps", "a speed above speed_min_radps");
    s.fail("speed_min_radps", "a speed below speed_max_radps");
  }
  r.spin_up_time_constant_s = s.number_or("spin_up_time_constant_s", r.spin_up_time_constant_s, 0, 10);
  r.spin_down_time_constant_s = s.number_or("spin_down_time_constant_s", r.spin_down_time_constant_s, 0, 10);
}

/// layout: the rotor angles and spins of the ArDrone's X or of eq. (4)'s "+"; absent, the base's.
model::QuadrotorParams read_layout(const Section& s, const model::QuadrotorParams& base) {
  const std::string layout = s.choice("layout", {"x", "plus", "base"}, "base");
  model::QuadrotorParams p = layout == "plus" ? model::plus_layout(base) : base;
  if (layout == "x") {
    const model::QuadrotorParams x = model::ardrone();
    for (int i = 0; i < model::kRotors; ++i) {
      p.rotors[i].angle_rad = x.rotors[i].angle_rad;
      p.rotors[i].spin_direction = x.rotors[i].spin_direction;
    }
  }
  return p;
}

void read_inertia(const Section& s, model::QuadrotorParams& p) {
  const std::vector<double> I = s.numbers_or(
      "inertia_kgm2", 3, 9, {p.inertia_kgm2(0, 0), p.inertia_kgm2(1, 1), p.inertia_kgm2(2, 2)});
  if (I.size() == 3) {
    if (s.has("inertia_kgm2")) p.inertia_kgm2 = Eigen::Vector3d(I[0], I[1], I[2]).asDiagonal();
  } else if (I.size() == 9) {
    p.inertia_kgm2 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(I.data());
  } else {
    s.fail("inertia_kgm2", "3 numbers (the diagonal) or 9 (the matrix, row by row)");
  }
}

/// rotor: the same settings for every rotor, then rotors: each one's own; together they make
/// the layout, so the one given last is where a bad layout is reported.
void read_rotors(const Section& s, model::QuadrotorParams& p) {
  const std::optional<Section> shared = s.optional_child("rotor");
  if (shared) {
    for (auto& rotor : p.rotors) read_rotor(*shared, rotor);
    shared->finish();
  }
  const std::vector<Section> rotors = s.list("rotors");
  if (!rotors.empty() && rotors.size() != model::kRotors) s.fail("rotors", "a list of exactly 4 rotors");
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    read_rotor(rotors[i], p.rotors[i]);
    rotors[i].finish();
  }
  if (shared || !rotors.empty()) check_valid(s, rotors.empty() ? "rotor" : "rotors", p, "vehicle");
}

}  // namespace

// Every key is validated as soon as it is read (the base is valid), so a failure of
// QuadrotorParams::validate() is reported at the key that caused it.
model::QuadrotorParams read_vehicle(const Section& s, const model::QuadrotorParams& base) {
  model::QuadrotorParams p = read_layout(s, base);
  check_valid(s, "layout", p, "vehicle");
  p.mass_kg = s.number_or("mass_kg", p.mass_kg, 1e-3, 1e4);
  check_valid(s, "mass_kg", p, "vehicle");
  read_inertia(s, p);
  check_valid(s, "inertia_kgm2", p, "vehicle");
  p.gravity_mps2 = s.number_or("gravity_mps2", p.gravity_mps2, 0.1, 100);
  check_valid(s, "gravity_mps2", p, "vehicle");
  read_rotors(s, p);
  return p;
}

void read_plant(const Section& s, Scenario& sc) {
  sc.ideal_actuators = s.choice("actuators", {"rotors", "ideal"}, "rotors") == "ideal";
  sc.plant = read_vehicle(s, sc.vehicle);
}

}  // namespace geoflight::scenario::detail
