#include "core/collision/allowed_pairs.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/common/atomic_file.hpp"

namespace hg {
namespace {

/// FNV-1a, 64 bit.
void hashBytes(std::uint64_t& h, const char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
}

bool readCache(const std::filesystem::path& file, int objects,
               std::vector<std::pair<int, int>>& pairs) {
  std::ifstream in(file);
  if (!in) return false;
  std::string word;
  int count = -1;
  if (!(in >> word >> count) || word != "objects" || count != objects) return false;
  pairs.clear();
  int a = 0, b = 0;
  while (in >> a >> b) {
    if (a < 0 || b < 0 || a >= objects || b >= objects || a >= b) return false;
    pairs.emplace_back(a, b);
  }
  return in.eof();
}

}  // namespace

std::vector<std::pair<int, int>> sampleAllowedPairs(const PairSampling& sampling) {
  const int n = sampling.objects;
  std::vector<int> touches(static_cast<std::size_t>(n * n), 0);
  auto adjacent = [&sampling](int a, int b) {
    return std::any_of(sampling.adjacent.begin(), sampling.adjacent.end(), [&](const auto& p) {
      return (p.first == a && p.second == b) || (p.first == b && p.second == a);
    });
  };
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (!adjacent(a, b)) candidates.emplace_back(a, b);
  for (int s = 0; s < sampling.samples; ++s) {
    sampling.pose(s);
    for (const auto& [a, b] : candidates)
      if (sampling.touching(a, b)) ++touches[static_cast<std::size_t>(a * n + b)];
  }
  std::vector<std::pair<int, int>> checked;
  for (const auto& [a, b] : candidates) {
    const int t = touches[static_cast<std::size_t>(a * n + b)];
    if (t > 0 && t < sampling.samples) checked.emplace_back(a, b);  // never: skip; always: skip
  }
  return checked;
}

std::string pairCacheKey(const std::vector<std::filesystem::path>& files,
                         const std::string& extra) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    hashBytes(h, bytes.data(), bytes.size());
    hashBytes(h, "\0", 1);
  }
  hashBytes(h, extra.data(), extra.size());
  std::ostringstream out;
  out << std::hex << h;
  return out.str();
}

AllowedPairs cachedAllowedPairs(const PairSampling& sampling,
                                const std::filesystem::path& cache_dir, const std::string& key) {
  const std::filesystem::path file = cache_dir / ("self_pairs_" + key + ".txt");
  AllowedPairs result;
  if (readCache(file, sampling.objects, result.checked)) {
    result.source = "cache";
    return result;
  }
  result.checked = sampleAllowedPairs(sampling);
  result.source = "computed";
  std::ostringstream text;
  text << "objects " << sampling.objects << "\n";
  for (const auto& [a, b] : result.checked) text << a << ' ' << b << "\n";
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  try {
    writeFileAtomically(file, text.str());
  } catch (const std::exception&) {
    // an unwritable cache only costs the next start the sampling again
  }
  return result;
}

std::filesystem::path defaultCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::filesystem::path(xdg) / "handguide";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::filesystem::path(home) / ".cache" / "handguide";
  return std::filesystem::temp_directory_path() / "handguide";
}

}  // namespace hg
