#include "core/registration/kd_tree.hpp"

#include <algorithm>

namespace hg {
namespace {

struct KnnHeap {
  KdTree::Neighbor* out;
  int k;
  int count = 0;
  float worst;

  void push(int index, float d2) {
    // Insertion into a sorted array: k is small (normals use 10–30).
    int i = count < k ? count++ : k - 1;
    while (i > 0 && out[i - 1].distance2 > d2) {
      out[i] = out[i - 1];
      --i;
    }
    out[i] = {index, d2};
    if (count == k) worst = std::min(worst, out[k - 1].distance2);
  }
};

}  // namespace

KdTree::KdTree(const std::vector<Eigen::Vector3f>& points, int leaf_size)
    : m_leaf_size(std::max(1, leaf_size)) {
  if (points.empty()) return;
  // Build on (point, index) records so that partitioning moves contiguous memory.
  std::vector<Record> records(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) records[i] = {points[i], static_cast<int>(i)};
  m_nodes.reserve(2 * points.size() / static_cast<std::size_t>(m_leaf_size) + 2);
  buildNode(records, 0, static_cast<int>(points.size()), 0);
  m_points.resize(points.size());
  m_index.resize(points.size());
  m_position.resize(points.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    m_points[i] = records[i].p;
    m_index[i] = records[i].index;
    m_position[static_cast<std::size_t>(records[i].index)] = static_cast<int>(i);
  }
}

int KdTree::buildNode(std::vector<Record>& records, int begin, int end, int depth) {
  const int id = static_cast<int>(m_nodes.size());
  m_nodes.emplace_back();
  if (end - begin <= m_leaf_size || depth > 60) {
    m_nodes[id] = {0.0f, -1, begin, end};
    return id;
  }
  Eigen::Vector3f lo = records[begin].p, hi = lo;
  for (int i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(records[i].p);
    hi = hi.cwiseMax(records[i].p);
  }
  int dim = 0;
  (hi - lo).maxCoeff(&dim);
  if (!(hi[dim] - lo[dim] > 0.0f)) {  // all points coincide (or are not finite): one leaf
    m_nodes[id] = {0.0f, -1, begin, end};
    return id;
  }
  const int mid = begin + (end - begin) / 2;
  std::nth_element(records.begin() + begin, records.begin() + mid, records.begin() + end,
                   [dim](const Record& x, const Record& y) { return x.p[dim] < y.p[dim]; });
  const float split = records[mid].p[dim];
  buildNode(records, begin, mid, depth + 1);
  const int right = buildNode(records, mid, end, depth + 1);
  m_nodes[id] = {split, dim, right, 0};
  return id;
}

template <class Limit, class Visit>
void KdTree::search(const Eigen::Vector3f& query, Limit limit, Visit visit) const {
  // Explicit stack of (node, lower bound on the squared distance to its cell).
  struct Entry {
    int node;
    float bound;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.bound > limit()) continue;
    int node = entry.node;
    for (;;) {
      const Node& n = m_nodes[node];
      if (n.dim < 0) {
        for (int i = n.a; i < n.b; ++i) visit(i, (m_points[i] - query).squaredNorm());
        break;
      }
      const float diff = query[n.dim] - n.split;
      const int near_child = diff < 0.0f ? node + 1 : n.a;
      const int far_child = diff < 0.0f ? n.a : node + 1;
      const float bound = std::max(entry.bound, diff * diff);
      if (bound <= limit() && top < 128) stack[top++] = {far_child, bound};
      node = near_child;
    }
  }
}

KdTree::Neighbor KdTree::nearest(const Eigen::Vector3f& query, float max_distance2) const {
  return nearest(query, max_distance2, -1);
}

KdTree::Neighbor KdTree::nearest(const Eigen::Vector3f& query, float max_distance2,
                                 int hint) const {
  Neighbor best{-1, max_distance2};
  if (m_nodes.empty()) return best;
  if (hint >= 0 && static_cast<std::size_t>(hint) < m_position.size()) {
    const int at = m_position[static_cast<std::size_t>(hint)];
    const float d2 = (m_points[static_cast<std::size_t>(at)] - query).squaredNorm();
    if (d2 < max_distance2) best = {at, d2};
  }
  search(
      query, [&] { return best.distance2; },
      [&](int i, float d2) {
        if (d2 < best.distance2) best = {i, d2};
      });
  if (best.index >= 0) best.index = m_index[best.index];
  return best;
}

int KdTree::knn(const Eigen::Vector3f& query, int k, Neighbor* out, float max_distance2) const {
  if (m_nodes.empty() || k <= 0) return 0;
  KnnHeap heap{out, k, 0, max_distance2};
  search(
      query, [&] { return heap.worst; },
      [&](int i, float d2) {
        if (d2 < heap.worst) heap.push(i, d2);
      });
  for (int i = 0; i < heap.count; ++i) out[i].index = m_index[out[i].index];
  return heap.count;
}

void KdTree::radius(const Eigen::Vector3f& query, float radius, std::vector<int>& out) const {
  if (m_nodes.empty()) return;
  const float r2 = radius * radius;
  search(
      query, [r2] { return r2; },
      [&](int i, float d2) {
        if (d2 <= r2) out.push_back(m_index[i]);
      });
}

}  // namespace hg
