/* Hion — startup code for Cortex-M4F / Cortex-M7 firmware on QEMU's MPS2 boards (mps2-an386,
 * mps2-an500), newlib-nano with semihosting (librdimon). Replaces crt0 (-nostartfiles).
 *
 * Reset_Handler (assembly, touches no FPU or stack before the FPU is on):
 *   1. SP := __stack_top__; enable CP10/CP11 (CPACR |= 0xF << 20), DSB, ISB — before any floating
 *      point instruction can run (the compiler may use FPU registers anywhere in C code);
 *   2. paints the main stack with a pattern (hion_stack_used() measures the high-water mark);
 *   3. hion_start() in C: copies .data from flash, zeroes .bss, tells newlib where the heap ends,
 *      enables the MemManage/BusFault/UsageFault handlers, divide-by-zero trapping and an MPU guard
 *      region below the stack, opens the semihosting console (initialise_monitor_handles), runs
 *      static constructors (__libc_init_array) and finally exit(main()): the exit code reaches the
 *      host through semihosting (SYS_EXIT_EXTENDED), so qemu-system-arm exits with it.
 *
 * Faults and unexpected exceptions print a one-line report (exception, pc, lr, fault status
 * registers, "stack overflow" when the guard was hit) through semihosting and exit with
 * HION_EXIT_FAULT (99). Interrupt handlers are weak: define e.g. SysTick_Handler or
 * TIMER0_IRQHandler (IRQ 8) to override.
 */
#include <stdint.h>
#include <stdlib.h>

#include "hion_target.h"

/* ---- symbols from the linker script (hion-cortex-m-sections.ld) ---------------------------- */
extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __heap_end__[];
extern uint32_t __stack_guard__[], __stack_limit__[], __stack_top__[];
extern uint32_t __stack_guard_size[];

/* ---- newlib / librdimon -------------------------------------------------------------------- */
extern unsigned int __heap_limit; /* librdimon's _sbrk refuses to grow the heap past it */
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
extern int main(void);

/* __libc_init_array calls _init and exit() calls _fini: crti.o would provide them. */
void _init(void) {}
void _fini(void) {}

#define HION_STACK_PAINT 0x57AC57ACu

/* ---- system control registers --------------------------------------------------------------- */
#define SCB_CCR (*(volatile uint32_t*)0xE000ED14u)
#define SCB_SHCSR (*(volatile uint32_t*)0xE000ED24u)
#define SCB_CFSR (*(volatile uint32_t*)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t*)0xE000ED2Cu)
#define SCB_MMFAR (*(volatile uint32_t*)0xE000ED34u)
#define SCB_BFAR (*(volatile uint32_t*)0xE000ED38u)
#define MPU_TYPE (*(volatile uint32_t*)0xE000ED90u)
#define MPU_CTRL (*(volatile uint32_t*)0xE000ED94u)
#define MPU_RNR (*(volatile uint32_t*)0xE000ED98u)
#define MPU_RBAR (*(volatile uint32_t*)0xE000ED9Cu)
#define MPU_RASR (*(volatile uint32_t*)0xE000EDA0u)

