// Semihosted text and integers, and the SysTick counter (firmware_io.hpp).
#include "firmware_io.hpp"

extern "C" int geoflight_semihost(int op, const void* arg);

namespace firmware {

void write(const char* text) { geoflight_semihost(0x04, text); }  // SYS_WRITE0

void write_int(long long v) {
  char buf[24];
  char* p = buf + sizeof buf;
  *--p = '\0';
  const bool negative = v < 0;
  unsigned long long u = negative ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
  do {
    *--p = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  if (negative) *--p = '-';
  write(p);
}

namespace {
volatile std::uint32_t* const kSysTick = reinterpret_cast<volatile std::uint32_t*>(0xE000E010);
}

void systick_start() {
  kSysTick[1] = 0x00FFFFFF;  // SYST_RVR: the full 24 bits
  kSysTick[2] = 0;           // SYST_CVR
  kSysTick[0] = 0x5;         // SYST_CSR: enabled, processor clock, no interrupt
}

std::uint32_t systick_now() { return kSysTick[2]; }

}  // namespace firmware
