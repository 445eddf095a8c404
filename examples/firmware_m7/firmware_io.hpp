#pragma once
// Output and a clock for the bare-metal example, without the C library's stdio (newlib's
// printf of a double allocates): semihosted text, integers, and the SysTick counter.
#include <cstdint>

namespace firmware {
void write(const char* text);
void write_int(long long v);
void systick_start();
/// SYST_CVR: counts down from 2^24 - 1 at the processor clock, wraps.
std::uint32_t systick_now();
}  // namespace firmware
