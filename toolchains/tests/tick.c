/* Hion — a 1 kHz SysTick interrupt with WFI in between, as a firmware loop's tick would run.
 * Under qemu -icount shift=0,sleep=off (qemu-run.sh's default) idle time costs nothing. */
#include <stdint.h>
#include <stdio.h>

#include "hion_target.h"

static volatile uint32_t g_ticks;

void SysTick_Handler(void) { ++g_ticks; }  /* overrides the weak handler of startup.c */

int main(void) {
  HION_SYST_CSR = 0;
  HION_SYST_RVR = HION_CPU_HZ / 1000u - 1u; /* 1 ms */
  HION_SYST_CVR = 0;
  HION_SYST_CSR = (1u << 2) | (1u << 1) | 1u; /* processor clock, TICKINT, ENABLE */
  uint32_t woken = 0;
  while (g_ticks < 100) {
    __asm__ volatile("wfi");
    ++woken;
  }
  HION_SYST_CSR = 0;
  printf("%lu ticks of 1 ms, woken %lu times\n", (unsigned long)g_ticks, (unsigned long)woken);
  return g_ticks == 100 ? 0 : 1;
}
