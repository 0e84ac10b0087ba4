#include "core/registration/scan_io.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include "core/common/atomic_file.hpp"
#include "core/common/error.hpp"

namespace hg {
namespace fs = std::filesystem;
namespace {

/// The most rows (points, vertices, faces) one element of a scan file may announce. A headset's
/// spatial mesh holds well under 10^7; a header claiming more is refused before anything is
/// allocated, and so is one claiming more rows than the file's bytes can hold.
constexpr std::size_t kMaxScanElements = 100'000'000;

[[noreturn]] void fail(const fs::path& file, const std::string& element, const std::string& what) {
  throw LoadError(file.string(), 0, element, what);
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string readAll(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "scan", "file not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "scan", "cannot open the file");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::string data(size, '\0');
  if (size > 0 && !in.read(data.data(), static_cast<std::streamsize>(size)))
    fail(file, "scan", "read error");
  if (size == 0) fail(file, "scan", "the file is empty");
  return data;
}

// ---------------------------------------------------------------------------------------------
// Text tokens

/// Splits text into whitespace-separated tokens, line by line.
class TextCursor {
 public:
  explicit TextCursor(std::string_view text, std::size_t pos = 0) : m_text(text), m_pos(pos) {}

  /// The next token on the current line, or empty at the end of the line.
  std::string_view token() {
    while (m_pos < m_text.size() &&
           (m_text[m_pos] == ' ' || m_text[m_pos] == '\t' || m_text[m_pos] == '\r'))
      ++m_pos;
    const std::size_t start = m_pos;
    while (m_pos < m_text.size() && !std::isspace(static_cast<unsigned char>(m_text[m_pos])))
      ++m_pos;
    return m_text.substr(start, m_pos - start);
  }
  /// The next token, crossing line ends; empty only at the end of the text.
  std::string_view anyToken() {
    while (m_pos < m_text.size() && std::isspace(static_cast<unsigned char>(m_text[m_pos]))) {
      if (m_text[m_pos] == '\n') ++m_line;
      ++m_pos;
    }
    return token();
  }
  /// Skips to the start of the next line; false at the end of the text.
  bool nextLine() {
    while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
    if (m_pos >= m_text.size()) return false;
    ++m_pos;
    ++m_line;
    return m_pos < m_text.size();
  }
  bool atEnd() const { return m_pos >= m_text.size(); }
  std::size_t line() const { return m_line; }
  std::size_t pos() const { return m_pos; }

 private:
  std::string_view m_text;
  std::size_t m_pos = 0;
  std::size_t m_line = 1;
};

bool parseFloat(std::string_view token, double& out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  if (ec == std::errc::result_out_of_range) {
    out = token.front() == '-' ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  if (ec == std::errc() && ptr == token.data() + token.size()) return true;
  // from_chars reads "nan" and "inf"; anything else is not a number.
  return false;
}

bool parseInt(std::string_view token, long long& out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

// ---------------------------------------------------------------------------------------------
// Binary values

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

bool parseType(std::string_view name, Type& type) {
  static const std::pair<std::string_view, Type> names[] = {
      {"char", Type::I8},   {"int8", Type::I8},     {"uchar", Type::U8},   {"uint8", Type::U8},
      {"short", Type::I16}, {"int16", Type::I16},   {"ushort", Type::U16}, {"uint16", Type::U16},
      {"int", Type::I32},   {"int32", Type::I32},   {"uint", Type::U32},   {"uint32", Type::U32},
      {"float", Type::F32}, {"float32", Type::F32}, {"double", Type::F64}, {"float64", Type::F64}};
  for (const auto& [n, t] : names)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

int typeSize(Type type) {
  switch (type) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
  }
  return 1;
}

template <typename T>
T loadRaw(const char* p, bool swap) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  if (swap) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(&value, bytes, sizeof(T));
  }
  return value;
}

double loadValue(const char* p, Type type, bool swap) {
  switch (type) {
    case Type::I8:
      return static_cast<std::int8_t>(*p);
    case Type::U8:
      return static_cast<std::uint8_t>(*p);
    case Type::I16:
      return loadRaw<std::int16_t>(p, swap);
    case Type::U16:
      return loadRaw<std::uint16_t>(p, swap);
    case Type::I32:
      return loadRaw<std::int32_t>(p, swap);
    case Type::U32:
      return loadRaw<std::uint32_t>(p, swap);
    case Type::F32:
      return loadRaw<float>(p, swap);
    case Type::F64:
      return loadRaw<double>(p, swap);
  }
  return 0.0;
}

/// Refuses a header count above kMaxScanElements, naming the limit.
void checkCount(const fs::path& file, const std::string& element, const std::string& what,
                std::size_t count) {
  if (count > kMaxScanElements)
    fail(file, element,
         what + " " + std::to_string(count) + " is over the limit of " +
             std::to_string(kMaxScanElements) + " (hg::kMaxScanElements)");
}

/// Refuses counts whose rows cannot fit in the bytes left: `min_row_bytes` is the least a row
/// takes (binary: its scalar bytes; text: a character and a separator per value).
void checkFits(const fs::path& file, const std::string& element, std::size_t count,
               std::size_t min_row_bytes, std::size_t remaining) {
  if (min_row_bytes > 0 && count > remaining / min_row_bytes)
    fail(file, element,
         "truncated: " + std::to_string(count) + " rows need at least " +
             std::to_string(count * min_row_bytes) + " bytes, " + std::to_string(remaining) +
             " remain");
}

// ---------------------------------------------------------------------------------------------
// PLY

struct PlyProperty {
  std::string name;
  Type type = Type::F32;
  bool list = false;
  Type count_type = Type::U8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

void buildFaces(const fs::path& file, std::vector<std::uint32_t>& polygon, std::size_t face,
                std::size_t vertex_count, TriangleMesh& mesh) {
  for (std::uint32_t v : polygon)
    if (v >= vertex_count)
      fail(file, "face " + std::to_string(face),
           "refers to vertex " + std::to_string(v) + " but there are only " +
               std::to_string(vertex_count) + " vertices");
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
}

Scan loadPly(const fs::path& file, const std::string& data) {
  if (data.compare(0, 3, "ply") != 0) fail(file, "header", "not a PLY file (no 'ply' magic)");
  const std::size_t header_end = data.find("end_header");
  if (header_end == std::string::npos) fail(file, "header", "no end_header (truncated header?)");
  std::size_t body = data.find('\n', header_end);
  if (body == std::string::npos) fail(file, "header", "no data after end_header");
  ++body;

  std::string format;
  std::vector<PlyElement> elements;
  TextCursor header(std::string_view(data).substr(0, header_end));
  do {
    const std::string_view key = header.token();
    if (key == "format") {
      format = std::string(header.token());
    } else if (key == "element") {
      PlyElement element;
      element.name = std::string(header.token());
      long long count = -1;
      if (!parseInt(header.token(), count) || count < 0)
        fail(file, "header", "element '" + element.name + "' has no valid count");
      element.count = static_cast<std::size_t>(count);
      checkCount(file, "header", "element '" + element.name + "' count", element.count);
      elements.push_back(element);
    } else if (key == "property") {
      if (elements.empty()) fail(file, "header", "property before any element");
      PlyProperty property;
      std::string_view type = header.token();
      if (type == "list") {
        property.list = true;
        if (!parseType(header.token(), property.count_type) ||
            !parseType(header.token(), property.type))
          fail(file, "header", "bad list property type in element '" + elements.back().name + "'");
      } else if (!parseType(type, property.type)) {
        fail(file, "header", "unknown property type '" + std::string(type) + "'");
      }
      property.name = std::string(header.token());
      elements.back().properties.push_back(property);
    }
  } while (header.nextLine());

  const bool ascii = format == "ascii";
  const bool swap = format == (std::endian::native == std::endian::little ? "binary_big_endian"
                                                                          : "binary_little_endian");
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    fail(file, "header", "unknown format '" + format + "'");

  // Every row takes some bytes: refuse counts the file cannot hold before allocating for them.
  std::size_t remaining = data.size() - body;
  for (const PlyElement& element : elements) {
    std::size_t min_row = 0;
    for (const PlyProperty& property : element.properties)
      min_row += ascii ? 2
                       : static_cast<std::size_t>(
                             typeSize(property.list ? property.count_type : property.type));
    const std::string where = "element '" + element.name + "'";
    checkFits(file, where, element.count, min_row, remaining);
    remaining -= element.count * min_row;
  }

  Scan scan;
  scan.file = file;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;
  TriangleMesh mesh;
  std::size_t vertex_count = 0;
  std::vector<std::uint32_t> polygon;
  std::vector<double> row;
  std::size_t pos = body;
  TextCursor text(data, body);

  for (const PlyElement& element : elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iface = -1;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const std::string& n = element.properties[k].name;
      const int kk = static_cast<int>(k);
      if (n == "x") ix = kk;
      if (n == "y") iy = kk;
      if (n == "z") iz = kk;
      if (n == "nx") inx = kk;
      if (n == "ny") iny = kk;
      if (n == "nz") inz = kk;
      if ((n == "vertex_indices" || n == "vertex_index") && element.properties[k].list) iface = kk;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0))
      fail(file, "header", "element 'vertex' lacks x, y or z");
    const bool has_normals = is_vertex && inx >= 0 && iny >= 0 && inz >= 0;
    if (is_vertex) {
      vertex_count = element.count;
      vertices.resize(element.count);
      if (has_normals) normals.resize(element.count);
    }
    // Fast path: binary vertices made only of scalars (the common x y z [nx ny nz] float layout).
    bool scalars_only = true;
    std::size_t stride = 0;
    std::vector<std::size_t> offset(element.properties.size());
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      offset[k] = stride;
      if (element.properties[k].list) scalars_only = false;
      stride += static_cast<std::size_t>(typeSize(element.properties[k].type));
    }
    row.assign(element.properties.size(), 0.0);
    const std::string where = "element '" + element.name + "'";
    if (!ascii && scalars_only) {
      // checkFits() above: the rows are all there.
      if (is_vertex) {
        const auto& P = element.properties;
        for (std::size_t i = 0; i < element.count; ++i, pos += stride) {
          const char* r = data.data() + pos;
          vertices[i] = {static_cast<float>(loadValue(r + offset[ix], P[ix].type, swap)),
                         static_cast<float>(loadValue(r + offset[iy], P[iy].type, swap)),
                         static_cast<float>(loadValue(r + offset[iz], P[iz].type, swap))};
          if (has_normals)
            normals[i] = {static_cast<float>(loadValue(r + offset[inx], P[inx].type, swap)),
                          static_cast<float>(loadValue(r + offset[iny], P[iny].type, swap)),
                          static_cast<float>(loadValue(r + offset[inz], P[inz].type, swap))};
        }
      } else {
        pos += element.count * stride;
      }
      continue;
    }
    if (is_face) mesh.triangles.reserve(element.count * 2);
    for (std::size_t i = 0; i < element.count; ++i) {
      polygon.clear();
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& property = element.properties[k];
        const bool wanted_list = is_face && static_cast<int>(k) == iface;
        std::size_t items = 1;
        if (property.list) {
          double count = 0.0;
          if (ascii) {
            const std::string_view token = text.anyToken();
            if (token.empty())
              fail(
                  file, where,
                  "truncated at row " + std::to_string(i) + " of " + std::to_string(element.count));
            if (!parseFloat(token, count))
              fail(file, where, "bad list count '" + std::string(token) + "'");
          } else {
            const int size = typeSize(property.count_type);
            if (pos + static_cast<std::size_t>(size) > data.size())
              fail(
                  file, where,
                  "truncated at row " + std::to_string(i) + " of " + std::to_string(element.count));
            count = loadValue(data.data() + pos, property.count_type, swap);
            pos += static_cast<std::size_t>(size);
          }
          if (!(count >= 0 && count <= 1e6))  // NaN too
            fail(file, where, "bad list length " + std::to_string(count));
          items = static_cast<std::size_t>(count);
        }
        for (std::size_t j = 0; j < items; ++j) {
          double value = 0.0;
          if (ascii) {
            const std::string_view token = text.anyToken();
            if (token.empty())
              fail(
                  file, where,
                  "truncated at row " + std::to_string(i) + " of " + std::to_string(element.count));
            if (!parseFloat(token, value))
              fail(file, where,
                   "row " + std::to_string(i) + ": '" + std::string(token) + "' is not a number");
          } else {
            const int size = typeSize(property.type);
            if (pos + static_cast<std::size_t>(size) > data.size())
              fail(
                  file, where,
                  "truncated at row " + std::to_string(i) + " of " + std::to_string(element.count));
            value = loadValue(data.data() + pos, property.type, swap);
            pos += static_cast<std::size_t>(size);
          }
          if (wanted_list) {
            if (!(value >= 0 && value <= 4294967295.0))  // NaN too
              fail(file, "face " + std::to_string(i), "bad vertex index " + std::to_string(value));
            polygon.push_back(static_cast<std::uint32_t>(value));
          } else if (!property.list) {
            row[k] = value;
          }
        }
      }
      if (is_vertex) {
        vertices[i] = Eigen::Vector3d(row[ix], row[iy], row[iz]).cast<float>();
        if (has_normals) normals[i] = Eigen::Vector3d(row[inx], row[iny], row[inz]).cast<float>();
      } else if (is_face) {
        buildFaces(file, polygon, i, vertex_count, mesh);
      }
    }
  }
  if (vertices.empty()) fail(file, "vertex", "the file holds no points");
  if (!mesh.triangles.empty()) {
    mesh.vertices = std::move(vertices);
    scan.mesh = std::move(mesh);
  } else {
    scan.cloud.points = std::move(vertices);
    scan.cloud.normals = std::move(normals);
  }
  return scan;
}

