// log.csv formatted on its own thread (RunOptions::log_thread, the default) is the text the
// loop formatting each row itself gives, byte for byte: for every column group (estimator,
// APF, aerodynamics), for the float on-board loop, and for a log at every step, where the
// loop outruns the formatting and the ring of records wraps and fills again and again.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"

using namespace geoflight;

namespace {

std::string data(const std::string& name) { return std::string(GEOFLIGHT_DATA_DIR) + "/" + name; }

void expect_same_text(const std::string& file, const std::vector<std::string>& overrides, double duration_s) {
  SCOPED_TRACE(file);
  const scenario::Scenario sc = scenario::load_scenario(data(file), overrides);
  sim::RunOptions threaded, in_loop;
  threaded.duration_s = in_loop.duration_s = duration_s;
  in_loop.log_thread = false;
  const sim::RunResult a = sim::run(sc, threaded), b = sim::run(sc, in_loop);
  ASSERT_GT(b.log.rows(), 10u);
  EXPECT_EQ(a.log.rows(), b.log.rows());
  EXPECT_TRUE(a.log.text() == b.log.text()) << "the threaded log differs";
  EXPECT_EQ(a.summary.status, b.summary.status);
}

}  // namespace

TEST(LogThread, SameTextAsTheLoopFormattingIt) {
  expect_same_text("free_flight.yaml", {}, -1.0);                         // 100 Hz, to its end
  expect_same_text("free_flight.yaml", {"log.rate_hz=1000"}, 4.0);        // every step: a full ring
  expect_same_text("mass_estimation.yaml", {}, 6.0);                      // the estimator's columns
  expect_same_text("gazebo_offline.yaml", {"log.rate_hz=1000"}, 5.0);     // the APF's columns
  expect_same_text("turbulence_hover.yaml", {}, 4.0);                     // wind and aerodynamics
  expect_same_text("free_flight.yaml", {"controller.precision=float"}, 5.0);  // the float loop
}