/* ---- semihosting (used directly on the fault path, where newlib may be broken) ------------- */
static int hion_semihost(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
static void hion_write0(const char* s) { hion_semihost(0x04 /* SYS_WRITE0 */, s); }
static void __attribute__((noreturn)) hion_exit_now(int code) {
  const uint32_t block[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (uint32_t)code};
  hion_semihost(0x20 /* SYS_EXIT_EXTENDED */, block);
  for (;;) {
  }
}

/* ---- reset ---------------------------------------------------------------------------------- */
void hion_start(void) __attribute__((noreturn, used));
void Reset_Handler(void) __attribute__((naked, noreturn));

void Reset_Handler(void) {
  __asm__ volatile(
      "ldr   r0, =__stack_top__        \n"
      "mov   sp, r0                    \n"
      /* CPACR (0xE000ED88) |= 0xF << 20: full access to CP10 and CP11 (the FPU). */
      "ldr   r0, =0xE000ED88           \n"
      "ldr   r1, [r0]                  \n"
      "orr   r1, r1, #(0xF << 20)      \n"
      "str   r1, [r0]                  \n"
      "dsb                             \n"
      "isb                             \n"
      /* Paint [__stack_limit__, __stack_top__) for hion_stack_used(). */
      "ldr   r0, =__stack_limit__      \n"
      "ldr   r1, =__stack_top__        \n"
      "ldr   r2, =0x57AC57AC           \n"
      "1:                              \n"
      "cmp   r0, r1                    \n"
      "bhs   2f                        \n"
      "str   r2, [r0], #4              \n"
      "b     1b                        \n"
      "2:                              \n"
      "b     hion_start                \n");
}

static void hion_protect(void) {
  /* Report MemManage, BusFault and UsageFault as themselves rather than as HardFault. */
  SCB_SHCSR |= (1u << 16) | (1u << 17) | (1u << 18);
  SCB_CCR |= 1u << 4; /* DIV_0_TRP: integer division by zero is a UsageFault */
  /* MPU region 0: the guard below the stack, no access, never executable. */
  if (((MPU_TYPE >> 8) & 0xFFu) != 0) {
    const uint32_t size = (uint32_t)(uintptr_t)__stack_guard_size; /* power of two, >= 32 */
    uint32_t log2 = 0;
    while ((1u << log2) < size) ++log2;
    MPU_RNR = 0;
    MPU_RBAR = (uint32_t)(uintptr_t)__stack_guard__;
    MPU_RASR = (1u << 28) /* XN */ | (0u << 24) /* AP: no access */ | ((log2 - 1u) << 1) | 1u;
    MPU_CTRL = (1u << 2) /* PRIVDEFENA: default map elsewhere */ | 1u /* ENABLE */;
    __asm__ volatile("dsb\n isb" ::: "memory");
  }
}

void hion_start(void) {
  for (uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0;
  __heap_limit = (unsigned int)(uintptr_t)__heap_end__;
  hion_protect();
  initialise_monitor_handles();
  __libc_init_array();
  exit(main());
}

uint32_t hion_stack_used(void) {
  const uint32_t* p = __stack_limit__;
  while (p < __stack_top__ && *p == HION_STACK_PAINT) ++p;
  return (uint32_t)((uintptr_t)__stack_top__ - (uintptr_t)p);
}

uint32_t hion_stack_size(void) {
  return (uint32_t)((uintptr_t)__stack_top__ - (uintptr_t)__stack_limit__);
}

/* ---- faults --------------------------------------------------------------------------------- */
static char* hion_put_str(char* out, const char* s) {
  while (*s) *out++ = *s++;
  return out;
}
static char* hion_put_hex(char* out, uint32_t v) {
  out = hion_put_str(out, "0x");
  for (int shift = 28; shift >= 0; shift -= 4) *out++ = "0123456789abcdef"[(v >> shift) & 0xFu];
  return out;
}
static char* hion_put_dec(char* out, uint32_t v) {
  char digits[10];
  int n = 0;
  do {
    digits[n++] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v != 0);
  while (n > 0) *out++ = digits[--n];
  return out;
}

/* A private stack for the reporter: the main stack may be what overflowed. */
static uint64_t hion_fault_stack[128];
uint64_t* const hion_fault_stack_top = hion_fault_stack + 128;

void hion_fault_report(const uint32_t* frame, uint32_t exc_return, uint32_t ipsr)
    __attribute__((noreturn, used));

void hion_fault_report(const uint32_t* frame, uint32_t exc_return, uint32_t ipsr) {
  static const char* const kNames[16] = {"thread", "reset", "NMI", "HardFault", "MemManage fault",
                                         "BusFault", "UsageFault", "exception 7", "exception 8",
                                         "exception 9", "exception 10", "SVCall", "DebugMonitor",
                                         "exception 13", "PendSV", "SysTick"};
  const uint32_t exception = ipsr & 0x1FFu;
  const uint32_t cfsr = SCB_CFSR, hfsr = SCB_HFSR, mmfar = SCB_MMFAR, bfar = SCB_BFAR;
  char line[320];
  char* p = hion_put_str(line, "hion: fatal: ");
  if (exception < 16) {
    p = hion_put_str(p, kNames[exception]);
  } else {
    p = hion_put_str(p, "unexpected interrupt IRQ");
    p = hion_put_dec(p, exception - 16u);
  }
  /* The stacked frame is readable only if it lies in RAM above the guard. */
  const uintptr_t f = (uintptr_t)frame;
  if ((f & 3u) == 0 && f >= (uintptr_t)__data_start__ && f + 32u <= (uintptr_t)__stack_top__ &&
      !(f + 32u > (uintptr_t)__stack_guard__ && f < (uintptr_t)__stack_limit__)) {
    p = hion_put_str(p, " pc=");
    p = hion_put_hex(p, frame[6]);
    p = hion_put_str(p, " lr=");
    p = hion_put_hex(p, frame[5]);
  } else {
    p = hion_put_str(p, " (exception frame unreadable)");
  }
  p = hion_put_str(p, " sp=");
  p = hion_put_hex(p, (uint32_t)f);
  p = hion_put_str(p, " exc_return=");
  p = hion_put_hex(p, exc_return);
  p = hion_put_str(p, " CFSR=");
  p = hion_put_hex(p, cfsr);
  p = hion_put_str(p, " HFSR=");
  p = hion_put_hex(p, hfsr);
  if (cfsr & (1u << 7)) { /* MMARVALID */
    p = hion_put_str(p, " MMFAR=");
    p = hion_put_hex(p, mmfar);
  }
  if (cfsr & (1u << 15)) { /* BFARVALID */
    p = hion_put_str(p, " BFAR=");
    p = hion_put_hex(p, bfar);
  }
  const int guard_hit =
      ((cfsr & (1u << 7)) && mmfar >= (uintptr_t)__stack_guard__ &&
       mmfar < (uintptr_t)__stack_limit__) ||
      (cfsr & (1u << 4)) /* MSTKERR: stacking for the exception entry faulted */ ||
      (f >= (uintptr_t)__stack_guard__ && f < (uintptr_t)__stack_limit__ + 32u);
  if (guard_hit) p = hion_put_str(p, " -- stack overflow (MPU guard below the stack)");
  if (cfsr & (1u << 25)) p = hion_put_str(p, " -- integer division by zero");
  if (cfsr & (1u << 19)) p = hion_put_str(p, " -- coprocessor access (FPU disabled?)");
  p = hion_put_str(p, "\n");
  *p = '\0';
  hion_write0(line);
  hion_exit_now(HION_EXIT_FAULT);
}

/* Every fault and unexpected exception: find the stacked frame, switch to the private stack and
 * report. */
void hion_fault_entry(void) __attribute__((naked));
void hion_fault_entry(void) {
  __asm__ volatile(
      "tst   lr, #4                    \n"
      "ite   eq                        \n"
      "mrseq r0, msp                   \n"
      "mrsne r0, psp                   \n"
      "mov   r1, lr                    \n"
      "mrs   r2, ipsr                  \n"
      "ldr   r3, =hion_fault_stack_top \n"
      "ldr   r3, [r3]                  \n"
      "mov   sp, r3                    \n"
      "b     hion_fault_report         \n");
}

#define HION_WEAK_HANDLER(name) void name(void) __attribute__((weak, alias("hion_fault_entry")))
HION_WEAK_HANDLER(NMI_Handler);
HION_WEAK_HANDLER(HardFault_Handler);
HION_WEAK_HANDLER(MemManage_Handler);
HION_WEAK_HANDLER(BusFault_Handler);
HION_WEAK_HANDLER(UsageFault_Handler);
HION_WEAK_HANDLER(SVC_Handler);
HION_WEAK_HANDLER(DebugMon_Handler);
HION_WEAK_HANDLER(PendSV_Handler);
HION_WEAK_HANDLER(SysTick_Handler);
/* External interrupts of the MPS2 FPGA images (CMSDK): 0-5 UART0-2 RX/TX, 6-7 GPIO, 8 TIMER0,
 * 9 TIMER1, 10 DUALTIMER, 11 SPI, 12 UART overflow, 13 Ethernet, 14-31 others. */
HION_WEAK_HANDLER(IRQ0_Handler);
HION_WEAK_HANDLER(IRQ1_Handler);
HION_WEAK_HANDLER(IRQ2_Handler);
HION_WEAK_HANDLER(IRQ3_Handler);
HION_WEAK_HANDLER(IRQ4_Handler);
HION_WEAK_HANDLER(IRQ5_Handler);
HION_WEAK_HANDLER(IRQ6_Handler);
HION_WEAK_HANDLER(IRQ7_Handler);
HION_WEAK_HANDLER(TIMER0_IRQHandler);
HION_WEAK_HANDLER(TIMER1_IRQHandler);
HION_WEAK_HANDLER(DUALTIMER_IRQHandler);
HION_WEAK_HANDLER(IRQ11_Handler);
HION_WEAK_HANDLER(IRQ12_Handler);
HION_WEAK_HANDLER(IRQ13_Handler);
HION_WEAK_HANDLER(IRQ14_Handler);
HION_WEAK_HANDLER(IRQ15_Handler);
HION_WEAK_HANDLER(IRQ16_Handler);
HION_WEAK_HANDLER(IRQ17_Handler);
HION_WEAK_HANDLER(IRQ18_Handler);
HION_WEAK_HANDLER(IRQ19_Handler);
HION_WEAK_HANDLER(IRQ20_Handler);
HION_WEAK_HANDLER(IRQ21_Handler);
HION_WEAK_HANDLER(IRQ22_Handler);
HION_WEAK_HANDLER(IRQ23_Handler);
HION_WEAK_HANDLER(IRQ24_Handler);
HION_WEAK_HANDLER(IRQ25_Handler);
HION_WEAK_HANDLER(IRQ26_Handler);
HION_WEAK_HANDLER(IRQ27_Handler);
HION_WEAK_HANDLER(IRQ28_Handler);
HION_WEAK_HANDLER(IRQ29_Handler);
HION_WEAK_HANDLER(IRQ30_Handler);
HION_WEAK_HANDLER(IRQ31_Handler);

typedef void (*hion_vector)(void);
#define HION_INITIAL_SP ((hion_vector)(uintptr_t)__stack_top__)

__attribute__((section(".isr_vector"), used)) const hion_vector hion_vector_table[16 + 32] = {
    HION_INITIAL_SP,   Reset_Handler,     NMI_Handler,          HardFault_Handler,
    MemManage_Handler, BusFault_Handler,  UsageFault_Handler,   0,
    0,                 0,                 0,                    SVC_Handler,
    DebugMon_Handler,  0,                 PendSV_Handler,       SysTick_Handler,
    IRQ0_Handler,      IRQ1_Handler,      IRQ2_Handler,         IRQ3_Handler,
    IRQ4_Handler,      IRQ5_Handler,      IRQ6_Handler,         IRQ7_Handler,
    TIMER0_IRQHandler, TIMER1_IRQHandler, DUALTIMER_IRQHandler, IRQ11_Handler,
    IRQ12_Handler,     IRQ13_Handler,     IRQ14_Handler,        IRQ15_Handler,
    IRQ16_Handler,     IRQ17_Handler,     IRQ18_Handler,        IRQ19_Handler,
    IRQ20_Handler,     IRQ21_Handler,     IRQ22_Handler,        IRQ23_Handler,
    IRQ24_Handler,     IRQ25_Handler,     IRQ26_Handler,        IRQ27_Handler,
    IRQ28_Handler,     IRQ29_Handler,     IRQ30_Handler,        IRQ31_Handler,
};
