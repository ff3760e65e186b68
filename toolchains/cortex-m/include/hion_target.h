/* Hion — what the Cortex-M startup code (toolchains/cortex-m/startup.c) offers to firmware.
 *
 * C and C++. On the host (no __ARM_ARCH_*M__ profile) every function is a harmless stub, so the
 * same firmware source builds for the host and for the targets without #ifdefs:
 * HION_ON_TARGET tells which one it is.
 *
 *   Instruction/cycle counter (SysTick, 24 bits):
 *     hion_counter_start();                 // takes over SysTick: free-running, no interrupt
 *     uint32_t t0 = hion_counter_read();
 *     ...work...
 *     uint32_t ticks = hion_counter_elapsed(t0, hion_counter_read());
 *   SysTick runs from the processor clock, HION_CPU_HZ (25 MHz on QEMU's MPS2 boards). QEMU does
 *   not emulate the DWT cycle counter; under `qemu-system-arm -icount shift=0` (the default of
 *   toolchains/qemu-run.sh) one instruction is exactly 1 ns of virtual time, so
 *   instructions = ticks * HION_NS_PER_TICK (= 40), resolution 40 instructions, deterministic.
 *   Without -icount the readings follow the host's wall clock. The counter wraps after 2^24 ticks
 *   (671 ms at 25 MHz): time shorter stretches, or sum several.
 *
 *   Stack high-water mark: hion_stack_used() (bytes of the main stack ever written since reset;
 *   the startup code paints the stack), hion_stack_size().
 *
 * Exit codes: main's return value reaches the host through semihosting (qemu-run.sh returns it).
 * A fault handler prints the fault and exits with HION_EXIT_FAULT.
 */
#ifndef HION_TARGET_H_
#define HION_TARGET_H_

#include <stdint.h>

#define HION_EXIT_FAULT 99

#if defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_8M_MAIN__)
#define HION_ON_TARGET 1
#else
#define HION_ON_TARGET 0
#endif

/* Processor (and SysTick) clock of QEMU's mps2-an386 / mps2-an500 boards. */
#define HION_CPU_HZ 25000000u
#define HION_NS_PER_TICK (1000000000u / HION_CPU_HZ)

#ifdef __cplusplus
extern "C" {
#endif

#if HION_ON_TARGET

#define HION_SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define HION_SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define HION_SYST_CVR (*(volatile uint32_t*)0xE000E018u)

/* Starts SysTick as a free-running 24-bit down counter on the processor clock (no interrupt). */
static inline void hion_counter_start(void) {
  HION_SYST_CSR = 0;
  HION_SYST_RVR = 0x00FFFFFFu;
  HION_SYST_CVR = 0;                /* any write clears it; reloads on the next tick */
  HION_SYST_CSR = (1u << 2) | 1u;   /* CLKSOURCE = processor clock, ENABLE, no TICKINT */
}
static inline uint32_t hion_counter_read(void) { return HION_SYST_CVR; }

/* Bytes of the main stack used since reset (high-water mark) and its size. */
uint32_t hion_stack_used(void);
uint32_t hion_stack_size(void);

#else  /* host */

static inline void hion_counter_start(void) {}
static inline uint32_t hion_counter_read(void) { return 0; }
static inline uint32_t hion_stack_used(void) { return 0; }
static inline uint32_t hion_stack_size(void) { return 0; }

#endif

/* Ticks between two readings (the counter counts down). */
static inline uint32_t hion_counter_elapsed(uint32_t start, uint32_t end) {
  return (start - end) & 0x00FFFFFFu;
}

#ifdef __cplusplus
}  /* extern "C" */
#endif

#endif /* HION_TARGET_H_ */