// ---------------------------------------------------------------------------------------------
// STL

Scan loadStl(const fs::path& file, const std::string& data) {
  Scan scan;
  scan.file = file;
  TriangleMesh& mesh = scan.mesh;
  std::size_t first = data.find_first_not_of(" \t\r\n");
  const bool solid = first != std::string::npos && data.compare(first, 5, "solid") == 0;
  std::uint32_t count = 0;
  if (data.size() >= 84) std::memcpy(&count, data.data() + 80, 4);
  const bool binary_size = data.size() >= 84 && data.size() == 84 + 50ull * count;
  if (!solid || binary_size) {
    if (data.size() < 84) fail(file, "header", "truncated: a binary STL needs at least 84 bytes");
    if (data.size() < 84 + 50ull * count)
      fail(file, "facet",
           "truncated: the header announces " + std::to_string(count) + " triangles (" +
               std::to_string(84 + 50ull * count) + " bytes) but the file has " +
               std::to_string(data.size()) + " bytes");
    mesh.vertices.resize(3ull * count);
    mesh.triangles.resize(count);
    const char* p = data.data() + 84;
    for (std::uint32_t i = 0; i < count; ++i, p += 50) {
      float v[9];
      std::memcpy(v, p + 12, sizeof v);
      for (int k = 0; k < 3; ++k)
        mesh.vertices[3ull * i + k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
      mesh.triangles[i] = {3 * i, 3 * i + 1, 3 * i + 2};
    }
    if (count == 0) fail(file, "facet", "the file holds no triangles");
    return scan;
  }
  TextCursor text(data);
  bool ended = false;
  std::size_t in_facet = 0;
  for (std::string_view token = text.anyToken(); !token.empty(); token = text.anyToken()) {
    if (token == "vertex") {
      double x, y, z;
      if (!parseFloat(text.anyToken(), x) || !parseFloat(text.anyToken(), y) ||
          !parseFloat(text.anyToken(), z))
        fail(file, "vertex", "line " + std::to_string(text.line()) + ": bad coordinates");
      mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(z));
      ++in_facet;
    } else if (token == "endfacet") {
      if (in_facet != 3)
        fail(file, "facet",
             "line " + std::to_string(text.line()) + ": a facet needs 3 vertices, has " +
                 std::to_string(in_facet));
      const auto v = static_cast<std::uint32_t>(mesh.vertices.size());
      mesh.triangles.emplace_back(v - 3, v - 2, v - 1);
      in_facet = 0;
    } else if (token == "endsolid") {
      ended = true;
      break;
    }
  }
  if (!ended) fail(file, "solid", "truncated: no 'endsolid' (the file ends inside the mesh)");
  if (mesh.triangles.empty()) fail(file, "facet", "the file holds no triangles");
  return scan;
}

