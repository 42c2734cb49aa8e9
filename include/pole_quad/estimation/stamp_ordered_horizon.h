// The delayed horizon both estimation cycles share (PX4 EKF2's idea): inputs from several
// streams wait in stamp order until every input that could be stamped before them has had time
// to arrive, then leave oldest first. What a filter fed from here computes depends on the
// stamps alone, not on which topic a transport delivered first, so a replay of the recorded
// inputs reproduces it. "Has had time": stamped at least horizon_s before the newest stamp seen;
// an input arriving stamped before one already released is refused and counted (too late to be
// fused where it belongs), never fused out of order.
//
// A clock step (NTP or a replaced time source stepping the stamps back, or one stamp far in the
// future) is not lateness: kClockStepConfirmations inputs in a row stamped more than
// max_clock_step_s before the newest stamp seen restart the horizon at the last one's stamp
// (counted; what waited from the old time line is dropped, counted), instead of refusing every
// input until the old time comes round again. One straggler from a stalled transport is not a
// step: it is refused as too late, as before.
// The filters fed from here restart as well (clockSteps() moved): their state's time is of
// the old time line.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <utility>

namespace pole_quad {
namespace estimation {

template <class T>
class StampOrderedHorizon {
 public:
  struct Entry {
    double stamp_s;
    int stream;         // at one stamp, lower streams first (the IMU before what it serves)
    std::uint64_t seq;  // arrival number: only orders repeats of one stamp on one stream
    T value;
  };
  enum class Admission { kPending, kTooLate, kNonFinite };
  // Where an entry stands in stamp order (without its value).
  struct Key {
    double stamp_s = 0.0;
    int stream = 0;
    std::uint64_t seq = 0;
  };
  static Key keyOf(const Entry& e) { return {e.stamp_s, e.stream, e.seq}; }
  // a comes after b in the order entries leave in.
  static bool after(const Key& a, const Key& b) {
    if (a.stamp_s != b.stamp_s) return a.stamp_s > b.stamp_s;
    if (a.stream != b.stream) return a.stream > b.stream;
    return a.seq > b.seq;
  }

  // Far beyond any transport delay or camera period, far below a step worth noticing [s].
  static constexpr double kDefaultMaxClockStepS = 1.0;
  // A step shows in every stream at once: at 100 Hz frames and 60 Hz IMU, 3 inputs are ~20 ms.
  static constexpr int kClockStepConfirmations = 3;

  explicit StampOrderedHorizon(double horizon_s = 0.0,
                               double max_clock_step_s = kDefaultMaxClockStepS)
      : horizon_s_(horizon_s), max_clock_step_s_(max_clock_step_s) {}
  void setHorizon(double horizon_s) { horizon_s_ = horizon_s; }
  double horizon() const { return horizon_s_; }
  // <= 0: no step detection (every input before the released ones is too late).
  void setMaxClockStep(double s) { max_clock_step_s_ = s; }
  double maxClockStep() const { return max_clock_step_s_; }

  Admission push(double stamp_s, int stream, T value, std::uint64_t* seq = nullptr) {
    if (!std::isfinite(stamp_s)) {
      ++non_finite_;
      return Admission::kNonFinite;
    }
    if (max_clock_step_s_ > 0.0 && have_newest_ && stamp_s < newest_s_ - max_clock_step_s_) {
      if (++behind_in_a_row_ >= kClockStepConfirmations) restartAt(stamp_s);
    } else {
      behind_in_a_row_ = 0;
    }
    if (have_released_ && stamp_s < released_until_s_) {
      ++too_late_;
      return Admission::kTooLate;
    }
    Entry e{stamp_s, stream, next_seq_++, std::move(value)};
    if (seq != nullptr) *seq = e.seq;
    auto it = pending_.end();
    while (it != pending_.begin() && after(keyOf(*(it - 1)), keyOf(e))) --it;
    pending_.insert(it, std::move(e));
    if (!have_newest_ || stamp_s > newest_s_) newest_s_ = stamp_s;
    have_newest_ = true;
    return Admission::kPending;
  }

  // Hands f every entry stamped at least horizon_s before the newest stamp, oldest first.
  template <class F>
  void release(F&& f) {
    while (!pending_.empty() && pending_.front().stamp_s <= newest_s_ - horizon_s_) pop(f);
  }
  // Hands f every pending entry (a replay reaching the end of its bag).
  template <class F>
  void releaseAll(F&& f) {
    while (!pending_.empty()) pop(f);
  }
  // Hands f every pending entry stamped at or before t_s, and refuses any stamped before t_s
  // from now on (a filter joined at t_s).
  template <class F>
  void releaseUpTo(double t_s, F&& f) {
    while (!pending_.empty() && pending_.front().stamp_s <= t_s) pop(f);
    released_until_s_ = have_released_ ? std::max(released_until_s_, t_s) : t_s;
    have_released_ = true;
  }

  const std::deque<Entry>& pending() const { return pending_; }
  bool haveNewest() const { return have_newest_; }
  double newest() const { return newest_s_; }
  std::uint64_t tooLate() const { return too_late_; }
  std::uint64_t nonFinite() const { return non_finite_; }
  std::uint64_t clockSteps() const { return clock_steps_; }
  std::uint64_t droppedAtClockSteps() const { return dropped_at_steps_; }

 private:
  // The old time line's entries (stamped beyond the step after t_s) will never be in order
  // with the new one's; entries near t_s are of the new line and stay.
  void restartAt(double t_s) {
    ++clock_steps_;
    behind_in_a_row_ = 0;
    const double keep_until = t_s + max_clock_step_s_;
    std::deque<Entry> kept;
    for (Entry& e : pending_) {
      if (e.stamp_s <= keep_until)
        kept.push_back(std::move(e));
      else
        ++dropped_at_steps_;
    }
    pending_ = std::move(kept);
    have_released_ = false;
    newest_s_ = t_s;
    for (const Entry& e : pending_) newest_s_ = std::max(newest_s_, e.stamp_s);
  }
  template <class F>
  void pop(F& f) {
    Entry e = std::move(pending_.front());
    pending_.pop_front();
    released_until_s_ = e.stamp_s;
    have_released_ = true;
    f(e);
  }

  double horizon_s_, max_clock_step_s_;
  std::deque<Entry> pending_;  // stamp order
  bool have_newest_ = false, have_released_ = false;
  double newest_s_ = 0.0, released_until_s_ = 0.0;
  std::uint64_t next_seq_ = 0, too_late_ = 0, non_finite_ = 0;
  std::uint64_t clock_steps_ = 0, dropped_at_steps_ = 0;
  int behind_in_a_row_ = 0;
};

}  // namespace estimation
}  // namespace pole_quad
