#include "flight_log.hpp"

#include <string>

namespace geoflight::sim::detail {
namespace {

enum class Group { kFlight, kEstimator, kApf, kAero };

struct Column {
  const char* name;
  Group group;
  double (*value)(const LogSample&);
};

// clang-format off
const Column kColumns[] = {
    {"t_s",               Group::kFlight, [](const LogSample& s) { return s.t_s; }},
    {"p_x_m",             Group::kFlight, [](const LogSample& s) { return s.x->p.x(); }},
    {"p_y_m",             Group::kFlight, [](const LogSample& s) { return s.x->p.y(); }},
    {"p_z_m",             Group::kFlight, [](const LogSample& s) { return s.x->p.z(); }},
    {"v_x_mps",           Group::kFlight, [](const LogSample& s) { return s.x->v.x(); }},
    {"v_y_mps",           Group::kFlight, [](const LogSample& s) { return s.x->v.y(); }},
    {"v_z_mps",           Group::kFlight, [](const LogSample& s) { return s.x->v.z(); }},
    {"q_w",               Group::kFlight, [](const LogSample& s) { return s.q.w(); }},
    {"q_x",               Group::kFlight, [](const LogSample& s) { return s.q.x(); }},
    {"q_y",               Group::kFlight, [](const LogSample& s) { return s.q.y(); }},
    {"q_z",               Group::kFlight, [](const LogSample& s) { return s.q.z(); }},
    {"w_x_radps",         Group::kFlight, [](const LogSample& s) { return s.x->omega.x(); }},
    {"w_y_radps",         Group::kFlight, [](const LogSample& s) { return s.x->omega.y(); }},
    {"w_z_radps",         Group::kFlight, [](const LogSample& s) { return s.x->omega.z(); }},
    {"pd_x_m",            Group::kFlight, [](const LogSample& s) { return s.ref->p.x(); }},
    {"pd_y_m",            Group::kFlight, [](const LogSample& s) { return s.ref->p.y(); }},
    {"pd_z_m",            Group::kFlight, [](const LogSample& s) { return s.ref->p.z(); }},
    {"vd_x_mps",          Group::kFlight, [](const LogSample& s) { return s.ref->v.x(); }},
    {"vd_y_mps",          Group::kFlight, [](const LogSample& s) { return s.ref->v.y(); }},
    {"vd_z_mps",          Group::kFlight, [](const LogSample& s) { return s.ref->v.z(); }},
    {"ad_x_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref->a.x(); }},
    {"ad_y_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref->a.y(); }},
    {"ad_z_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref->a.z(); }},
    {"e_R_x",             Group::kFlight, [](const LogSample& s) { return s.out->e_R.x(); }},
    {"e_R_y",             Group::kFlight, [](const LogSample& s) { return s.out->e_R.y(); }},
    {"e_R_z",             Group::kFlight, [](const LogSample& s) { return s.out->e_R.z(); }},
    {"u_T_N",             Group::kFlight, [](const LogSample& s) { return s.out->wrench.u_T_N; }},
    {"tau_x_Nm",          Group::kFlight, [](const LogSample& s) { return s.out->wrench.tau_Nm.x(); }},
    {"tau_y_Nm",          Group::kFlight, [](const LogSample& s) { return s.out->wrench.tau_Nm.y(); }},
    {"tau_z_Nm",          Group::kFlight, [](const LogSample& s) { return s.out->wrench.tau_Nm.z(); }},
    {"rotor_1_radps",     Group::kFlight, [](const LogSample& s) { return s.x->rotor_speed_radps(0); }},
    {"rotor_2_radps",     Group::kFlight, [](const LogSample& s) { return s.x->rotor_speed_radps(1); }},
    {"rotor_3_radps",     Group::kFlight, [](const LogSample& s) { return s.x->rotor_speed_radps(2); }},
    {"rotor_4_radps",     Group::kFlight, [](const LogSample& s) { return s.x->rotor_speed_radps(3); }},
    {"e_p_x_m",           Group::kFlight, [](const LogSample& s) { return s.out->e_p.x(); }},
    {"e_p_y_m",           Group::kFlight, [](const LogSample& s) { return s.out->e_p.y(); }},
    {"e_p_z_m",           Group::kFlight, [](const LogSample& s) { return s.out->e_p.z(); }},
    {"yaw_d_rad",         Group::kFlight, [](const LogSample& s) { return s.ref->yaw; }},
    {"controller_status", Group::kFlight, [](const LogSample& s) { return static_cast<double>(s.out->status); }},
    {"f_e_hat_x_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator->f_e_hat_N.x(); }},
    {"f_e_hat_y_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator->f_e_hat_N.y(); }},
    {"f_e_hat_z_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator->f_e_hat_N.z(); }},
    {"tau_e_hat_x_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator->tau_e_hat_Nm.x(); }},
    {"tau_e_hat_y_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator->tau_e_hat_Nm.y(); }},
    {"tau_e_hat_z_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator->tau_e_hat_Nm.z(); }},
    {"mass_hat_kg",       Group::kEstimator, [](const LogSample& s) { return s.estimator->raw_mass_kg; }},
    {"F_att_x",           Group::kApf, [](const LogSample& s) { return s.force->attractive.x(); }},
    {"F_att_y",           Group::kApf, [](const LogSample& s) { return s.force->attractive.y(); }},
    {"F_att_z",           Group::kApf, [](const LogSample& s) { return s.force->attractive.z(); }},
    {"F_rep_x",           Group::kApf, [](const LogSample& s) { return s.force->repulsive.x(); }},
    {"F_rep_y",           Group::kApf, [](const LogSample& s) { return s.force->repulsive.y(); }},
    {"F_rep_z",           Group::kApf, [](const LogSample& s) { return s.force->repulsive.z(); }},
    {"F_tot_x",           Group::kApf, [](const LogSample& s) { return s.force->total.x(); }},
    {"F_tot_y",           Group::kApf, [](const LogSample& s) { return s.force->total.y(); }},
    {"F_tot_z",           Group::kApf, [](const LogSample& s) { return s.force->total.z(); }},
    {"clearance_m",       Group::kApf, [](const LogSample& s) { return s.clearance_m; }},
    {"wind_x_mps",        Group::kAero, [](const LogSample& s) { return s.aero->wind_mps.x(); }},
    {"wind_y_mps",        Group::kAero, [](const LogSample& s) { return s.aero->wind_mps.y(); }},
    {"wind_z_mps",        Group::kAero, [](const LogSample& s) { return s.aero->wind_mps.z(); }},
    {"f_aero_x_N",        Group::kAero, [](const LogSample& s) { return s.aero->force_N.x(); }},
    {"f_aero_y_N",        Group::kAero, [](const LogSample& s) { return s.aero->force_N.y(); }},
    {"f_aero_z_N",        Group::kAero, [](const LogSample& s) { return s.aero->force_N.z(); }},
    {"tau_aero_x_Nm",     Group::kAero, [](const LogSample& s) { return s.aero->torque_Nm.x(); }},
    {"tau_aero_y_Nm",     Group::kAero, [](const LogSample& s) { return s.aero->torque_Nm.y(); }},
    {"tau_aero_z_Nm",     Group::kAero, [](const LogSample& s) { return s.aero->torque_Nm.z(); }},
};
// clang-format on

}  // namespace

FlightLog::FlightLog(io::CsvLog& csv, bool estimator, bool apf, bool aero, std::size_t rows) : csv_(csv) {
  std::vector<std::string> names;
  for (const Column& c : kColumns) {
    if ((c.group == Group::kEstimator && !estimator) || (c.group == Group::kApf && !apf) ||
        (c.group == Group::kAero && !aero))
      continue;
    names.push_back(c.name);
    values_.push_back(c.value);
  }
  csv_ = io::CsvLog(std::move(names));
  csv_.reserve_rows(rows);
  row_.resize(values_.size());
}

}  // namespace geoflight::sim::detail