// ---------------------------------------------------------------------------------------------
// OBJ

Scan loadObj(const fs::path& file, const std::string& data) {
  Scan scan;
  scan.file = file;
  std::vector<Eigen::Vector3f> vertices;
  TriangleMesh mesh;
  std::vector<std::uint32_t> polygon;
  TextCursor text(data);
  std::size_t face = 0;
  do {
    const std::string_view key = text.token();
    if (key == "v") {
      double c[3];
      for (double& value : c)
        if (!parseFloat(text.token(), value))
          fail(file, "v", "line " + std::to_string(text.line()) + ": bad vertex coordinates");
      vertices.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]),
                            static_cast<float>(c[2]));
    } else if (key == "f") {
      polygon.clear();
      for (std::string_view token = text.token(); !token.empty(); token = text.token()) {
        long long index = 0;
        if (!parseInt(token.substr(0, token.find('/')), index) || index == 0)
          fail(file, "f",
               "line " + std::to_string(text.line()) + ": bad index '" + std::string(token) + "'");
        const long long n = static_cast<long long>(vertices.size());
        const long long resolved = index > 0 ? index - 1 : n + index;
        if (resolved < 0 || resolved >= n)
          fail(file, "f",
               "line " + std::to_string(text.line()) + ": vertex " + std::to_string(index) +
                   " does not exist (" + std::to_string(n) + " so far)");
        polygon.push_back(static_cast<std::uint32_t>(resolved));
      }
      if (polygon.size() < 3)
        fail(file, "f", "line " + std::to_string(text.line()) + ": a face needs 3 vertices");
      buildFaces(file, polygon, face++, vertices.size(), mesh);
    }
  } while (text.nextLine());
  if (vertices.empty()) fail(file, "v", "the file holds no vertices");
  if (!mesh.triangles.empty()) {
    mesh.vertices = std::move(vertices);
    scan.mesh = std::move(mesh);
  } else {
    scan.cloud.points = std::move(vertices);
  }
  return scan;
}

