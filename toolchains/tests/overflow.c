/* Hion — a stack overflow must end in the MPU guard's MemManage fault (exit 99), not in silent
 * corruption of the heap below the stack. */
#include <stdio.h>

static volatile int depth;

static int Recurse(int n) {
  volatile char frame[128];
  frame[0] = (char)n;
  depth = n;
  return n > 1000000 ? 0 : Recurse(n + 1) + frame[0];
}

int main(void) {
  printf("recursing into a 4 KiB stack\n");
  fflush(stdout);
  return Recurse(0) == 12345 ? 0 : 1;
}
