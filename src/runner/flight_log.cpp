#include "flight_log.hpp"

#include <chrono>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif
#include <string>
#include <system_error>
#include <utility>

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
    {"p_x_m",             Group::kFlight, [](const LogSample& s) { return s.x.p.x(); }},
    {"p_y_m",             Group::kFlight, [](const LogSample& s) { return s.x.p.y(); }},
    {"p_z_m",             Group::kFlight, [](const LogSample& s) { return s.x.p.z(); }},
    {"v_x_mps",           Group::kFlight, [](const LogSample& s) { return s.x.v.x(); }},
    {"v_y_mps",           Group::kFlight, [](const LogSample& s) { return s.x.v.y(); }},
    {"v_z_mps",           Group::kFlight, [](const LogSample& s) { return s.x.v.z(); }},
    {"q_w",               Group::kFlight, [](const LogSample& s) { return s.q.w(); }},
    {"q_x",               Group::kFlight, [](const LogSample& s) { return s.q.x(); }},
    {"q_y",               Group::kFlight, [](const LogSample& s) { return s.q.y(); }},
    {"q_z",               Group::kFlight, [](const LogSample& s) { return s.q.z(); }},
    {"w_x_radps",         Group::kFlight, [](const LogSample& s) { return s.x.omega.x(); }},
    {"w_y_radps",         Group::kFlight, [](const LogSample& s) { return s.x.omega.y(); }},
    {"w_z_radps",         Group::kFlight, [](const LogSample& s) { return s.x.omega.z(); }},
    {"pd_x_m",            Group::kFlight, [](const LogSample& s) { return s.ref.p.x(); }},
    {"pd_y_m",            Group::kFlight, [](const LogSample& s) { return s.ref.p.y(); }},
    {"pd_z_m",            Group::kFlight, [](const LogSample& s) { return s.ref.p.z(); }},
    {"vd_x_mps",          Group::kFlight, [](const LogSample& s) { return s.ref.v.x(); }},
    {"vd_y_mps",          Group::kFlight, [](const LogSample& s) { return s.ref.v.y(); }},
    {"vd_z_mps",          Group::kFlight, [](const LogSample& s) { return s.ref.v.z(); }},
    {"ad_x_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref.a.x(); }},
    {"ad_y_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref.a.y(); }},
    {"ad_z_mps2",         Group::kFlight, [](const LogSample& s) { return s.ref.a.z(); }},
    {"e_R_x",             Group::kFlight, [](const LogSample& s) { return s.out.e_R.x(); }},
    {"e_R_y",             Group::kFlight, [](const LogSample& s) { return s.out.e_R.y(); }},
    {"e_R_z",             Group::kFlight, [](const LogSample& s) { return s.out.e_R.z(); }},
    {"u_T_N",             Group::kFlight, [](const LogSample& s) { return s.out.wrench.u_T_N; }},
    {"tau_x_Nm",          Group::kFlight, [](const LogSample& s) { return s.out.wrench.tau_Nm.x(); }},
    {"tau_y_Nm",          Group::kFlight, [](const LogSample& s) { return s.out.wrench.tau_Nm.y(); }},
    {"tau_z_Nm",          Group::kFlight, [](const LogSample& s) { return s.out.wrench.tau_Nm.z(); }},
    {"rotor_1_radps",     Group::kFlight, [](const LogSample& s) { return s.x.rotor_speed_radps(0); }},
    {"rotor_2_radps",     Group::kFlight, [](const LogSample& s) { return s.x.rotor_speed_radps(1); }},
    {"rotor_3_radps",     Group::kFlight, [](const LogSample& s) { return s.x.rotor_speed_radps(2); }},
    {"rotor_4_radps",     Group::kFlight, [](const LogSample& s) { return s.x.rotor_speed_radps(3); }},
    {"e_p_x_m",           Group::kFlight, [](const LogSample& s) { return s.out.e_p.x(); }},
    {"e_p_y_m",           Group::kFlight, [](const LogSample& s) { return s.out.e_p.y(); }},
    {"e_p_z_m",           Group::kFlight, [](const LogSample& s) { return s.out.e_p.z(); }},
    {"yaw_d_rad",         Group::kFlight, [](const LogSample& s) { return s.ref.yaw; }},
    {"controller_status", Group::kFlight, [](const LogSample& s) { return static_cast<double>(s.out.status); }},
    {"f_e_hat_x_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator.f_e_hat_N.x(); }},
    {"f_e_hat_y_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator.f_e_hat_N.y(); }},
    {"f_e_hat_z_N",       Group::kEstimator, [](const LogSample& s) { return s.estimator.f_e_hat_N.z(); }},
    {"tau_e_hat_x_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator.tau_e_hat_Nm.x(); }},
    {"tau_e_hat_y_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator.tau_e_hat_Nm.y(); }},
    {"tau_e_hat_z_Nm",    Group::kEstimator, [](const LogSample& s) { return s.estimator.tau_e_hat_Nm.z(); }},
    {"mass_hat_kg",       Group::kEstimator, [](const LogSample& s) { return s.estimator.raw_mass_kg; }},
    {"F_att_x",           Group::kApf, [](const LogSample& s) { return s.force.attractive.x(); }},
    {"F_att_y",           Group::kApf, [](const LogSample& s) { return s.force.attractive.y(); }},
    {"F_att_z",           Group::kApf, [](const LogSample& s) { return s.force.attractive.z(); }},
    {"F_rep_x",           Group::kApf, [](const LogSample& s) { return s.force.repulsive.x(); }},
    {"F_rep_y",           Group::kApf, [](const LogSample& s) { return s.force.repulsive.y(); }},
    {"F_rep_z",           Group::kApf, [](const LogSample& s) { return s.force.repulsive.z(); }},
    {"F_tot_x",           Group::kApf, [](const LogSample& s) { return s.force.total.x(); }},
    {"F_tot_y",           Group::kApf, [](const LogSample& s) { return s.force.total.y(); }},
    {"F_tot_z",           Group::kApf, [](const LogSample& s) { return s.force.total.z(); }},
    {"clearance_m",       Group::kApf, [](const LogSample& s) { return s.clearance_m; }},
    {"wind_x_mps",        Group::kAero, [](const LogSample& s) { return s.aero.wind_mps.x(); }},
    {"wind_y_mps",        Group::kAero, [](const LogSample& s) { return s.aero.wind_mps.y(); }},
    {"wind_z_mps",        Group::kAero, [](const LogSample& s) { return s.aero.wind_mps.z(); }},
    {"f_aero_x_N",        Group::kAero, [](const LogSample& s) { return s.aero.force_N.x(); }},
    {"f_aero_y_N",        Group::kAero, [](const LogSample& s) { return s.aero.force_N.y(); }},
    {"f_aero_z_N",        Group::kAero, [](const LogSample& s) { return s.aero.force_N.z(); }},
    {"tau_aero_x_Nm",     Group::kAero, [](const LogSample& s) { return s.aero.torque_Nm.x(); }},
    {"tau_aero_y_Nm",     Group::kAero, [](const LogSample& s) { return s.aero.torque_Nm.y(); }},
    {"tau_aero_z_Nm",     Group::kAero, [](const LogSample& s) { return s.aero.torque_Nm.z(); }},
};
// clang-format on

#if defined(__linux__)
cpu_set_t process_cores() noexcept {
  cpu_set_t cores;
  CPU_ZERO(&cores);
  if (sched_getaffinity(0, sizeof cores, &cores) != 0) CPU_ZERO(&cores);
  return cores;
}
cpu_set_t g_process_cores = process_cores();  // before any thread narrows its own
#endif

/// Moves a new thread off the calling thread's core. Linux starts a thread on its creator's
/// core and an idle core pulls it over only at the next load balance, milliseconds later:
/// preempted by its log, the loop of a cold free_flight run took 8-11 ms instead of 7.
void start_elsewhere(std::thread& t) noexcept {
#if defined(__linux__)
  cpu_set_t others = g_process_cores;
  const int here = sched_getcpu();
  if (here >= 0) CPU_CLR(here, &others);
  if (CPU_COUNT(&others) > 0) (void)pthread_setaffinity_np(t.native_handle(), sizeof others, &others);
#else
  (void)t;
#endif
}
/// Lets the calling thread run on any of the process's cores again.
void any_core() noexcept {
#if defined(__linux__)
  if (CPU_COUNT(&g_process_cores) > 0)
    (void)pthread_setaffinity_np(pthread_self(), sizeof g_process_cores, &g_process_cores);
#endif
}

/// dst = src, written around the cache (non-temporal stores): the formatting thread on another
/// core has read this slot's previous record, and ordinary stores would first have to take each
/// of its cache lines back from that core.
void stream_copy(const LogSample& src, LogSample& dst) noexcept {
#if defined(__SSE2__)
  static_assert(sizeof(LogSample) % 16 == 0 && alignof(LogSample) >= 16, "copied in 16-byte blocks");
  const auto* from = reinterpret_cast<const __m128i*>(&src);
  auto* to = reinterpret_cast<__m128i*>(&dst);
  for (std::size_t i = 0; i < sizeof(LogSample) / 16; ++i) _mm_stream_si128(to + i, _mm_load_si128(from + i));
#else
  dst = src;
#endif
}

}  // namespace

FlightLog::FlightLog(io::CsvLog& csv, bool estimator, bool apf, bool aero, std::size_t rows, bool thread)
    : csv_(csv) {
  std::vector<std::string> names;
  for (const Column& c : kColumns) {
    if ((c.group == Group::kEstimator && !estimator) || (c.group == Group::kApf && !apf) ||
        (c.group == Group::kAero && !aero))
      continue;
    names.push_back(c.name);
    values_.push_back(c.value);
  }
  csv_ = io::CsvLog(std::move(names));
  row_.resize(values_.size());
  if (thread && std::thread::hardware_concurrency() > 1) {
    ring_ = std::make_unique<LogSample[]>(kRing);
    try {
      thread_ = std::thread([this, rows] { work(rows); });
      start_elsewhere(thread_);
      return;
    } catch (const std::system_error&) {  // no thread to be had: format in the loop
    }
  }
  csv_.reserve_rows(rows);
}

FlightLog::~FlightLog() {
  if (thread_.joinable()) stop();
}

LogSample& FlightLog::next() { return staging_; }

void FlightLog::commit() {
  if (!thread_.joinable()) {
    format(staging_);
    return;
  }
  // A full ring: the formatting has fallen behind (a log at every step). Wake it and wait.
  if (committed_ - formatted_seen_ >= kRing) {
    publish();
    while (committed_ - (formatted_seen_ = formatted_.load(std::memory_order_acquire)) >= kRing) {
      wake_.notify_one();
      std::this_thread::yield();
    }
  }
  stream_copy(staging_, ring_[committed_ % kRing]);
  // Published 16 at a time: the fence that orders the streamed records before the release
  // store waits for them to reach memory, a few hundred ns each time.
  if (++committed_ % kPublishEvery == 0) publish();
}

void FlightLog::publish() noexcept {
#if defined(__SSE2__)
  _mm_sfence();  // the streamed records before the release store that publishes them
#endif
  published_.store(committed_, std::memory_order_release);
}

void FlightLog::finish() {
  if (thread_.joinable()) stop();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void FlightLog::format(LogSample& s) {
  s.q = Eigen::Quaterniond(s.x.R);
  for (std::size_t i = 0; i < values_.size(); ++i) row_[i] = values_[i](s);
  csv_.row(row_.data(), row_.size());
}

// The formatting thread: it reserves the text (so that its pages are mapped here, not in the
// loop), then formats rows as they are published, in order. It sleeps while there are fewer
// than half a ring of rows waiting, waking every 100 us to look: the loop never has to wake it
// except when the ring is full and at the end.
void FlightLog::work(std::size_t rows) noexcept {
  try {
    csv_.reserve_rows(rows);
  } catch (...) {
    error_ = std::current_exception();
  }
  any_core();  // started off the loop's core; from now on the scheduler's to place
  std::size_t n = 0;
  for (;;) {
    for (const std::size_t ready = published_.load(std::memory_order_acquire); n < ready;) {
      if (!error_) {
        try {
          format(ring_[n % kRing]);
        } catch (...) {
          error_ = std::current_exception();  // the rest are consumed unformatted
        }
      }
      if ((++n & 31) == 0) formatted_.store(n, std::memory_order_release);  // room for a waiting loop
    }
    formatted_.store(n, std::memory_order_release);
    if (done_.load(std::memory_order_acquire) && n == published_.load(std::memory_order_acquire)) return;
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, std::chrono::microseconds(100), [&] {
      return done_.load(std::memory_order_acquire) || published_.load(std::memory_order_acquire) - n >= kRing / 2;
    });
  }
}

void FlightLog::stop() noexcept {
  publish();
  {
    std::lock_guard<std::mutex> lock(mutex_);  // so that the thread cannot miss the wake-up
    done_.store(true, std::memory_order_release);
  }
  wake_.notify_one();
  thread_.join();
}

}  // namespace geoflight::sim::detail
