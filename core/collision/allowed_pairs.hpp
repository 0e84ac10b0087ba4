#pragma once
/// The self-collision matrix, as MoveIt's setup assistant builds it: of all link pairs, check
/// only those that are not adjacent (joined by one joint) and that touch in some but not all of
/// a set of random configurations. Computed once per model and cached on disk, keyed by the
/// model file's and the meshes' contents.

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hg {

/// What one sampling run found.
struct AllowedPairs {
  std::vector<std::pair<int, int>> checked;  ///< object indices, a < b
  std::string source;                        ///< "computed" or "cache"
};

/// The inputs of the matrix: which pairs are adjacent, and a collision test at a random
/// configuration (`touching(sample, a, b)`; samples are numbered from 0, same seed every run).
struct PairSampling {
  int objects = 0;
  std::vector<std::pair<int, int>> adjacent;
  int samples = 5000;
  std::function<void(int sample)> pose;  ///< poses the objects at random configuration `sample`
  std::function<bool(int a, int b)> touching;
};

/// Samples the pairs (see above).
std::vector<std::pair<int, int>> sampleAllowedPairs(const PairSampling& sampling);

/// The cache key: a hash of the files' contents and of `extra` (e.g. the sample count).
std::string pairCacheKey(const std::vector<std::filesystem::path>& files, const std::string& extra);

/// sampleAllowedPairs(), or its cached result under `cache_dir`/self_pairs_<key>.txt when that
/// file exists and names `objects` objects. A cache that cannot be written is not an error.
AllowedPairs cachedAllowedPairs(const PairSampling& sampling,
                                const std::filesystem::path& cache_dir, const std::string& key);

/// $XDG_CACHE_HOME/handguide, else $HOME/.cache/handguide, else the temporary directory.
std::filesystem::path defaultCacheDir();

}  // namespace hg
