#include "core/registration/kd_tree.hpp"

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  m_x.assign(points.size() + 3, 0.0f);
  m_y.assign(points.size() + 3, 0.0f);
  m_z.assign(points.size() + 3, 0.0f);
  m_index.resize(points.size());
  m_position.resize(points.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    m_x[i] = records[i].p.x();
    m_y[i] = records[i].p.y();
    m_z[i] = records[i].p.z();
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
        for (int i = n.a; i < n.b; ++i) visit(i, distance2(i, query));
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

float KdTree::distance2(int i, const Eigen::Vector3f& query) const {
  const auto at = static_cast<std::size_t>(i);
  const float dx = m_x[at] - query.x(), dy = m_y[at] - query.y(), dz = m_z[at] - query.z();
  return dx * dx + (dy * dy + dz * dz);
}

inline void KdTree::nearestInLeaf(int begin, int end, const Eigen::Vector3f& query,
                                  Neighbor& best) const {
#if defined(__SSE2__)
  // Four points at a time, each lane keeping its first strictly closer point; of the lanes
  // holding the least distance the lowest index is the one a scan in order keeps.
  const __m128 qx = _mm_set1_ps(query.x()), qy = _mm_set1_ps(query.y()),
               qz = _mm_set1_ps(query.z());
  __m128 low = _mm_set1_ps(best.distance2);
  __m128i low_index = _mm_set1_epi32(-1);
  __m128i index = _mm_add_epi32(_mm_set1_epi32(begin), _mm_set_epi32(3, 2, 1, 0));
  const __m128i last = _mm_set1_epi32(end - 1);
  for (int i = begin; i < end; i += 4) {
    const auto at = static_cast<std::size_t>(i);
    const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&m_x[at]), qx);
    const __m128 dy = _mm_sub_ps(_mm_loadu_ps(&m_y[at]), qy);
    const __m128 dz = _mm_sub_ps(_mm_loadu_ps(&m_z[at]), qz);
    const __m128 d2 =
        _mm_add_ps(_mm_mul_ps(dx, dx), _mm_add_ps(_mm_mul_ps(dy, dy), _mm_mul_ps(dz, dz)));
    // Closer (false on NaN) and within the leaf.
    const __m128 closer =
        _mm_andnot_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(index, last)), _mm_cmplt_ps(d2, low));
    low = _mm_or_ps(_mm_and_ps(closer, d2), _mm_andnot_ps(closer, low));
    const __m128i taken = _mm_castps_si128(closer);
    low_index = _mm_or_si128(_mm_and_si128(taken, index), _mm_andnot_si128(taken, low_index));
    index = _mm_add_epi32(index, _mm_set1_epi32(4));
  }
  alignas(16) float lane_d2[4];
  alignas(16) int lane_index[4];
  _mm_store_ps(lane_d2, low);
  _mm_store_si128(reinterpret_cast<__m128i*>(lane_index), low_index);
  // A lane's find lies strictly below the best on entry, so a tie is with another lane's find.
  for (int j = 0; j < 4; ++j) {
    if (lane_index[j] < 0) continue;
    if (lane_d2[j] < best.distance2 || (lane_d2[j] == best.distance2 && lane_index[j] < best.index))
      best = {lane_index[j], lane_d2[j]};
  }
#else
  for (int i = begin; i < end; ++i) {
    const float d2 = distance2(i, query);
    if (d2 < best.distance2) best = {i, d2};
  }
#endif
}

KdTree::Neighbor KdTree::nearest(const Eigen::Vector3f& query, float max_distance2,
                                 int hint) const {
  Neighbor best{-1, max_distance2};
  if (m_nodes.empty()) return best;
  if (hint >= 0 && static_cast<std::size_t>(hint) < m_position.size()) {
    const int at = m_position[static_cast<std::size_t>(hint)];
    const float d2 = distance2(at, query);
    if (d2 < max_distance2) best = {at, d2};
  }
  // search()'s order without its branches: the far child is written to the stack always and
  // kept when its bound is not above the best distance (as search() stacks it), and a cell whose
  // bound exceeds the best distance when it is taken is skipped, so the same leaves are scanned.
  struct Entry {
    int node;
    float bound;
  };
  Entry stack[64];  // one far child per level: depth ≤ 61
  int top = 0;
  int node = 0;
  float bound = 0.0f;
  for (;;) {
    if (!(bound > best.distance2)) {
      const Node* n = &m_nodes[static_cast<std::size_t>(node)];
      while (n->dim >= 0) {
        const float diff = query[n->dim] - n->split;
        const bool left = diff < 0.0f;
        const float far_bound = std::max(bound, diff * diff);
        stack[top] = {left ? n->a : node + 1, far_bound};
        top += far_bound <= best.distance2 ? 1 : 0;  // kept only if it may hold a closer point
        node = left ? node + 1 : n->a;
        n = &m_nodes[static_cast<std::size_t>(node)];
      }
      nearestInLeaf(n->a, n->b, query, best);
    }
    if (top == 0) break;
    --top;
    node = stack[top].node;
    bound = stack[top].bound;
  }
  if (best.index >= 0) best.index = m_index[static_cast<std::size_t>(best.index)];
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
