#pragma once
/// The viewport's OpenGL renderer. GLSL 330 core or 300 es shaders through
/// QOpenGLExtraFunctions, so it runs on desktop GL ≥ 3.3, GLES 3 and Mesa llvmpipe alike.
/// The robot's visual meshes are uploaded once per model, one buffer per link geometry (and one
/// for its coarse copy, drawn while the view moves); a joint update changes only the per-draw
/// transforms. Every method needs the widget's context current.

#include <QOpenGLExtraFunctions>
#include <array>
#include <string>
#include <vector>

#include "bridge/scan_data.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "widgets/viewport/overlay.hpp"

namespace hg {

/// One frame's view and state.
struct RenderInput {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  int width_px = 1, height_px = 1;                              ///< device pixels
  const std::vector<Eigen::Isometry3d>* T_base_link = nullptr;  ///< per frame; null: no robot
  Eigen::Affine3d T_world_display = Eigen::Affine3d::Identity();
  int highlight_frame = -1;                       ///< drawn yellow (the held link)
  int hover_frame = -1;                           ///< drawn lighter (under the pointer)
  const std::vector<FrameTint>* tints = nullptr;  ///< links mixed with a colour (clearance)
  bool show_scan = true;
  float point_size_px = 2.0f;
  /// Share of the scan's points drawn (of the budget on software renderers): fewer while the
  /// view moves, any share a uniform subsample (the points go up shuffled).
  float point_share = 1.0f;
  /// The robot's coarse meshes (kCoarseRobotShare of each link's triangles): a moving view.
  bool coarse_robot = false;
  const Overlay* overlay = nullptr;
  /// Translucent ghost robots (trajectory preview): per ghost, every frame's pose (base).
  const std::vector<std::vector<Eigen::Isometry3d>>* ghosts = nullptr;
  Eigen::Vector4f background{0.17f, 0.18f, 0.2f, 1.0f};
};

class SceneRenderer : protected QOpenGLExtraFunctions {
 public:
  SceneRenderer();
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Compiles the shaders and uploads the primitives. False with `error` when GL is unusable.
  bool initialize(std::string& error);
  bool initialized() const { return m_mesh_program != 0; }
  /// Frees every GL object.
  void destroy();
  /// Uploads the model's visual meshes (replacing any previous robot).
  void setRobot(const RobotModel& model, const KinematicModel& kinematics);
  void clearRobot();
  /// Uploads a scan: GL_POINTS for clouds, shaded triangles for meshes.
  void setScan(const ScanData& scan);
  void render(const RenderInput& input);

  std::size_t robotTriangles() const { return m_robot_triangles; }
  /// The robot's triangles drawn in the last frame (fewer with RenderInput::coarse_robot).
  std::size_t robotTrianglesDrawn() const { return m_robot_triangles_drawn; }
  /// The share of a link's triangles its coarse mesh keeps at most (vertex clustering,
  /// mesh_lod.hpp).
  static constexpr double kCoarseRobotShare = 0.25;
  std::size_t scanVertices() const { return m_scan_vertices; }
  /// Triangles of the scan as drawn (fewer than the scan's on software renderers above the
  /// triangle budget: the level of detail).
  std::size_t scanTrianglesDrawn() const { return m_scan_triangles_drawn; }
  /// Points of a cloud scan drawn in the last frame: a uniform subsample on software renderers
  /// above the point budget, and fewer while the view moves (RenderInput::point_share).
  std::size_t scanPointsDrawn() const { return m_scan_points_drawn; }
  /// True on software rasterisers (Mesa llvmpipe/softpipe, SwiftShader): no multisampling,
  /// lighting per vertex, the scan's point and triangle budgets.
  bool software() const { return m_software; }
  /// True when a GL_RENDERER string names a software rasteriser.
  static bool isSoftwareRasteriser(const std::string& gl_renderer);
  /// Whether a default OpenGL context here renders in software (probed once, offscreen), so a
  /// view can ask for its surface format before it has a context. Needs a QGuiApplication.
  static bool defaultContextIsSoftware();
  /// "OpenGL 4.5 (Mesa llvmpipe ...)".
  const std::string& description() const { return m_description; }

 private:
  struct GpuMesh {
    unsigned vao = 0, vbo = 0, ibo = 0;
    int count = 0;  ///< vertices (non-indexed) or indices
    bool indexed = false;
    bool points = false;
  };
  struct RobotItem {
    int frame = -1;
    Eigen::Affine3d T_link_geometry = Eigen::Affine3d::Identity();
    Eigen::Vector4f color{0.8f, 0.8f, 0.8f, 1.0f};
    GpuMesh mesh;
    GpuMesh coarse;  ///< vao 0: the mesh is small enough as it is
    std::size_t triangles = 0, coarse_triangles = 0;
  };

  GpuMesh uploadShaded(const TriangleMesh& mesh);
  void freeMesh(GpuMesh& mesh);
  void drawMesh(const GpuMesh& mesh, const Eigen::Matrix4d& T_world, const Eigen::Vector4f& color,
                const RenderInput& input, bool lit = true);
  void drawLines(const std::vector<LineVertex>& lines, const RenderInput& input);
  unsigned buildProgram(const char* vertex, const char* fragment, std::string& error);

  unsigned m_mesh_program = 0, m_line_program = 0;
  int m_u_mvp = -1, m_u_model_view = -1, m_u_normal = -1, m_u_tint = -1, m_u_lit = -1;
  int m_u_line_mvp = -1, m_u_point_size = -1;
  std::vector<RobotItem> m_robot;
  GpuMesh m_scan;
  std::array<GpuMesh, 5> m_primitives;
  unsigned m_line_vao = 0, m_line_vbo = 0;
  bool m_gles = false;
  bool m_functions_ready = false;
  bool m_software = false;  ///< a software rasteriser (see software())
  std::size_t m_robot_triangles = 0, m_scan_vertices = 0, m_scan_triangles_drawn = 0;
  std::size_t m_scan_points_drawn = 0, m_robot_triangles_drawn = 0;
  std::string m_description;
  std::vector<const Solid*> m_translucent;  ///< this frame's translucent solids, reused
};

}  // namespace hg
