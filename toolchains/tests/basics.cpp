// Hion — checks the startup code: .data copied, .bss zeroed, static constructors run, FPU on,
// printf of floats (newlib-nano with PRINTF_FLOAT), the SysTick instruction counter, and main's
// return value (42) reaching the host as QEMU's exit code.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "hion_target.h"

namespace {
int g_initialised = 7;  // .data
int g_zeroed;           // .bss
struct Constructed {
  Constructed() : value(11) {}
  int value;
};
Constructed g_constructed;  // needs __libc_init_array
volatile float g_two = 2.0f;

// n iterations of a two-instruction loop (subs, bne).
void Spin(unsigned n) { __asm__ volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n)::"cc"); }
}  // namespace

int main() {
  int failures = 0;
  if (g_initialised != 7) std::printf("FAIL .data not copied\n"), ++failures;
  if (g_zeroed != 0) std::printf("FAIL .bss not zeroed\n"), ++failures;
  if (g_constructed.value != 11) std::printf("FAIL static constructor not run\n"), ++failures;
  const float root = std::sqrt(g_two);
  std::printf("sqrt(2) = %.7f\n", static_cast<double>(root));
  if (std::fabs(root - 1.4142135f) > 1e-6f) std::printf("FAIL float arithmetic\n"), ++failures;

  hion_counter_start();
  const std::uint32_t t0 = hion_counter_read();
  Spin(100000);
  const std::uint32_t ticks = hion_counter_elapsed(t0, hion_counter_read());
  // 200000 instructions of the loop plus a handful around it: 5000 ticks of 40 instructions.
  std::printf("counter: %lu ticks for 200000 instructions\n", static_cast<unsigned long>(ticks));
  if (ticks == 5000 || ticks == 5001) {
    std::printf("counter: 40 instructions per tick\n");
  } else {
    std::printf("counter: not an instruction count (qemu without -icount shift=0?)\n");
  }
  std::printf("stack used %lu of %lu bytes\n", static_cast<unsigned long>(hion_stack_used()),
              static_cast<unsigned long>(hion_stack_size()));
  return failures == 0 ? 42 : 1;
}
