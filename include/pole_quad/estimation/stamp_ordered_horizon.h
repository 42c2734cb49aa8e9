// The delayed horizon both estimation cycles share (PX4 EKF2's idea): inputs from several
// streams wait in stamp order until every input that could be stamped before them has had time
// to arrive, then leave oldest first. What a filter fed from here computes depends on the
// stamps alone, not on which topic a transport delivered first, so a replay of the recorded
// inputs reproduces it. "Has had time": stamped at least horizon_s before the newest stamp seen;
// an input arriving stamped before one already released is refused and counted (too late to be
// fused where it belongs), never fused out of order.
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

  explicit StampOrderedHorizon(double horizon_s = 0.0) : horizon_s_(horizon_s) {}
  void setHorizon(double horizon_s) { horizon_s_ = horizon_s; }
  double horizon() const { return horizon_s_; }

  Admission push(double stamp_s, int stream, T value, std::uint64_t* seq = nullptr) {
    if (!std::isfinite(stamp_s)) {
      ++non_finite_;
      return Admission::kNonFinite;
    }
    if (have_released_ && stamp_s < released_until_s_) {
      ++too_late_;
      return Admission::kTooLate;
    }
    Entry e{stamp_s, stream, next_seq_++, std::move(value)};
    if (seq != nullptr) *seq = e.seq;
    auto it = pending_.end();
    while (it != pending_.begin() && after(*(it - 1), e)) --it;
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

 private:
  static bool after(const Entry& a, const Entry& b) {
    if (a.stamp_s != b.stamp_s) return a.stamp_s > b.stamp_s;
    if (a.stream != b.stream) return a.stream > b.stream;
    return a.seq > b.seq;
  }
  template <class F>
  void pop(F& f) {
    Entry e = std::move(pending_.front());
    pending_.pop_front();
    released_until_s_ = e.stamp_s;
    have_released_ = true;
    f(e);
  }

  double horizon_s_;
  std::deque<Entry> pending_;  // stamp order
  bool have_newest_ = false, have_released_ = false;
  double newest_s_ = 0.0, released_until_s_ = 0.0;
  std::uint64_t next_seq_ = 0, too_late_ = 0, non_finite_ = 0;
};

}  // namespace estimation
}  // namespace pole_quad
