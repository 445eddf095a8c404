// A fixed-rate flight loop on geoflight::core alone (Eigen, no FCL/OctoMap/yaml-cpp): the
// flight itself is in hover_and_step.hpp, which the Cortex-M7 firmware (examples/firmware_m7)
// flies too. Prints the final position error and exits 0 when it is below 1 cm.

#include <cstdio>

#include "hover_and_step.hpp"

int main() {
  const example::HoverAndStepResult r = example::fly_hover_and_step();
  if (r.error) {
    std::printf("fixed_rate_loop: refused: %s: %s %s\n", r.error.where, r.error.field, r.error.message);
    return 2;
  }
  std::printf("fixed_rate_loop: %ld ticks at %.0f Hz (outer loop %.0f Hz), final position error %.6f m, "
              "saturated cycles %d, controller status 0x%x\n",
              r.ticks, r.loop_rate_hz, r.outer_rate_hz, r.final_error_m, r.saturated_cycles, r.controller_status);
  return r.final_error_m < 0.01 ? 0 : 1;
}
