// A range [0, n) cut into equal pieces that the threads of one parallel region claim in turn
// (one atomic counter): the cost per pair candidate differs between the falling stream and the
// pile, so fixed shares would leave a thread idle. Which thread takes a piece changes no number
// when every item is computed by exactly one iteration.
#pragma once

#include <atomic>

namespace depostress {

class PieceQueue {
 public:
  PieceQueue(int n, int pieces) : n_(n), pieces_(pieces) {}
  int pieces() const { return pieces_; }
  int begin(int c) const { return static_cast<int>(static_cast<long>(n_) * c / pieces_); }
  int end(int c) const { return begin(c + 1); }
  // Calls f(c, begin(c), end(c)) for each piece c the calling thread claims, until none is left.
  template <class F>
  void drain(const F& f) {
    for (int c; (c = next_.fetch_add(1, std::memory_order_relaxed)) < pieces_;) f(c, begin(c), end(c));
  }

 private:
  int n_, pieces_;
  std::atomic<int> next_{0};
};

}  // namespace depostress
