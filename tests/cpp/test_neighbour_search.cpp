// Neighbour search (§4.2.2, appendix E) against the O(N^2) reference; determinism across
// thread counts; Morton ordering is a permutation that improves locality.
#include <algorithm>
#include <set>

#include "greenwater/morton.hpp"
#include "greenwater/neighbour_search.hpp"
#include "greenwater/parallel.hpp"
#include "test_support.hpp"

namespace gw {

template <class C>
class NeighbourSearch : public ::testing::Test {};
TYPED_TEST_SUITE(NeighbourSearch, test::AllConfigs);

TYPED_TEST(NeighbourSearch, EqualsBruteForceWithOneAndTwoThreads) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const int n = D == 2 ? 3000 : 2000;
  for (unsigned seed : {1u, 2u}) {
    const auto x = test::random_cloud<D, R>(n, 1.0, seed);
    const Span<const Vec<D, R>> s{x.data(), static_cast<Index>(x.size())};
    const R radius = R(D == 2 ? 0.05 : 0.12);
    const NeighbourLists ref = find_neighbours_brute_force<D, R>(s, radius);
    NeighbourLists by_threads[2];
    for (int t : {1, 2}) {
      set_openmp_threads(t);
      by_threads[t - 1] = find_neighbours<D, R>(s, radius);
    }
    set_openmp_threads(2);
    // identical, in the same order, whatever the thread count
    EXPECT_EQ(by_threads[0].offsets, by_threads[1].offsets);
    EXPECT_EQ(by_threads[0].indices, by_threads[1].indices);
    const NeighbourLists& l = by_threads[0];
    ASSERT_EQ(l.rows(), ref.rows());
    EXPECT_GT(ref.entries(), 10 * n);  // the test is not vacuous
    for (Index i = 0; i < l.rows(); ++i) {
      std::vector<Index> a(l.indices.begin() + l.offsets[i], l.indices.begin() + l.offsets[i + 1]);
      std::vector<Index> b(ref.indices.begin() + ref.offsets[i], ref.indices.begin() + ref.offsets[i + 1]);
      std::sort(a.begin(), a.end());
      ASSERT_EQ(a, b) << "point " << i;
    }
  }
}

TYPED_TEST(NeighbourSearch, QueriesAtOtherLocationsIncludingOutsideTheCloud) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const auto x = test::random_cloud<D, R>(800, 1.0, 7);
  auto q = test::random_cloud<D, R>(300, 1.4, 8);  // some queries beyond the cloud's box
  for (auto& p : q) p.array() -= R(0.2);
  const R radius = R(0.15);
  const NeighbourLists l = find_neighbours_at<D, R>({x.data(), Index(x.size())}, {q.data(), Index(q.size())}, radius);
  ASSERT_EQ(l.rows(), Index(q.size()));
  for (Index i = 0; i < l.rows(); ++i) {
    std::set<Index> got(l.indices.begin() + l.offsets[i], l.indices.begin() + l.offsets[i + 1]);
    std::set<Index> want;
    for (Index j = 0; j < Index(x.size()); ++j)
      if ((x[j] - q[i]).squaredNorm() < radius * radius) want.insert(j);
    ASSERT_EQ(got, want) << "query " << i;
  }
}

TYPED_TEST(NeighbourSearch, FarOutlierDoesNotExhaustMemory) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  auto x = test::random_cloud<D, R>(500, 1.0, 3);
  x.push_back(Vec<D, R>::Constant(R(1e6)));
  const Span<const Vec<D, R>> s{x.data(), Index(x.size())};
  const CellGrid<D, R> grid(s, R(0.01));
  EXPECT_LE(grid.cells(), std::int64_t(1) << 16);
  const NeighbourLists l = find_neighbours<D, R>(s, R(0.1));
  const NeighbourLists ref = find_neighbours_brute_force<D, R>(s, R(0.1));
  EXPECT_EQ(l.offsets, ref.offsets);
}

TYPED_TEST(NeighbourSearch, MortonOrderIsAPermutationThatShortensJumps) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const auto x = test::random_cloud<D, R>(5000, 1.0, 11);
  const auto order = morton_order<D, R>({x.data(), Index(x.size())}, R(0.02));
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (Index k = 0; k < Index(sorted.size()); ++k) ASSERT_EQ(sorted[k], k);
  double jump_random = 0, jump_morton = 0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    jump_random += (x[k] - x[k - 1]).norm();
    jump_morton += (x[order[k]] - x[order[k - 1]]).norm();
  }
  EXPECT_LT(jump_morton, 0.2 * jump_random);
}

TEST(MortonCode, InterleavesBits) {
  EXPECT_EQ(morton_code(0u, 0u), 0u);
  EXPECT_EQ(morton_code(1u, 0u), 1u);
  EXPECT_EQ(morton_code(0u, 1u), 2u);
  EXPECT_EQ(morton_code(3u, 3u), 15u);
  EXPECT_EQ(morton_code(1u, 0u, 0u), 1u);
  EXPECT_EQ(morton_code(0u, 1u, 0u), 2u);
  EXPECT_EQ(morton_code(0u, 0u, 1u), 4u);
  EXPECT_EQ(morton_code(0x1fffffu, 0x1fffffu, 0x1fffffu), 0x7fffffffffffffffull);
}

}  // namespace gw
