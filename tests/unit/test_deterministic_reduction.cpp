// DeterministicReduction (core/dynamics/deterministic_reduction.h): the per-particle sums of random
// chunked lists, on 1 to 4 threads, equal bit for bit a plain serial loop written in the order the
// header states (body entries, then partner entries in list order, then the own row's sum).
#include "dynamics/deterministic_reduction.h"

#include "common/parallel.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

namespace ds = depostress;

namespace {

struct RandomCase {
  int n = 0;
  std::vector<int> row, col;            // candidates in row order, row < col
  std::vector<int> list;                // per candidate position (chunks write their entries at their piece's start)
  std::vector<ds::ListChunk> chunks;
  std::vector<double> pair_force, pair_moment;  // [3] per list position
  std::vector<int> body_particle;
  std::vector<double> body_force, body_moment;  // [3] per body entry
  std::vector<double> radius, force0, moment0;  // per particle
};

// Values over many magnitudes, so that another summation order changes the rounding.
double value(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-20, 20);
  return std::ldexp(u(rng), e(rng));
}

RandomCase make_case(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  RandomCase c;
  c.n = n;
  for (int i = 0; i < n; ++i) {
    std::vector<int> partners;
    const int m = std::uniform_int_distribution<int>(0, 7)(rng);
    for (int q = 0; q < m && i + 1 < n; ++q) partners.push_back(std::uniform_int_distribution<int>(i + 1, n - 1)(rng));
    std::sort(partners.begin(), partners.end());
    partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
    for (const int j : partners) c.row.push_back(i), c.col.push_back(j);
  }
  const int n_pairs = static_cast<int>(c.row.size());
  // Pieces of the candidates, each listing a random subset at its start; the rest of its
  // positions hold stale entries (as contact_loops::list_touching leaves them) the sums must skip.
  const int n_pieces = std::uniform_int_distribution<int>(1, 9)(rng);
  c.list.resize(n_pairs);
  c.pair_force.resize(3 * static_cast<std::size_t>(n_pairs));
  c.pair_moment.resize(c.pair_force.size());
  for (double& x : c.pair_force) x = value(rng);
  for (double& x : c.pair_moment) x = value(rng);
  for (int p = 0; p < n_pieces; ++p) {
    const int begin = static_cast<int>(static_cast<long>(n_pairs) * p / n_pieces);
    const int end = static_cast<int>(static_cast<long>(n_pairs) * (p + 1) / n_pieces);
    int listed = 0;
    for (int k = begin; k < end; ++k) {
      c.list[begin + listed] = k;
      listed += std::bernoulli_distribution(0.45)(rng) ? 1 : 0;
    }
    c.chunks.push_back({begin, listed});
  }
  for (int i = 0; i < n; ++i)
    if (std::bernoulli_distribution(0.2)(rng)) c.body_particle.push_back(i);
  std::shuffle(c.body_particle.begin(), c.body_particle.end(), rng);
  for (std::size_t m = 0; m < 3 * c.body_particle.size(); ++m) c.body_force.push_back(value(rng)), c.body_moment.push_back(value(rng));
  for (int i = 0; i < n; ++i) c.radius.push_back(std::uniform_real_distribution<double>(0.01, 0.1)(rng));
  for (int q = 0; q < 3 * n; ++q) c.force0.push_back(value(rng)), c.moment0.push_back(value(rng));
  return c;
}

