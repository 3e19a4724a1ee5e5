// pthread_mutex_clocklock for the ThreadSanitizer build: this TSan intercepts
// pthread_mutex_timedlock but not glibc's newer pthread_mutex_clocklock (llvm-project issue
// 62623), which std::timed_mutex::try_lock_until calls and Fast DDS's timed mutexes use all over.
// A lock TSan does not see makes every unlock "an unlock of an unlocked mutex" and hides the
// happens-before that lock gives, so each hand-off of data under such a lock (a send resource,
// a payload) looks like a race. Every executable of the SEAL_TSAN build exports this definition;
// libfastrtps's calls resolve to it and reach TSan's timedlock interceptor.
#include <pthread.h>
#include <sanitizer/tsan_interface.h>
#include <time.h>

namespace {

// `abstime` on `clock` as the same deadline on CLOCK_REALTIME (timedlock's clock).
timespec to_realtime(clockid_t clock, const timespec* abstime) {
  if (clock == CLOCK_REALTIME) return *abstime;
  timespec now_clock{}, now_real{};
  clock_gettime(clock, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  constexpr long long kNs = 1000000000LL;
  const long long left =
      (abstime->tv_sec - now_clock.tv_sec) * kNs + (abstime->tv_nsec - now_clock.tv_nsec);
  const long long at = now_real.tv_sec * kNs + now_real.tv_nsec + left;
  return timespec{static_cast<time_t>(at / kNs), static_cast<long>(at % kNs)};
}

}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const timespec* abstime) {
  // A recursive mutex made by PTHREAD_RECURSIVE_MUTEX_INITIALIZER_NP (std::recursive_timed_mutex)
  // never went through pthread_mutex_init, so TSan does not know it may be locked again (the low
  // two bits of glibc's __kind are the mutex type).
  if ((mutex->__data.__kind & 3) == PTHREAD_MUTEX_RECURSIVE_NP)
    __tsan_mutex_create(mutex, __tsan_mutex_write_reentrant);
  const timespec deadline = to_realtime(clock, abstime);
  return pthread_mutex_timedlock(mutex, &deadline);
}