// ---------------------------------------------------------------------------------------------
// PCD

/// LZF decompression (liblzf's format, as PCL's binary_compressed uses). False on corrupt input.
bool lzfDecompress(const unsigned char* in, std::size_t in_size, unsigned char* out,
                   std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (ip + len > in_size || op + len > out_size) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    } else {  // back reference
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return false;
        len += in[ip++];
      }
      if (ip >= in_size) return false;
      const std::size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
      len += 2;
      if (back > op || op + len > out_size) return false;
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
    }
  }
  return op == out_size;
}

Scan loadPcd(const fs::path& file, const std::string& data) {
  struct Field {
    std::string name;
    int size = 4;
    char type = 'F';
    int count = 1;
  };
  std::vector<Field> fields;
  std::size_t points = 0, width = 0, height = 1;
  bool have_points = false;
  std::string encoding;
  TextCursor text(data);
  std::size_t body = std::string::npos;
  do {
    const std::string_view key = text.token();
    if (key.empty() || key.front() == '#') continue;
    if (key == "FIELDS") {
      for (auto t = text.token(); !t.empty(); t = text.token()) fields.push_back({std::string(t)});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      for (auto& f : fields) {
        const std::string_view t = text.token();
        long long value = 0;
        if (t.empty()) fail(file, "header", std::string(key) + " has fewer entries than FIELDS");
        if (key == "TYPE") {
          f.type = t.front();
        } else if (!parseInt(t, value) || value <= 0 || value > 1024) {
          fail(file, "header", "bad " + std::string(key) + " '" + std::string(t) + "'");
        } else {
          (key == "SIZE" ? f.size : f.count) = static_cast<int>(value);
        }
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      long long value = 0;
      if (!parseInt(text.token(), value) || value < 0)
        fail(file, "header", "bad " + std::string(key));
      checkCount(file, "header", std::string(key), static_cast<std::size_t>(value));
      if (key == "WIDTH") width = static_cast<std::size_t>(value);
      if (key == "HEIGHT") height = static_cast<std::size_t>(value);
      if (key == "POINTS") {
        points = static_cast<std::size_t>(value);
        have_points = true;
      }
    } else if (key == "DATA") {
      encoding = std::string(text.token());
      text.nextLine();
      body = text.pos();
      break;
    }
  } while (text.nextLine());
  if (fields.empty() || body == std::string::npos)
    fail(file, "header", "not a PCD file (no FIELDS or DATA line)");
  if (!have_points) {
    points = width * height;  // both ≤ kMaxScanElements: no overflow
    checkCount(file, "header", "WIDTH × HEIGHT", points);
  }
  int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1;
  std::size_t stride = 0;
  std::vector<std::size_t> offset;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const int kk = static_cast<int>(k);
    const std::string& n = fields[k].name;
    if (n == "x") ix = kk;
    if (n == "y") iy = kk;
    if (n == "z") iz = kk;
    if (n == "normal_x") inx = kk;
    if (n == "normal_y") iny = kk;
    if (n == "normal_z") inz = kk;
    offset.push_back(stride);
    stride += static_cast<std::size_t>(fields[k].size) * static_cast<std::size_t>(fields[k].count);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(file, "FIELDS", "no x, y and z fields");
  auto typeOf = [&](int k) {
    const Field& f = fields[k];
    if (f.type == 'F') return f.size == 8 ? Type::F64 : Type::F32;
    if (f.type == 'U') return f.size == 1 ? Type::U8 : f.size == 2 ? Type::U16 : Type::U32;
    return f.size == 1 ? Type::I8 : f.size == 2 ? Type::I16 : Type::I32;
  };
  for (int k : {ix, iy, iz})
    if (fields[k].type == 'F' && fields[k].size != 4 && fields[k].size != 8)
      fail(file, "SIZE", "field '" + fields[k].name + "' has an unsupported size");
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  std::vector<double> raw(fields.size());
  Scan scan;
  scan.file = file;
  PointCloud& cloud = scan.cloud;
  const std::size_t remaining = data.size() - body;
  if (encoding == "ascii") {
    std::size_t values = 0;
    for (const Field& f : fields) values += static_cast<std::size_t>(f.count);
    checkFits(file, "DATA", points, 2 * values, remaining);
  } else if (encoding == "binary") {
    checkFits(file, "DATA", points, stride, remaining);
  }
  if (encoding != "binary_compressed") cloud.points.reserve(points);
  auto keep = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    if (!p.allFinite()) return;  // PCL's marker for "no measurement"
    cloud.points.push_back(p);
    if (normals) cloud.normals.push_back(n);
  };
  if (encoding == "ascii") {
    TextCursor rows(data, body);
    for (std::size_t i = 0; i < points; ++i) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        for (int c = 0; c < fields[k].count; ++c) {
          const std::string_view token = rows.anyToken();
          if (token.empty())
            fail(file, "DATA",
                 "truncated at point " + std::to_string(i) + " of " + std::to_string(points));
          double value = 0.0;
          if (!parseFloat(token, value))
            fail(file, "DATA",
                 "point " + std::to_string(i) + ": '" + std::string(token) + "' is not a number");
          if (c == 0) raw[k] = value;
        }
      }
      keep(Eigen::Vector3d(raw[ix], raw[iy], raw[iz]).cast<float>(),
           normals ? Eigen::Vector3d(raw[inx], raw[iny], raw[inz]).cast<float>()
                   : Eigen::Vector3f());
    }
  } else if (encoding == "binary") {
    for (std::size_t i = 0; i < points; ++i) {
      const char* r = data.data() + body + i * stride;
      auto at = [&](int k) {
        return static_cast<float>(loadValue(r + offset[k], typeOf(k), false));
      };
      keep({at(ix), at(iy), at(iz)},
           normals ? Eigen::Vector3f(at(inx), at(iny), at(inz)) : Eigen::Vector3f());
    }
  } else if (encoding == "binary_compressed") {
    if (data.size() < body + 8) fail(file, "DATA", "truncated compressed block header");
    std::uint32_t packed = 0, unpacked = 0;
    std::memcpy(&packed, data.data() + body, 4);
    std::memcpy(&unpacked, data.data() + body + 4, 4);
    if (data.size() < body + 8 + packed)
      fail(file, "DATA",
           "truncated: the compressed block needs " + std::to_string(packed) + " bytes");
    // An LZF back reference of 2 bytes yields at most 264: a larger claim is corrupt.
    if (unpacked / 132 > packed)
      fail(file, "DATA",
           "the compressed block claims " + std::to_string(unpacked) + " bytes from " +
               std::to_string(packed) + ", more than LZF can expand to (132:1)");
    if (unpacked != points * stride)
      fail(file, "DATA",
           "the compressed block holds " + std::to_string(unpacked) + " bytes, expected " +
               std::to_string(points * stride));
    std::vector<unsigned char> soa(unpacked);
    if (!lzfDecompress(reinterpret_cast<const unsigned char*>(data.data() + body + 8), packed,
                       soa.data(), soa.size()))
      fail(file, "DATA", "corrupt compressed data");
    // Structure of arrays: each field's values for every point, one field after another.
    auto at = [&](int k, std::size_t i) {
      const std::size_t field_size = static_cast<std::size_t>(fields[k].size) * fields[k].count;
      return static_cast<float>(
          loadValue(reinterpret_cast<const char*>(soa.data()) + offset[k] * points + i * field_size,
                    typeOf(k), false));
    };
    for (std::size_t i = 0; i < points; ++i)
      keep({at(ix, i), at(iy, i), at(iz, i)},
           normals ? Eigen::Vector3f(at(inx, i), at(iny, i), at(inz, i)) : Eigen::Vector3f());
  } else {
    fail(file, "DATA", "unknown encoding '" + encoding + "'");
  }
  if (cloud.empty()) fail(file, "DATA", "the file holds no valid points");
  return scan;
}

