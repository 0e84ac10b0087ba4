#include "widgets/viewport/scene_renderer.hpp"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>
#include <random>

#include "widgets/viewport/mesh_lod.hpp"
#include "widgets/viewport/shading.hpp"

namespace hg {
namespace {

constexpr unsigned kProgramPointSize = 0x8642;  // GL_PROGRAM_POINT_SIZE (desktop GL only)
constexpr unsigned kMultisample = 0x809D;       // GL_MULTISAMPLE (desktop GL only)
/// Points drawn per frame on a software rasteriser: llvmpipe spends 0.4–0.8 µs on each (its
/// setup and one 4 × 4 fragment block, whatever the point size), so the 30,000-point demo scan
/// alone took 23 ms of a 1920 × 1080 frame (hg_bench_viewport); 12,000 keep it near 9 ms.
constexpr int kSoftwarePointBudget = 12000;
constexpr std::size_t kSoftwareTriangleBudget = 150000;

const char* kMeshVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform vec4 u_tint;
out vec3 v_normal;
out vec3 v_position;
out vec4 v_color;
void main() {
  v_normal = u_normal_matrix * a_normal;
  v_position = (u_model_view * vec4(a_position, 1.0)).xyz;
  v_color = a_color * u_tint;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";

const char* kMeshFragment = R"(
in vec3 v_normal;
in vec3 v_position;
in vec4 v_color;
uniform float u_lit;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 view_dir = normalize(-v_position);
  vec3 key = normalize(vec3(0.35, 0.6, 0.7));   // camera-fixed key light, up and to the left
  vec3 fill = normalize(vec3(-0.5, -0.2, 0.6));
  float diffuse = max(dot(n, key), 0.0) * 0.7 + max(dot(n, fill), 0.0) * 0.25;
  float specular = pow(max(dot(reflect(-key, n), view_dir), 0.0), 40.0) * 0.25;
  vec3 shaded = v_color.rgb * (0.3 + diffuse) + vec3(specular);
  frag_color = vec4(mix(v_color.rgb, shaded, u_lit), v_color.a);
})";

// The same lighting per vertex (Gouraud) for software rasterisers, which pay per fragment: the
// robot covers a tenth of a 1920 × 1080 view, ~20 times the corners of its 28,500 triangles.
// The normal faces the eye as gl_FrontFacing turns it per fragment above.
const char* kVertexLitVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;
uniform vec4 u_tint;
uniform float u_lit;
out vec4 v_color;
void main() {
  vec4 color = a_color * u_tint;
  vec3 n = normalize(u_normal_matrix * a_normal);
  vec3 view_dir = normalize(-(u_model_view * vec4(a_position, 1.0)).xyz);
  if (dot(n, view_dir) < 0.0) n = -n;
  vec3 key = normalize(vec3(0.35, 0.6, 0.7));
  vec3 fill = normalize(vec3(-0.5, -0.2, 0.6));
  float diffuse = max(dot(n, key), 0.0) * 0.7 + max(dot(n, fill), 0.0) * 0.25;
  float specular = pow(max(dot(reflect(-key, n), view_dir), 0.0), 40.0) * 0.25;
  vec3 shaded = color.rgb * (0.3 + diffuse) + vec3(specular);
  v_color = vec4(mix(color.rgb, shaded, u_lit), color.a);
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";

const char* kVertexLitFragment = R"(
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; })";

const char* kLineVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform float u_point_size;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_PointSize = u_point_size;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";

const char* kLineFragment = R"(
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; })";

Eigen::Matrix4f toFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

/// `mesh` clustered to at most `max_triangles` (empty when that leaves it as it is).
TriangleMesh coarsened(const TriangleMesh& mesh, std::size_t max_triangles) {
  ScanData scan;
  scan.points = mesh.vertices;
  scan.triangles = mesh.triangles;
  const ScanData lod = clusterVertices(scan, max_triangles);
  TriangleMesh out;
  if (lod.triangles.empty() || lod.triangles.size() >= mesh.triangles.size()) return out;
  out.vertices = lod.points;
  out.triangles = lod.triangles;
  return out;
}

