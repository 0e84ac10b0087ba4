#include "core/registration/coarse_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/registration/registration_metrics.hpp"

namespace hg::registration_detail {
namespace {

/// max over the scan points of 1 − d²/τ² (an Epanechnikov kernel, as 0..255) on a grid of
/// `cell`, τ = `kernel`. Only the grid's columns along z that some point reaches are stored (a
/// scan is a surface: most of its bounding box is empty); the others read 0.
class ClosenessField {
 public:
  ClosenessField(const PointCloud& scene, double cell, double kernel) : m_cell(cell) {
    Eigen::Vector3f lo = scene.points.front(), hi = lo;
    for (const auto& p : scene.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const float pad = static_cast<float>(kernel + cell);
    m_origin = lo - Eigen::Vector3f::Constant(pad);
    const Eigen::Vector3f size = hi - lo + Eigen::Vector3f::Constant(2 * pad);
    for (int k = 0; k < 3; ++k)
      m_dims[k] = std::max(1, static_cast<int>(std::ceil(size[k] / cell)));
    const int reach = static_cast<int>(std::ceil(kernel / cell));
    const double k2 = kernel * kernel;
    const float cellf = static_cast<float>(cell);
    // Each point's cells; those whose x (or x and y) offset alone reaches the kernel are skipped:
    // their d² can only be larger.
    auto forCells = [&](const Eigen::Vector3f& p, auto&& column, auto&& visit) {
      const Eigen::Vector3f g = (p - m_origin) / cellf;
      const int cx = static_cast<int>(g.x()), cy = static_cast<int>(g.y()),
                cz = static_cast<int>(g.z());
      for (int x = std::max(0, cx - reach); x <= std::min(m_dims[0] - 1, cx + reach); ++x) {
        const float dx = m_origin.x() + (x + 0.5f) * cellf - p.x();
        if (dx * dx >= k2) continue;
        for (int y = std::max(0, cy - reach); y <= std::min(m_dims[1] - 1, cy + reach); ++y) {
          const float dy = m_origin.y() + (y + 0.5f) * cellf - p.y();
          if (dx * dx + dy * dy >= k2) continue;
          std::uint8_t* values = column(x, y);
          for (int z = std::max(0, cz - reach); z <= std::min(m_dims[2] - 1, cz + reach); ++z)
            visit(values, x, y, z);
        }
      }
    };
    constexpr std::uint32_t kEmpty = 0;  // offsets are 1-based
    m_columns.assign(static_cast<std::size_t>(m_dims[0]) * m_dims[1], kEmpty);
    std::uint32_t used = 0;
    for (const auto& p : scene.points)
      forCells(
          p,
          [&](int x, int y) {
            std::uint32_t& column = m_columns[static_cast<std::size_t>(x) * m_dims[1] + y];
            if (column == kEmpty) column = ++used;
            return nullptr;
          },
          [](std::uint8_t*, int, int, int) {});
    m_values.assign(static_cast<std::size_t>(used) * m_dims[2], 0);
    for (const auto& p : scene.points)
      forCells(
          p, [&](int x, int y) { return const_cast<std::uint8_t*>(row(x, y)); },
          [&](std::uint8_t* values, int x, int y, int z) {
            const Eigen::Vector3f c =
                m_origin + Eigen::Vector3f(x + 0.5f, y + 0.5f, z + 0.5f) * static_cast<float>(cell);
            const double d2 = (c - p).squaredNorm();
            if (d2 >= k2) return;
            const auto v = static_cast<std::uint8_t>(255.0 * (1.0 - d2 / k2));
            values[z] = std::max(values[z], v);
          });
  }

  double cell() const { return m_cell; }
  const Eigen::Vector3f& origin() const { return m_origin; }
  int dim(int k) const { return m_dims[k]; }
  /// The values along z at (x, y) (both within the field), nullptr where all are 0.
  const std::uint8_t* row(int x, int y) const {
    const std::uint32_t column = m_columns[static_cast<std::size_t>(x) * m_dims[1] + y];
    return column ? &m_values[static_cast<std::size_t>(column - 1) * m_dims[2]] : nullptr;
  }
  /// Also stores every column decimated by `step` along z (its values at z = p, p + step, … for
  /// each phase p), so that strided reads along z become contiguous ones.
  void decimate(int step) {
    m_step = step;
    m_phase_length = (m_dims[2] + step - 1) / step;
    const std::size_t columns = m_values.size() / static_cast<std::size_t>(m_dims[2]);
    m_decimated.assign(columns * static_cast<std::size_t>(step * m_phase_length), 0);
    for (std::size_t j = 0; j < columns; ++j)
      for (int z = 0; z < m_dims[2]; ++z)
        m_decimated[(j * step + z % step) * m_phase_length + z / step] =
            m_values[j * m_dims[2] + z];
  }
  /// After decimate(): column (x, y)'s values at z = phase + k·step, k = 0, 1, … (nullptr where
  /// all are 0).
  const std::uint8_t* decimated(int x, int y, int phase) const {
    const std::uint32_t column = m_columns[static_cast<std::size_t>(x) * m_dims[1] + y];
    if (!column) return nullptr;
    return &m_decimated[((column - 1) * static_cast<std::size_t>(m_step) + phase) * m_phase_length];
  }
  std::uint8_t at(int x, int y, int z) const {
    using U = unsigned;  // one compare per axis: negatives wrap to large values
    if (U(x) >= U(m_dims[0]) || U(y) >= U(m_dims[1]) || U(z) >= U(m_dims[2])) return 0;
    const std::uint8_t* values = row(x, y);
    return values ? values[z] : 0;
  }

 private:
  double m_cell;
  Eigen::Vector3f m_origin;
  int m_dims[3] = {1, 1, 1};
  std::vector<std::uint32_t> m_columns;   ///< per (x, y): 1 + its column in m_values, 0: none
  std::vector<std::uint8_t> m_values;     ///< the stored columns, m_dims[2] values each
  int m_step = 1, m_phase_length = 0;     ///< decimate()'s step and values per phase
  std::vector<std::uint8_t> m_decimated;  ///< per stored column and phase, m_phase_length values
};

/// std::floor(v) as an int, for |v| well inside int's range (grid coordinates).
inline int floorToInt(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

/// How many of the blurred search's strongest peaks sharpen() re-scores.
constexpr std::size_t kSharpenedPeaks = 128;

/// sharpen()'s local grid of moves: −5, 0 and +5 cm along each axis of the scan.
constexpr int kMoves = 3;
constexpr double kMoveStepM = 0.05;

/// For each of the kMoves³ moves (a, b, c) of the local grid about `origin`, the sum over the
/// points already turned by a pose's rotation (`rotated` = R·p) of `field` at the moved point,
/// into `sums[(a·kMoves + b)·kMoves + c]`. A point's cell along x depends on the move's x alone
/// (and so on), so each point's three cells per axis and nine columns are found once; the sums
/// are of integers, so the same as move by move.
void sumMoves(const ClosenessField& field, const std::vector<Eigen::Vector3f>& rotated,
              const Eigen::Vector3d& origin, long (&sums)[kMoves * kMoves * kMoves]) {
  std::fill(std::begin(sums), std::end(sums), 0L);
  const float inv = 1.0f / static_cast<float>(field.cell());
  const Eigen::Vector3f& o = field.origin();
  float moved[3][kMoves];  // the translation's coordinates, as (origin + step·(a, b, c)) has them
  for (int k = 0; k < 3; ++k)
    for (int m = 0; m < kMoves; ++m)
      moved[k][m] = static_cast<float>(origin[k] + kMoveStepM * static_cast<double>(m - 1));
  using U = unsigned;  // one compare per axis: negatives wrap to large values
  for (const auto& q : rotated) {
    int cell[3][kMoves];
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < kMoves; ++m) cell[k][m] = floorToInt((q[k] + moved[k][m] - o[k]) * inv);
    for (int a = 0; a < kMoves; ++a) {
      if (U(cell[0][a]) >= U(field.dim(0))) continue;
      for (int b = 0; b < kMoves; ++b) {
        if (U(cell[1][b]) >= U(field.dim(1))) continue;
        const std::uint8_t* values = field.row(cell[0][a], cell[1][b]);
        if (!values) continue;
        long* out = &sums[(a * kMoves + b) * kMoves];
        for (int c = 0; c < kMoves; ++c)
          if (U(cell[2][c]) < U(field.dim(2))) out[c] += values[cell[2][c]];
      }
    }
  }
}

/// Re-scores the strongest peaks of the blurred search on a sharp field (2 cm cells, 6 cm
/// kernel), each at its best pose of a small local grid (±5 cm, ±5°): the blurred field finds
/// the basins, the sharp one tells the robot from clutter of its size.
void sharpen(const Model& model, const PointCloud& scene, const HeadPosition& head_world,
             const RegistrationSettings& settings, const Stages& stages,
             std::vector<Candidate>& peaks) {
  const ClosenessField field(scene, 0.02, 0.06);
  const std::size_t count = std::min(peaks.size(), kSharpenedPeaks);
  std::vector<Eigen::Vector3f> rotated;  // a peak's points turned by one of its yaws
  for (std::size_t k = 0; k < count; ++k) {
    if (k % 16 == 0) stages.check("search", k, count);
    Candidate& peak = peaks[k];
    const PointCloud pts =
        capped(settings.visible_only
                   ? select(model.levels[1], facing(model.levels[1], head_world.in(peak.T)))
                   : model.levels[1],
               250);
    double best = -1.0;
    Eigen::Isometry3d best_T = peak.T;
    for (int dyaw = -1; dyaw <= 1; ++dyaw) {
      Eigen::Isometry3d T = peak.T;
      T.linear() =
          peak.T.linear() *
          Eigen::AngleAxisd(dyaw * 5.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      rotated.clear();
      const Eigen::Matrix3f R = T.linear().cast<float>();
      for (const auto& p : pts.points) rotated.push_back(R * p);
      const Eigen::Vector3d origin = T.translation();
      long sums[kMoves * kMoves * kMoves];
      sumMoves(field, rotated, origin, sums);
      // The field's mean (0..1) per move, the first best kept.
      for (int a = 0; a < kMoves; ++a)
        for (int b = 0; b < kMoves; ++b)
          for (int c = 0; c < kMoves; ++c) {
            const long sum = sums[(a * kMoves + b) * kMoves + c];
            const double v = rotated.empty() ? 0.0
                                             : static_cast<double>(sum) /
                                                   (255.0 * static_cast<double>(rotated.size()));
            if (v > best) {
              best = v;
              best_T = T;
              best_T.translation() = origin + kMoveStepM * Eigen::Vector3d(a - 1, b - 1, c - 1);
            }
          }
    }
    peak.T = best_T;
    peak.score = best;
    peak.search_score = best;
  }
  peaks.resize(count);
  std::sort(peaks.begin(), peaks.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
}

}  // namespace

std::vector<Candidate> coarseSearch(const Model& model, const PointCloud& scene,
                                    const Eigen::Isometry3d& guess, const HeadPosition& head_world,
                                    const RegistrationSettings& settings, const Stages& stages) {
  const double cell = 0.04, kernel = 0.15, step = 0.1;
  ClosenessField field(scene, cell, kernel);
  const PointCloud& coarse_model = model.levels[0];
  const int yaws =
      std::max(1, static_cast<int>(std::lround(360.0 / std::max(1.0, settings.yaw_step_deg))));
  const int reach = static_cast<int>(std::floor(settings.search_extent_m / step + 1e-9));
  const int step_cells = static_cast<int>(std::lround(step / cell));
  field.decimate(step_cells);
  const int side = 2 * reach + 1;
  std::vector<Candidate> all;
  std::vector<int> base;
  std::vector<int> scores(static_cast<std::size_t>(side) * side * side);
  for (int k = 0; k < yaws; ++k) {
    stages.check("search", static_cast<std::size_t>(k), static_cast<std::size_t>(yaws));
    const double yaw = 2.0 * M_PI * k / yaws;
    Eigen::Isometry3d T = guess;
    T.linear() =
        guess.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d head_base = head_world.in(T);
    const PointCloud pts =
        capped(settings.visible_only ? select(coarse_model, facing(coarse_model, head_base))
                                     : coarse_model,
               240);
    if (pts.empty()) continue;
    base.clear();
    for (const auto& p : pts.points) {
      const Eigen::Vector3f g = ((T.cast<float>() * p) - field.origin()) / static_cast<float>(cell);
      base.push_back(static_cast<int>(std::floor(g.x())));
      base.push_back(static_cast<int>(std::floor(g.y())));
      base.push_back(static_cast<int>(std::floor(g.z())));
    }
    // Each translation's score is the sum over the points of the field at the moved point:
    // point by point, over the rows of the field that the moves along z run through (the same
    // integer sums in another order; outside the field counts 0).
    std::fill(scores.begin(), scores.end(), 0);
    for (std::size_t i = 0; i < base.size(); i += 3) {
      // The moves c whose z = z0 + c·step lies within the field, read from the column decimated
      // by the step at z's phase: z = phase + (k0 + c)·step.
      const int z0 = base[i + 2] - reach * step_cells;
      const int c_begin = z0 >= 0 ? 0 : (-z0 + step_cells - 1) / step_cells;
      const int c_end =
          z0 >= field.dim(2) ? 0 : std::min(side, (field.dim(2) - 1 - z0) / step_cells + 1);
      if (c_begin >= c_end) continue;
      const int phase = ((z0 % step_cells) + step_cells) % step_cells;
      const int k0 = (z0 - phase) / step_cells;
      for (int a = 0; a < side; ++a) {
        const int x = base[i] + (a - reach) * step_cells;
        if (x < 0 || x >= field.dim(0)) continue;
        for (int b = 0; b < side; ++b) {
          const int y = base[i + 1] + (b - reach) * step_cells;
          if (y < 0 || y >= field.dim(1)) continue;
          const std::uint8_t* column = field.decimated(x, y, phase);
          if (!column) continue;
          int* out = &scores[(static_cast<std::size_t>(a) * side + b) * side];
          for (int c = c_begin; c < c_end; ++c) out[c] += column[k0 + c];
        }
      }
    }
    // Local maxima of this yaw's translation grid.
    const double norm = 255.0 * static_cast<double>(pts.size());
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b)
        for (int c = 0; c < side; ++c) {
          const int s = scores[(static_cast<std::size_t>(a) * side + b) * side + c];
          if (s == 0) continue;
          bool peak = true;
          for (int da = -1; da <= 1 && peak; ++da)
            for (int db = -1; db <= 1 && peak; ++db)
              for (int dc = -1; dc <= 1 && peak; ++dc) {
                const int x = a + da, y = b + db, z = c + dc;
                if ((da || db || dc) && x >= 0 && y >= 0 && z >= 0 && x < side && y < side &&
                    z < side && scores[(static_cast<std::size_t>(x) * side + y) * side + z] > s)
                  peak = false;
              }
          if (!peak) continue;
          Candidate candidate;
          candidate.T = T;
          candidate.T.translation() +=
              Eigen::Vector3d(a - reach, b - reach, c - reach) * (step_cells * cell);
          candidate.score = s / norm;
          candidate.search_score = candidate.score;
          candidate.yaw = yaw;
          all.push_back(candidate);
        }
  }
  std::sort(all.begin(), all.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  sharpen(model, scene, head_world, settings, stages, all);
  // Non-maximum suppression in pose space.
  std::vector<Candidate> kept;
  for (const auto& candidate : all) {
    bool distinct = true;
    for (const auto& k : kept)
      if (samePose(candidate.T, k.T, 0.2, 20.0 * M_PI / 180.0)) {
        distinct = false;
        break;
      }
    if (distinct) kept.push_back(candidate);
    if (static_cast<int>(kept.size()) >= std::max(1, settings.hypotheses)) break;
  }
  return kept;
}

}  // namespace hg::registration_detail
