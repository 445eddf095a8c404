/* Bare-metal start-up for QEMU's mps2-an500 (Cortex-M7): the vector table, a reset handler
   that enables the FPU before any floating-point instruction, copies .data, clears .bss and
   runs the static constructors, and Arm semihosting for output and the exit status (QEMU:
   -semihosting-config enable=on). C, because C++ may not call main. No heap: _sbrk refuses
   every request, so anything that allocates fails loudly. */

#include <stdint.h>

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);
int main(void);
void _exit(int status) __attribute__((noreturn));

/* Semihosting call: operation in r0, argument in r1, result in r0. */
int geoflight_semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

enum { kSysWrite0 = 0x04, kSysExit = 0x18 };
/* 32-bit SYS_EXIT carries only a reason: QEMU exits 0 for ApplicationExit, 1 otherwise. */
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUN_TIME_ERROR 0x20023u

void _exit(int status) {
  geoflight_semihost(kSysExit, (const void*)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                                      : ADP_STOPPED_RUN_TIME_ERROR));
  for (;;) {
  }
}

void* _sbrk(int increment) {
  (void)increment;
  return (void*)-1;
}

static void __attribute__((noinline)) start_program(void) {
  const uint32_t* from = &__data_load;
  for (uint32_t* to = &__data_start; to < &__data_end;) *to++ = *from++;
  for (uint32_t* p = &__bss_start; p < &__bss_end;) *p++ = 0;
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
  _exit(main());
}

void __attribute__((noreturn)) geoflight_reset_handler(void) {
  /* CPACR: full access to CP10 and CP11 (the FPU); until then any VFP instruction faults. */
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  start_program();
  for (;;) {
  }
}

static void __attribute__((noreturn)) fault_handler(void) {
  geoflight_semihost(kSysWrite0, "firmware: fault\n");
  _exit(1);
}

/* The vector table: the initial stack pointer, then reset, NMI, HardFault, MemManage,
   BusFault and UsageFault. */
struct vector_table {
  uint32_t* stack_top;
  void (*handlers[6])(void);
};
__attribute__((section(".vectors"), used)) const struct vector_table geoflight_vectors = {
    &__stack_top,
    {geoflight_reset_handler, fault_handler, fault_handler, fault_handler, fault_handler, fault_handler},
};
