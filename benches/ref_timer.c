/* Bare reference timer loop: clock_nanosleep on absolute 1 ms deadlines (no model, no DDS).
 * Prints the wake-up lateness p50/p99/max in microseconds as JSON.
 *   ref_timer SECONDS [PERIOD_NS] */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static int cmp(const void *a, const void *b) {
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  double secs = argc > 1 ? atof(argv[1]) : 30.0;
  long period = argc > 2 ? atol(argv[2]) : 1000000L;
  long n = (long)(secs * 1e9 / period);
  long *late = malloc(sizeof(long) * (size_t)n);
  if (!late) return 1;
  struct timespec next, now;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long i = 0; i < n; i++) {
    next.tv_nsec += period;
    while (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; next.tv_sec++; }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    clock_gettime(CLOCK_MONOTONIC, &now);
    late[i] = (now.tv_sec - next.tv_sec) * 1000000000L + (now.tv_nsec - next.tv_nsec);
  }
  qsort(late, (size_t)n, sizeof(long), cmp);
  printf("{\"ticks\": %ld, \"wake_p50_us\": %.1f, \"wake_p99_us\": %.1f, \"wake_max_us\": %.1f}\n", n,
         late[n / 2] / 1e3, late[(long)(n * 0.99)] / 1e3, late[n - 1] / 1e3);
  free(late);
  return 0;
}