// ---------------------------------------------------------------------------------------------
// Writers

/// Scans are written whole in memory, then saved atomically (core/common/atomic_file).
void save(const fs::path& file, const std::ostringstream& out) {
  writeFileAtomically(file, out.str());
}

}  // namespace

Scan loadScan(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext != ".ply" && ext != ".stl" && ext != ".obj" && ext != ".pcd")
    fail(file, "scan", "unsupported scan format '" + ext + "' (use .ply, .obj, .stl or .pcd)");
  const std::string data = readAll(file);
  if (ext == ".ply") return loadPly(file, data);
  if (ext == ".stl") return loadStl(file, data);
  if (ext == ".obj") return loadObj(file, data);
  return loadPcd(file, data);
}

void saveCloud(const fs::path& file, const PointCloud& cloud, const ScanSaveSettings& settings) {
  const std::string ext = lower(file.extension().string());
  const bool normals = cloud.hasNormals();
  if (ext == ".ply") {
    std::ostringstream out;
    out << "ply\nformat " << (settings.binary ? "binary_little_endian" : "ascii")
        << " 1.0\ncomment HandGuide scan\nelement vertex " << cloud.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (normals) out << "property float nx\nproperty float ny\nproperty float nz\n";
    out << "end_header\n";
    out.precision(9);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      float v[6] = {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z(), 0, 0, 0};
      if (normals) std::memcpy(v + 3, cloud.normals[i].data(), 3 * sizeof(float));
      const int n = normals ? 6 : 3;
      if (settings.binary) {
        static_assert(std::endian::native == std::endian::little);
        out.write(reinterpret_cast<const char*>(v), n * static_cast<int>(sizeof(float)));
      } else {
        for (int k = 0; k < n; ++k) out << (k ? " " : "") << v[k];
        out << '\n';
      }
    }
    save(file, out);
  } else if (ext == ".pcd") {
    std::ostringstream out;
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z"
        << (normals ? " normal_x normal_y normal_z" : "") << "\nSIZE 4 4 4"
        << (normals ? " 4 4 4" : "") << "\nTYPE F F F" << (normals ? " F F F" : "")
        << "\nCOUNT 1 1 1" << (normals ? " 1 1 1" : "") << "\nWIDTH " << cloud.size()
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size() << "\nDATA "
        << (settings.binary ? "binary" : "ascii") << '\n';
    out.precision(9);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      float v[6] = {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z(), 0, 0, 0};
      if (normals) std::memcpy(v + 3, cloud.normals[i].data(), 3 * sizeof(float));
      const int n = normals ? 6 : 3;
      if (settings.binary) {
        out.write(reinterpret_cast<const char*>(v), n * static_cast<int>(sizeof(float)));
      } else {
        for (int k = 0; k < n; ++k) out << (k ? " " : "") << v[k];
        out << '\n';
      }
    }
    save(file, out);
  } else {
    fail(file, "scan", "clouds are written as .ply or .pcd, not '" + ext + "'");
  }
}

