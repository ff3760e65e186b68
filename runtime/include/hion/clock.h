// Hion — the clocks a RecedingController reads time from.
//
// A controller compares times: the time since the last observation is where it plays its plan.
// A time kept as float seconds since boot cannot do that for long: float has 24 bits, so at one
// day of uptime consecutive floats are 7.8 ms apart and a 1 kHz loop cannot tell its ticks
// apart. Hence two clocks:
//
//   SecondsClock<T>   time as seconds of type T (the default, T = the controller's Scalar;
//                     SecondsClock<double> on a host). Fine in double for any uptime; in float
//                     only for minutes — the controller flags a call whose time has become too
//                     coarse for its hold (kStatusCoarseClock).
//   TickClock<Hz>     a free-running unsigned 32-bit tick counter at Hz ticks per second (the
//                     firmware's SysTick count, which wraps after 2^32 ticks: 49.7 days at 1 kHz).
//                     Exact at any uptime: the controller only ever converts differences of
//                     counts, taken modulo 2^32, to seconds.
//
// A clock is a type with
//   using Time;                                         what the controller's calls take
//   static bool IsFinite(Time t);
//   template <class S> static S Seconds(Time t, Time epoch);   t − epoch in seconds
//   template <class S> static S Resolution(Time t);     the spacing of the clock's times at t
//   static constexpr bool kExact;                       differences are exact (ticks)
//
// Header-only, no heap, no exceptions.
#ifndef HION_CLOCK_H_
#define HION_CLOCK_H_

#include <cmath>
#include <cstdint>
#include <limits>

namespace hion {

/// Time as seconds of type T (see file comment).
template <class T>
struct SecondsClock {
  using Time = T;
  static constexpr bool kExact = false;
  static bool IsFinite(Time t) { return std::isfinite(t); }
  template <class S>
  static S Seconds(Time t, Time epoch) {
    return static_cast<S>(t - epoch);
  }
  /// The distance from |t| to the next representable time: what a time near t can be off by.
  template <class S>
  static S Resolution(Time t) {
    const T a = std::fabs(t);
    return static_cast<S>(std::nextafter(a, std::numeric_limits<T>::infinity()) - a);
  }
};

/// A free-running 32-bit tick counter at TicksPerSecond (see file comment). Two counts are
/// told apart up to 2^31 ticks (24.8 days at 1 kHz); the controller keeps its own times
/// relative to the last observation, so only a gap of that long without any call is misread.
template <std::uint32_t TicksPerSecond>
struct TickClock {
  static_assert(TicksPerSecond > 0, "a tick clock needs a positive rate");
  using Time = std::uint32_t;
  static constexpr bool kExact = true;
  static constexpr bool IsFinite(Time) { return true; }
  /// t − epoch modulo 2^32 as a signed count in [−2^31, 2^31), in seconds.
  template <class S>
  static S Seconds(Time t, Time epoch) {
    const std::uint32_t d = t - epoch;  // modulo 2^32
    // d − 2^32 for d >= 2^31, without converting a value above INT32_MAX to a signed type.
    const S ticks = d < 0x80000000u ? static_cast<S>(d) : -static_cast<S>(~d) - S(1);
    return ticks / static_cast<S>(TicksPerSecond);
  }
  template <class S>
  static S Resolution(Time) {
    return S(1) / static_cast<S>(TicksPerSecond);
  }
};

}  // namespace hion

#endif  // HION_CLOCK_H_