std::uint32_t packColor(const Eigen::Vector4f& c) {
  auto byte = [](float v) {
    return static_cast<std::uint32_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  return byte(c[0]) | byte(c[1]) << 8 | byte(c[2]) << 16 | byte(c[3]) << 24;  // little endian
}

}  // namespace

bool SceneRenderer::isSoftwareRasteriser(const std::string& gl_renderer) {
  return gl_renderer.find("llvmpipe") != std::string::npos ||
         gl_renderer.find("softpipe") != std::string::npos ||
         gl_renderer.find("SwiftShader") != std::string::npos;
}

bool SceneRenderer::defaultContextIsSoftware() {
  static const bool software = [] {
    QOpenGLContext context;
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!context.create() || !surface.isValid() || !context.makeCurrent(&surface)) return false;
    const auto* renderer =
        reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
    const bool result = isSoftwareRasteriser(renderer ? renderer : "");
    context.doneCurrent();
    return result;
  }();
  return software;
}

SceneRenderer::SceneRenderer() = default;
SceneRenderer::~SceneRenderer() = default;

unsigned SceneRenderer::buildProgram(const char* vertex, const char* fragment, std::string& error) {
  const std::string header =
      m_gles ? "#version 300 es\nprecision highp float;\n" : "#version 330 core\n";
  auto compile = [&](GLenum type, const char* body) -> GLuint {
    const GLuint shader = glCreateShader(type);
    const std::string source = header + body;
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      glGetShaderInfoLog(shader, sizeof log, nullptr, log);
      error = std::string("shader compilation failed: ") + log;
      glDeleteShader(shader);
      return 0;
    }
    return shader;
  };
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  const GLuint fs = vs ? compile(GL_FRAGMENT_SHADER, fragment) : 0;
  if (!vs || !fs) return 0;
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    error = std::string("shader link failed: ") + log;
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

bool SceneRenderer::initialize(std::string& error) {
  QOpenGLContext* context = QOpenGLContext::currentContext();
  if (!context) {
    error = "no OpenGL context";
    return false;
  }
  initializeOpenGLFunctions();
  m_functions_ready = true;
  m_gles = context->isOpenGLES();
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  m_description = std::string(version ? version : "?") + " (" + (renderer ? renderer : "?") + ")";
  m_software = isSoftwareRasteriser(renderer ? renderer : "");
  m_mesh_program = m_software ? buildProgram(kVertexLitVertex, kVertexLitFragment, error)
                              : buildProgram(kMeshVertex, kMeshFragment, error);
  m_line_program = m_mesh_program ? buildProgram(kLineVertex, kLineFragment, error) : 0;
  if (!m_line_program) {
    destroy();
    return false;
  }
  m_u_mvp = glGetUniformLocation(m_mesh_program, "u_mvp");
  m_u_model_view = glGetUniformLocation(m_mesh_program, "u_model_view");
  m_u_normal = glGetUniformLocation(m_mesh_program, "u_normal_matrix");
  m_u_tint = glGetUniformLocation(m_mesh_program, "u_tint");
  m_u_lit = glGetUniformLocation(m_mesh_program, "u_lit");
  m_u_line_mvp = glGetUniformLocation(m_line_program, "u_mvp");
  m_u_point_size = glGetUniformLocation(m_line_program, "u_point_size");
  for (int i = 0; i < static_cast<int>(m_primitives.size()); ++i)
    m_primitives[i] = uploadShaded(makeUnitPrimitive(static_cast<Primitive>(i)));
  glGenVertexArrays(1, &m_line_vao);
  glGenBuffers(1, &m_line_vbo);
  glBindVertexArray(m_line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m_line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                        reinterpret_cast<void*>(offsetof(LineVertex, color)));
  glBindVertexArray(0);
  return true;
}

