#pragma once
/// A static 3-D k-d tree over float points: nearest, k-nearest and radius queries. Built once,
/// queried from any number of threads (queries are const and allocate nothing).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace hg {

/// Median-split k-d tree with leaf buckets; indices refer to the input vector.
class KdTree {
 public:
  /// One query answer: the point's index in the input and its squared distance (m²).
  struct Neighbor {
    int index = -1;
    float distance2 = std::numeric_limits<float>::infinity();
  };

  KdTree() = default;
  /// Builds over a copy of `points` (indices refer to this vector).
  explicit KdTree(const std::vector<Eigen::Vector3f>& points, int leaf_size = 10);

  std::size_t size() const { return m_index.size(); }
  bool empty() const { return m_index.empty(); }
  /// The nearest point strictly closer than sqrt(max_distance2); index −1 when none is.
  Neighbor nearest(const Eigen::Vector3f& query,
                   float max_distance2 = std::numeric_limits<float>::infinity()) const;
  /// The same, starting from the input point `hint` (an index into the input, or −1): the answer
  /// is `hint` itself unless another point lies strictly closer. A good hint (the partner of the
  /// previous ICP iteration) prunes most of the search.
  Neighbor nearest(const Eigen::Vector3f& query, float max_distance2, int hint) const;
  /// Up to `k` nearest points into `out` (closest first); returns how many were found.
  int knn(const Eigen::Vector3f& query, int k, Neighbor* out,
          float max_distance2 = std::numeric_limits<float>::infinity()) const;
  /// Indices of every point within `radius` metres (unordered), appended to `out`.
  void radius(const Eigen::Vector3f& query, float radius, std::vector<int>& out) const;

 private:
  struct Node {
    float split = 0.0f;
    std::int32_t dim = -1;  ///< −1: leaf
    std::int32_t a = 0;     ///< leaf: first point; inner: right child (left is the next node)
    std::int32_t b = 0;     ///< leaf: one past the last point
  };

  struct Record {
    Eigen::Vector3f p;
    int index;
  };
  int buildNode(std::vector<Record>& records, int begin, int end, int depth);
  /// The squared distance of tree point `i` to `query`, x² + (y² + z²) as Eigen's
  /// `squaredNorm()` sums it, so every query reports the same value to the bit.
  float distance2(int i, const Eigen::Vector3f& query) const;
  /// Updates `best` (tree order) to the first point of [begin, end) strictly closer than it.
  void nearestInLeaf(int begin, int end, const Eigen::Vector3f& query, Neighbor& best) const;
  /// Visits every leaf point whose cell may lie closer than `limit()` (squared; it may shrink as
  /// `visit(tree_index, d2)` sees points), nearest cells first along the way.
  template <class Limit, class Visit>
  void search(const Eigen::Vector3f& query, Limit limit, Visit visit) const;

  std::vector<Node> m_nodes;
  /// The points in tree order, one array per axis (a leaf's coordinates lie side by side for
  /// the four-wide distance loop), each padded by three entries past the last point.
  std::vector<float> m_x, m_y, m_z;
  std::vector<int> m_index;     ///< tree order → input index
  std::vector<int> m_position;  ///< input index → tree order
  int m_leaf_size = 10;
};

}  // namespace hg
