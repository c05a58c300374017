// LD_PRELOAD=libwall_clock_offset.so DLC_TEST_WALL_CLOCK_OFFSET_S=-60 PROGRAM...: the program's
// wall clock (CLOCK_REALTIME, gettimeofday) reads that many seconds off, as on a host whose
// clock is set wrong. Only the wall clock: the steady clock of the protocol's timers is
// untouched. For the tests of a writer whose clock is off (clock_skew_is_named.sh).
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdlib.h>
#include <sys/time.h>
#include <time.h>

static long Offset(void) {
  const char* text = getenv("DLC_TEST_WALL_CLOCK_OFFSET_S");
  return text != NULL ? atol(text) : 0;
}

int clock_gettime(clockid_t id, struct timespec* ts) {
  static int (*real)(clockid_t, struct timespec*) = NULL;
  if (real == NULL) *(void**)&real = dlsym(RTLD_NEXT, "clock_gettime");  // POSIX's idiom
  const int result = real(id, ts);
  if (result == 0 && (id == CLOCK_REALTIME || id == CLOCK_REALTIME_COARSE)) ts->tv_sec += Offset();
  return result;
}

int gettimeofday(struct timeval* tv, void* tz) {
  static int (*real)(struct timeval*, void*) = NULL;
  if (real == NULL) *(void**)&real = dlsym(RTLD_NEXT, "gettimeofday");
  const int result = real(tv, tz);
  if (result == 0) tv->tv_sec += Offset();
  return result;
}
