// The fixed-rate loop example (examples/fixed_rate_loop/hover_and_step.hpp) as Cortex-M7
// firmware, with the controller and allocator in float (and once more in double, to compare):
// the same hover and step, with the same pass criterion (final error below 1 cm),
// built without exceptions, RTTI or heap and run under QEMU's mps2-an500 with semihosting.
// It also counts the SysTick ticks of each controller-and-allocation cycle and of each
// estimator update; run with `-icount shift=0` QEMU advances its clock one nanosecond per
// instruction, so ticks measure instructions (calibrated below), not Cortex-M7 cycles.

#include <cstdint>

#include "firmware_io.hpp"
#include "hover_and_step.hpp"
#include "units.hpp"

namespace {

// Ticks between start() and stop(), summed; SysTick counts down and wraps at 2^24.
struct SysTickTimer {
  std::uint64_t ticks = 0;
  long cycles = 0;
  std::uint32_t t0 = 0;
  void start() noexcept { t0 = firmware::systick_now(); }
  void stop() noexcept {
    ticks += (t0 - firmware::systick_now()) & 0x00FFFFFFu;
    ++cycles;
  }
};

// Instructions per SysTick tick, from 100 000 NOPs (100 x 1000; the loop adds 0.3 %).
double instructions_per_tick() {
  SysTickTimer t;
  t.start();
  for (int i = 0; i < 100; ++i) asm volatile(".rept 1000\n\tnop\n\t.endr");
  t.stop();
  return t.ticks > 0 ? 100000.0 / static_cast<double>(t.ticks) : 0.0;
}

void report(const char* what, const SysTickTimer& t, double per_tick) {
  firmware::write(what);
  firmware::write(": ");
  firmware::write_int(t.cycles);
  firmware::write(" cycles, ");
  firmware::write_int(static_cast<long long>(static_cast<double>(t.ticks) * per_tick / t.cycles + 0.5));
  firmware::write(" instructions each (QEMU icount)\n");
}

// " <f><unit> (float), <d><unit> (double)": one quantity in both precisions.
void write_both(long long f, long long d, const char* unit) {
  firmware::write(" ");
  firmware::write_int(f);
  firmware::write(unit);
  firmware::write(" (float), ");
  firmware::write_int(d);
  firmware::write(unit);
  firmware::write(" (double)");
}

}  // namespace

int main() {
  firmware::systick_start();
  const double per_tick = instructions_per_tick();
  firmware::write("firmware_m7: calibration ");
  firmware::write_int(static_cast<long long>(per_tick * 1000.0 + 0.5));
  firmware::write(" instructions per 1000 SysTick ticks\n");

  // The firmware's configuration: the controller and allocator in float. The same flight in
  // double, for comparison (the M7's FPU has both precisions).
  SysTickTimer control_f, control_d;
  const example::HoverAndStepResult f = example::fly_hover_and_step<float>(control_f);
  const example::HoverAndStepResult d = example::fly_hover_and_step<double>(control_d);
  for (const example::HoverAndStepResult* r : {&f, &d}) {
    if (r->error) {
      firmware::write("firmware_m7: refused: ");
      firmware::write(r->error.where), firmware::write(": "), firmware::write(r->error.field), firmware::write(" ");
      firmware::write(r->error.message), firmware::write("\n");
      return 2;
    }
  }
  for (const example::HoverAndStepResult* r : {&f, &d}) {
    firmware::write(r == &f ? "firmware_m7 (float): " : "firmware_m7 (double): ");
    firmware::write_int(r->ticks);
    firmware::write(" ticks at 1000 Hz, final position error ");
    firmware::write_int(static_cast<long long>(r->final_error_m * 1e9 + 0.5));
    firmware::write(" nm, saturated cycles ");
    firmware::write_int(r->saturated_cycles);
    firmware::write("\n");
  }
  report("firmware_m7: controller + allocation (float)", control_f, per_tick);
  report("firmware_m7: controller + allocation (double)", control_d, per_tick);

  SysTickTimer estimation_f, estimation_d;
  const long long mass_f = units::estimate_hover_mass<float>(estimation_f);  // 1e-9 kg
  const long long mass_d = units::estimate_hover_mass<double>(estimation_d);
  firmware::write("firmware_m7: estimated mass after 3 s of hover");
  write_both(mass_f / 1000000, mass_d / 1000000, " g");
  firmware::write("\n");
  report("firmware_m7: wrench + mass estimator (float)", estimation_f, per_tick);
  report("firmware_m7: wrench + mass estimator (double)", estimation_d, per_tick);

  using units::kAllocatorBytes, units::kAllocatorFloatBytes, units::kControllerBytes, units::kControllerFloatBytes;
  using units::kMassEstimatorBytes, units::kMassEstimatorFloatBytes, units::kWrenchEstimatorBytes,
      units::kWrenchEstimatorFloatBytes;
  const auto bytes = [](std::size_t n) { return static_cast<long long>(n); };
  firmware::write("firmware_m7: RAM of the objects (bytes): controller");
  write_both(bytes(kControllerFloatBytes), bytes(kControllerBytes), "");
  firmware::write("; allocator");
  write_both(bytes(kAllocatorFloatBytes), bytes(kAllocatorBytes), "");
  firmware::write("; wrench estimator");
  write_both(bytes(kWrenchEstimatorFloatBytes), bytes(kWrenchEstimatorBytes), "");
  firmware::write("; mass estimator");
  write_both(bytes(kMassEstimatorFloatBytes), bytes(kMassEstimatorBytes), "");
  firmware::write("\n");
  return f.final_error_m < 0.01 && d.final_error_m < 0.01 ? 0 : 1;
}