void SceneRenderer::destroy() {
  if (!m_functions_ready || !QOpenGLContext::currentContext()) return;
  clearRobot();
  freeMesh(m_scan);
  for (auto& mesh : m_primitives) freeMesh(mesh);
  if (m_line_vbo) glDeleteBuffers(1, &m_line_vbo);
  if (m_line_vao) glDeleteVertexArrays(1, &m_line_vao);
  m_line_vbo = m_line_vao = 0;
  if (m_mesh_program) glDeleteProgram(m_mesh_program);
  if (m_line_program) glDeleteProgram(m_line_program);
  m_mesh_program = m_line_program = 0;
}

SceneRenderer::GpuMesh SceneRenderer::uploadShaded(const TriangleMesh& mesh) {
  GpuMesh gpu;
  const std::vector<float> vertices = shadedVertices(mesh);
  gpu.count = static_cast<int>(vertices.size() / 6);
  glGenVertexArrays(1, &gpu.vao);
  glGenBuffers(1, &gpu.vbo);
  glBindVertexArray(gpu.vao);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  return gpu;
}

void SceneRenderer::freeMesh(GpuMesh& mesh) {
  if (mesh.ibo) glDeleteBuffers(1, &mesh.ibo);
  if (mesh.vbo) glDeleteBuffers(1, &mesh.vbo);
  if (mesh.vao) glDeleteVertexArrays(1, &mesh.vao);
  mesh = GpuMesh{};
}

void SceneRenderer::setRobot(const RobotModel& model, const KinematicModel& kinematics) {
  clearRobot();
  for (const Link& link : model.links) {
    const int frame = kinematics.frameIndex(link.name);
    if (frame < 0) continue;
    for (const LinkGeometry& geometry : link.visuals) {
      if (geometry.mesh.empty()) continue;
      RobotItem item;
      item.frame = frame;
      item.T_link_geometry = Eigen::Affine3d(geometry.T_link_geometry.matrix());
      item.color = geometry.rgba;
      item.mesh = uploadShaded(geometry.mesh);
      item.triangles = item.coarse_triangles = geometry.mesh.triangles.size();
      const TriangleMesh coarse = coarsened(
          geometry.mesh,
          std::max<std::size_t>(12, static_cast<std::size_t>(kCoarseRobotShare *
                                                             static_cast<double>(item.triangles))));
      if (!coarse.empty()) {
        item.coarse = uploadShaded(coarse);
        item.coarse_triangles = coarse.triangles.size();
      }
      m_robot_triangles += geometry.mesh.triangles.size();
      m_robot.push_back(item);
    }
  }
}

void SceneRenderer::clearRobot() {
  for (auto& item : m_robot) {
    freeMesh(item.mesh);
    freeMesh(item.coarse);
  }
  m_robot.clear();
  m_robot_triangles = 0;
}

