// The k-d tree against brute force on seeded random clouds.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

std::vector<Eigen::Vector3f> randomCloud(Rng& rng, std::size_t n) {
  std::vector<Eigen::Vector3f> points(n);
  for (auto& p : points)
    p = Eigen::Vector3f(static_cast<float>(rng.uniform(-1, 1)),
                        static_cast<float>(rng.uniform(-1, 1)),
                        static_cast<float>(rng.uniform(0, 0.2)));  // flat, as scans are
  return points;
}

TEST(KdTree, NearestMatchesBruteForce) {
  Rng rng(3);
  for (int c = 0; c < test::caseCount(20); ++c) {
    const auto points = randomCloud(rng, 1 + rng.below(3000));
    const KdTree tree(points);
    for (int q = 0; q < 50; ++q) {
      const Eigen::Vector3f query(static_cast<float>(rng.uniform(-1.2, 1.2)),
                                  static_cast<float>(rng.uniform(-1.2, 1.2)),
                                  static_cast<float>(rng.uniform(-0.2, 0.4)));
      float best = std::numeric_limits<float>::infinity();
      for (const auto& p : points) best = std::min(best, (p - query).squaredNorm());
      const KdTree::Neighbor nb = tree.nearest(query);
      ASSERT_GE(nb.index, 0);
      EXPECT_FLOAT_EQ(nb.distance2, best);
      EXPECT_FLOAT_EQ((points[nb.index] - query).squaredNorm(), best);
      // With a radius: none when the nearest is farther.
      EXPECT_EQ(tree.nearest(query, 0.5f * best).index, -1);
    }
  }
}

// The hinted search (ICP's partner of the previous iteration) answers as a scan of every point
// in input order would: the least distance, bit for bit as Eigen's squaredNorm() sums it, the
// hint kept on a tie; among equidistant others the same one as the search without a hint.
TEST(KdTree, HintedNearestMatchesBruteForceToTheBit) {
  Rng rng(11);
  for (int c = 0; c < test::caseCount(20); ++c) {
    auto points = randomCloud(rng, 1 + rng.below(3000));
    // Duplicates and points on a 1 cm lattice make exact ties, as voxel grids do.
    for (std::size_t i = 0; i + 1 < points.size(); i += 7) points[i + 1] = points[i];
    for (std::size_t i = 3; i < points.size(); i += 11)
      points[i] = (points[i] * 100.0f).array().round().matrix() / 100.0f;
    const KdTree tree(points);
    for (int q = 0; q < 100; ++q) {
      Eigen::Vector3f query = points[rng.below(points.size())] +
                              0.02f * Eigen::Vector3f(static_cast<float>(rng.uniform(-1, 1)),
                                                      static_cast<float>(rng.uniform(-1, 1)),
                                                      static_cast<float>(rng.uniform(-1, 1)));
      if (q % 4 == 0) query = (query * 100.0f).array().round().matrix() / 100.0f;
      float best = std::numeric_limits<float>::infinity();
      for (const auto& p : points) best = std::min(best, (p - query).squaredNorm());
      const int hint = static_cast<int>(rng.below(points.size()));
      const KdTree::Neighbor hinted = tree.nearest(query, 0.05f, hint);
      const KdTree::Neighbor plain = tree.nearest(query, 0.05f);
      if (!(best < 0.05f)) {
        EXPECT_EQ(hinted.index, -1);
        EXPECT_EQ(plain.index, -1);
        continue;
      }
      ASSERT_GE(hinted.index, 0);
      ASSERT_GE(plain.index, 0);
      EXPECT_EQ(hinted.distance2, best);
      EXPECT_EQ(plain.distance2, best);
      EXPECT_EQ((points[static_cast<std::size_t>(hinted.index)] - query).squaredNorm(), best);
      EXPECT_EQ((points[static_cast<std::size_t>(plain.index)] - query).squaredNorm(), best);
      if ((points[static_cast<std::size_t>(hint)] - query).squaredNorm() == best)
        EXPECT_EQ(hinted.index, hint);
      else
        EXPECT_EQ(hinted.index, plain.index);
    }
  }
}

TEST(KdTree, KnnAndRadiusMatchBruteForce) {
  Rng rng(5);
  const auto points = randomCloud(rng, 2000);
  const KdTree tree(points);
  KdTree::Neighbor found[16];
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3f query = points[rng.below(points.size())] + Eigen::Vector3f(0.01f, 0, 0);
    std::vector<float> d2;
    for (const auto& p : points) d2.push_back((p - query).squaredNorm());
    std::vector<float> sorted = d2;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(tree.knn(query, 16, found), 16);
    for (int k = 0; k < 16; ++k) EXPECT_FLOAT_EQ(found[k].distance2, sorted[k]) << k;
    std::vector<int> inside;
    tree.radius(query, 0.1f, inside);
    const auto expected = std::count_if(d2.begin(), d2.end(), [](float v) { return v <= 0.01f; });
    EXPECT_EQ(static_cast<long>(inside.size()), expected);
    for (int i : inside) EXPECT_LE(d2[static_cast<std::size_t>(i)], 0.01f);
  }
}

TEST(KdTree, EmptyAndDuplicatePoints) {
  const KdTree empty(std::vector<Eigen::Vector3f>{});
  EXPECT_EQ(empty.nearest(Eigen::Vector3f::Zero()).index, -1);
  KdTree::Neighbor found[4];
  EXPECT_EQ(empty.knn(Eigen::Vector3f::Zero(), 4, found), 0);
  const std::vector<Eigen::Vector3f> same(500, Eigen::Vector3f(1, 2, 3));
  const KdTree tree(same);
  EXPECT_FLOAT_EQ(tree.nearest(Eigen::Vector3f(1, 2, 4)).distance2, 1.0f);
  EXPECT_EQ(tree.knn(Eigen::Vector3f(1, 2, 3), 4, found), 4);
}

}  // namespace
}  // namespace hg
