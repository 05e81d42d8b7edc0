/* Bare reference timer loop: clock_nanosleep on absolute 1 ms deadlines (no model, no DDS).
 * Prints the wake-up lateness p50/p99/max in microseconds as JSON, over the run and after its
 * first second (the node's summary reports the same split).
 *   ref_timer SECONDS [PERIOD_NS] [FIFO_PRIORITY] [LOCK_MEMORY]
 * FIFO_PRIORITY > 0: SCHED_FIFO at that priority; LOCK_MEMORY = 1: mlockall(MCL_CURRENT |
 * MCL_FUTURE), as the node's realtime_priority and lock_memory, so the reference is the
 * machine's own limit under the node's policy. A refused setting is reported in the JSON. */
#define _GNU_SOURCE
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

static int cmp(const void *a, const void *b) {
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  double secs = argc > 1 ? atof(argv[1]) : 30.0;
  long period = argc > 2 ? atol(argv[2]) : 1000000L;
  int prio = argc > 3 ? atoi(argv[3]) : 0;
  int lock = argc > 4 ? atoi(argv[4]) : 0;
  long n = (long)(secs * 1e9 / period);
  long first = (long)(1e9 / period); /* ticks of the first second */
  if (n <= first) first = 0;
  int locked = 0, fifo = 0;
  if (lock) locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (prio > 0) {
    struct sched_param sp = {.sched_priority = prio};
    fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  }
  long *late = malloc(sizeof(long) * (size_t)n);
  if (!late) return 1;
  /* Touch every page before the first deadline, so no tick pays a page fault. */
  memset(late, 0, sizeof(long) * (size_t)n);
  struct timespec next, now;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long i = 0; i < n; i++) {
    next.tv_nsec += period;
    while (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; next.tv_sec++; }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    clock_gettime(CLOCK_MONOTONIC, &now);
    late[i] = (now.tv_sec - next.tv_sec) * 1000000000L + (now.tv_nsec - next.tv_nsec);
  }
  long m = n - first;
  qsort(late + first, (size_t)m, sizeof(long), cmp);
  double s99 = late[first + (long)(m * 0.99)] / 1e3, smax = late[n - 1] / 1e3;
  qsort(late, (size_t)n, sizeof(long), cmp);
  printf("{\"ticks\": %ld, \"wake_p50_us\": %.1f, \"wake_p99_us\": %.1f, \"wake_max_us\": %.1f,"
         " \"steady_wake_p99_us\": %.1f, \"steady_wake_max_us\": %.1f, \"fifo\": %s, \"locked\": %s}\n",
         n, late[n / 2] / 1e3, late[(long)(n * 0.99)] / 1e3, late[n - 1] / 1e3, s99, smax,
         fifo ? "true" : "false", locked ? "true" : "false");
  free(late);
  return 0;
}