// The order of the header, written as plainly as possible.
void serial_sum(const RandomCase& c, bool with_moment, std::vector<double>& force, std::vector<double>& moment) {
  force = c.force0, moment = c.moment0;
  for (std::size_t m = 0; m < c.body_particle.size(); ++m)
    for (int d = 0; d < 3; ++d) {
      force[3 * c.body_particle[m] + d] += c.body_force[3 * m + d];
      if (with_moment) moment[3 * c.body_particle[m] + d] += c.body_moment[3 * m + d];
    }
  int current = -1;
  double row_force[3] = {0, 0, 0}, row_moment[3] = {0, 0, 0};
  auto flush = [&] {
    if (current < 0) return;
    for (int d = 0; d < 3; ++d) {
      force[3 * current + d] += row_force[d];
      if (with_moment) moment[3 * current + d] += c.radius[current] * row_moment[d];
    }
  };
  for (const auto& [first, count] : c.chunks)
    for (int a = first; a < first + count; ++a) {
      const int k = c.list[a], i = c.row[k], j = c.col[k];
      if (i != current) {
        flush();
        current = i;
        for (int d = 0; d < 3; ++d) row_force[d] = 0.0, row_moment[d] = 0.0;
      }
      for (int d = 0; d < 3; ++d) {
        row_force[d] += c.pair_force[3 * a + d];
        force[3 * j + d] -= c.pair_force[3 * a + d];
        if (with_moment) {
          row_moment[d] += c.pair_moment[3 * a + d];
          moment[3 * j + d] += c.radius[j] * c.pair_moment[3 * a + d];
        }
      }
    }
  flush();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class ThreadsForced : public ::testing::Test {
 protected:
  void SetUp() override { saved_threshold_ = ds::parallel_threshold(), ds::parallel_threshold() = 0; }
  void TearDown() override { ds::parallel_threshold() = saved_threshold_, omp_set_num_threads(1); }
  long saved_threshold_ = 0;
};

}  // namespace

TEST_F(ThreadsForced, DeterministicReductionEqualsTheSerialSumBitForBitOnOneToFourThreads) {
  ds::DeterministicReduction reduction;  // one object across cases: its hand-over lists are reused
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int n = seed <= 4 ? static_cast<int>(seed) : static_cast<int>(std::mt19937_64(seed)() % 3000 + 2);
    const RandomCase c = make_case(seed, n);
    for (const bool with_moment : {true, false}) {
      std::vector<double> ref_force, ref_moment;
      serial_sum(c, with_moment, ref_force, ref_moment);
      for (int threads = 1; threads <= 4; ++threads) {
        omp_set_num_threads(threads);
        std::vector<double> force = c.force0, moment = c.moment0;
        const ds::DeterministicReduction::BodyEntries body{c.body_particle.data(),
                                                           static_cast<int>(c.body_particle.size()),
                                                           c.body_force.data(), c.body_moment.data()};
        const ds::DeterministicReduction::PairEntries pairs{
            c.row.data(), c.col.data(), ds::ChunkedList{c.list.data(), c.chunks.data(), static_cast<int>(c.chunks.size())},
            c.pair_force.data(), with_moment ? c.pair_moment.data() : nullptr};
        reduction.add(body, pairs, c.radius.data(), n, force.data(), with_moment ? moment.data() : nullptr);
        EXPECT_TRUE(same_bits(force, ref_force)) << "seed " << seed << ", " << threads << " threads, n = " << n;
        EXPECT_TRUE(same_bits(moment, ref_moment)) << "seed " << seed << ", " << threads << " threads, n = " << n;
      }
    }
  }
}

TEST(ChunkedList, FirstOfRowCountsTheEntriesOfEarlierRowsOverTheChunks) {
  // Candidates 0..5 with rows {0, 0, 1, 2, 2, 3}; chunk 0 lists {0, 2} of [0, 3), chunk 1 {4} of [3, 6).
  const std::vector<int> row{0, 0, 1, 2, 2, 3};
  const std::vector<int> list{0, 2, -1, 4, -1, -1};
  const std::vector<ds::ListChunk> chunks{{0, 2}, {3, 1}};
  const ds::ChunkedList l{list.data(), chunks.data(), 2};
  EXPECT_EQ(l.size(), 3);
  EXPECT_EQ(l.first_of_row(row.data(), 0), 0);
  EXPECT_EQ(l.first_of_row(row.data(), 1), 1);
  EXPECT_EQ(l.first_of_row(row.data(), 2), 2);
  EXPECT_EQ(l.first_of_row(row.data(), 3), 3);
  EXPECT_EQ(l.first_of_row(row.data(), 4), 3);
  std::vector<std::pair<int, int>> runs;
  l.for_runs(1, 3, [&](int a, int b) { runs.push_back({a, b}); });
  EXPECT_EQ(runs, (std::vector<std::pair<int, int>>{{1, 2}, {3, 4}}));
}