void saveMesh(const fs::path& file, const TriangleMesh& mesh, const ScanSaveSettings& settings) {
  const std::string ext = lower(file.extension().string());
  std::ostringstream out;
  out.precision(9);
  if (ext == ".ply") {
    out << "ply\nformat " << (settings.binary ? "binary_little_endian" : "ascii")
        << " 1.0\ncomment HandGuide spatial mesh\nelement vertex " << mesh.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
        << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : mesh.vertices) {
      if (settings.binary)
        out.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(float));
      else
        out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    for (const auto& t : mesh.triangles) {
      if (settings.binary) {
        const char three = 3;
        out.write(&three, 1);
        out.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(std::uint32_t));
      } else {
        out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
      }
    }
  } else if (ext == ".obj") {
    out << "# HandGuide spatial mesh\n";
    for (const auto& v : mesh.vertices)
      out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : mesh.triangles)
      out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  } else if (ext == ".stl") {
    if (settings.binary) {
      char header[80] = "HandGuide spatial mesh (binary STL)";
      out.write(header, 80);
      const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
      out.write(reinterpret_cast<const char*>(&count), 4);
      for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f& a = mesh.vertices[t[0]];
        const Eigen::Vector3f& b = mesh.vertices[t[1]];
        const Eigen::Vector3f& c = mesh.vertices[t[2]];
        const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
        float v[12] = {n.x(), n.y(), n.z(), a.x(), a.y(), a.z(),
                       b.x(), b.y(), b.z(), c.x(), c.y(), c.z()};
        out.write(reinterpret_cast<const char*>(v), sizeof v);
        const char attribute[2] = {0, 0};
        out.write(attribute, 2);
      }
    } else {
      out << "solid handguide\n";
      for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f& a = mesh.vertices[t[0]];
        const Eigen::Vector3f& b = mesh.vertices[t[1]];
        const Eigen::Vector3f& c = mesh.vertices[t[2]];
        const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
        out << "facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n outer loop\n";
        for (const auto* v : {&a, &b, &c})
          out << "  vertex " << v->x() << ' ' << v->y() << ' ' << v->z() << '\n';
        out << " endloop\nendfacet\n";
      }
      out << "endsolid handguide\n";
    }
  } else {
    fail(file, "scan", "meshes are written as .ply, .obj or .stl, not '" + ext + "'");
  }
  save(file, out);
}

}  // namespace hg