void SceneRenderer::setScan(const ScanData& full) {
  freeMesh(m_scan);
  m_scan_vertices = full.points.size();
  m_scan_triangles_drawn = full.triangles.size();
  if (full.empty()) return;
  // Level of detail: software rasterisers pay per triangle, so a large scan mesh is drawn as
  // its vertex-clustered simplification (the scan stays, coarser).
  std::optional<ScanData> lod;
  if (m_software && full.triangles.size() > kSoftwareTriangleBudget) {
    lod = clusterVertices(full, kSoftwareTriangleBudget);
    m_scan_triangles_drawn = lod->triangles.size();
  }
  const ScanData& scan = lod ? *lod : full;
  const bool mesh = scan.isMesh();
  const std::size_t stride = mesh ? 28 : 16;  // position (+ normal) + rgba8
  std::vector<unsigned char> data(scan.points.size() * stride);
  const std::vector<Eigen::Vector3f> normals =
      mesh ? vertexNormals(scan.points, scan.triangles) : std::vector<Eigen::Vector3f>{};
  // Clouds go up in a fixed shuffled order (see the point budget in render()).
  std::vector<std::uint32_t> order(scan.points.size());
  std::iota(order.begin(), order.end(), 0u);
  if (!mesh) std::shuffle(order.begin(), order.end(), std::mt19937(12345));
  for (std::size_t k = 0; k < scan.points.size(); ++k) {
    const std::uint32_t i = order[k];
    unsigned char* out = data.data() + k * stride;
    std::memcpy(out, scan.points[i].data(), 12);
    if (mesh) std::memcpy(out + 12, normals[i].data(), 12);
    const std::uint32_t color =
        packColor(i < scan.colors.size() ? scan.colors[i] : Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1));
    std::memcpy(out + stride - 4, &color, 4);
  }
  glGenVertexArrays(1, &m_scan.vao);
  glGenBuffers(1, &m_scan.vbo);
  glBindVertexArray(m_scan.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m_scan.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size()), data.data(), GL_STATIC_DRAW);
  const auto s = static_cast<GLsizei>(stride);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, s, nullptr);
  if (mesh) {
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, s, reinterpret_cast<void*>(12));
  }
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, s, reinterpret_cast<void*>(stride - 4));
  if (mesh) {
    glGenBuffers(1, &m_scan.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m_scan.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(scan.triangles.size() * 3 * sizeof(std::uint32_t)),
                 scan.triangles.data(), GL_STATIC_DRAW);
    m_scan.indexed = true;
    m_scan.count = static_cast<int>(scan.triangles.size() * 3);
  } else {
    m_scan.points = true;
    m_scan.count = static_cast<int>(scan.points.size());
  }
  glBindVertexArray(0);
}

void SceneRenderer::drawMesh(const GpuMesh& mesh, const Eigen::Matrix4d& T_world,
                             const Eigen::Vector4f& color, const RenderInput& input, bool lit) {
  const Eigen::Matrix4d model_view = input.view * T_world;
  const Eigen::Matrix4f mvp = toFloat(input.projection * model_view);
  const Eigen::Matrix3f normal =
      model_view.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
  glUniformMatrix4fv(m_u_mvp, 1, GL_FALSE, mvp.data());
  glUniformMatrix4fv(m_u_model_view, 1, GL_FALSE, toFloat(model_view).data());
  glUniformMatrix3fv(m_u_normal, 1, GL_FALSE, normal.data());
  glUniform4fv(m_u_tint, 1, color.data());
  glUniform1f(m_u_lit, lit ? 1.0f : 0.0f);
  glBindVertexArray(mesh.vao);
  if (mesh.indexed)
    glDrawElements(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr);
  else
    glDrawArrays(GL_TRIANGLES, 0, mesh.count);
}

void SceneRenderer::drawLines(const std::vector<LineVertex>& lines, const RenderInput& input) {
  if (lines.empty()) return;
  const Eigen::Matrix4f mvp = toFloat(input.projection * input.view);
  glUseProgram(m_line_program);
  glUniformMatrix4fv(m_u_line_mvp, 1, GL_FALSE, mvp.data());
  glUniform1f(m_u_point_size, 1.0f);
  glBindVertexArray(m_line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m_line_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(LineVertex)),
               lines.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size()));
}

void SceneRenderer::render(const RenderInput& input) {
  glViewport(0, 0, input.width_px, input.height_px);
  glClearColor(input.background[0], input.background[1], input.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!initialized()) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  if (!m_gles) {
    glEnable(kProgramPointSize);
    // Software rasterisers (llvmpipe) pay per sample: multisampling costs them ~5x per frame.
    if (m_software) glDisable(kMultisample);
  }

  glUseProgram(m_mesh_program);
  glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);  // constant colour; the tint carries it
  m_robot_triangles_drawn = 0;
  if (input.T_base_link) {
    for (const RobotItem& item : m_robot) {
      if (item.frame >= static_cast<int>(input.T_base_link->size())) continue;
      const Eigen::Affine3d T_world = input.T_world_display *
                                      Eigen::Affine3d((*input.T_base_link)[item.frame].matrix()) *
                                      item.T_link_geometry;
      Eigen::Vector4f color = item.color;
      if (item.frame == input.highlight_frame)
        color = {1.0f, 0.86f, 0.1f, 1.0f};
      else if (item.frame == input.hover_frame)
        color.head<3>() = color.head<3>() * 0.6f + Eigen::Vector3f::Constant(0.4f);
      if (input.tints && item.frame != input.highlight_frame)
        for (const FrameTint& tint : *input.tints)
          if (tint.frame == item.frame)
            color.head<3>() = color.head<3>() * 0.35f + tint.color.head<3>() * 0.65f;
      const bool coarse = input.coarse_robot && item.coarse.vao;
      drawMesh(coarse ? item.coarse : item.mesh, T_world.matrix(), color, input);
      m_robot_triangles_drawn += coarse ? item.coarse_triangles : item.triangles;
    }
  }
  const Overlay* overlay = input.overlay;
  std::vector<const Solid*>& translucent = m_translucent;
  translucent.clear();
  if (overlay) {
    for (const Solid& solid : overlay->solids) {
      if (solid.color[3] < 1.0f) {
        translucent.push_back(&solid);
        continue;
      }
      drawMesh(m_primitives[static_cast<int>(solid.shape)], solid.T_world.cast<double>(),
               solid.color, input);
    }
  }
  m_scan_points_drawn = 0;
  if (input.show_scan && m_scan.vao) {
    if (m_scan.points) {
      const int budget = m_software ? std::min(m_scan.count, kSoftwarePointBudget) : m_scan.count;
      const float share = std::clamp(input.point_share, 0.0f, 1.0f);
      m_scan_points_drawn = static_cast<std::size_t>(std::lround(share * budget));
      glUseProgram(m_line_program);
      const Eigen::Matrix4f mvp = toFloat(input.projection * input.view);
      glUniformMatrix4fv(m_u_line_mvp, 1, GL_FALSE, mvp.data());
      glUniform1f(m_u_point_size, input.point_size_px);
      glBindVertexArray(m_scan.vao);
      // The points were uploaded in a shuffled order, so any prefix is a uniform subsample.
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(m_scan_points_drawn));
    } else {
      drawMesh(m_scan, Eigen::Matrix4d::Identity(), {1, 1, 1, 1}, input);
    }
  }
  if (overlay) drawLines(overlay->lines, input);
  if (!translucent.empty()) {
    // Back to front, blended, without writing depth.
    const Eigen::Matrix4d& V = input.view;
    std::sort(translucent.begin(), translucent.end(), [&](const Solid* a, const Solid* b) {
      return (V * a->T_world.col(3).cast<double>()).z() <
             (V * b->T_world.col(3).cast<double>()).z();
    });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glUseProgram(m_mesh_program);
    glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);
    for (const Solid* solid : translucent)
      drawMesh(m_primitives[static_cast<int>(solid->shape)], solid->T_world.cast<double>(),
               solid->color, input);
    glDepthMask(GL_TRUE);
  }
  if (input.ghosts && !input.ghosts->empty()) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glUseProgram(m_mesh_program);
    glVertexAttrib4f(2, 1.0f, 1.0f, 1.0f, 1.0f);
    const Eigen::Vector4f ghost_color(0.55f, 0.8f, 1.0f, 0.3f);
    for (const std::vector<Eigen::Isometry3d>& poses : *input.ghosts)
      for (const RobotItem& item : m_robot) {
        if (item.frame >= static_cast<int>(poses.size())) continue;
        const Eigen::Affine3d T_world = input.T_world_display *
                                        Eigen::Affine3d(poses[item.frame].matrix()) *
                                        item.T_link_geometry;
        drawMesh(input.coarse_robot && item.coarse.vao ? item.coarse : item.mesh, T_world.matrix(),
                 ghost_color, input);
      }
    glDepthMask(GL_TRUE);
  }
  if (overlay && !overlay->lines_on_top.empty()) {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    drawLines(overlay->lines_on_top, input);
    glEnable(GL_DEPTH_TEST);
  }
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

}  // namespace hg
