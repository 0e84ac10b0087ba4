// The viewport's CPU side: camera projection, picking, overlays and normals (no GL needed).
#include <QTest>
#include <random>

#include "bridge/resource_paths.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/primitives.hpp"
#include "widgets/viewport/camera.hpp"
#include "widgets/viewport/mesh_lod.hpp"
#include "widgets/viewport/overlay.hpp"
#include "widgets/viewport/picking.hpp"
#include "widgets/viewport/shading.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

void verifyNear(double actual, double expected, double tolerance, const char* what) {
  QVERIFY2(
      std::abs(actual - expected) <= tolerance,
      qPrintable(
          QString("%1: %2, expected %3 ± %4").arg(what).arg(actual).arg(expected).arg(tolerance)));
}

}  // namespace

class ViewportMathTest : public QObject {
  Q_OBJECT

 private slots:
  void rayAndProjectionAreInverse() {
    OrbitCamera camera;
    camera.setViewport(800, 600);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 200; ++i) {
      camera.setOrientation(u(rng) * 6 - 3, u(rng) * 3 - 1.5);
      const double x = u(rng) * 800, y = u(rng) * 600;
      const Ray ray = camera.rayThrough(x, y);
      const Eigen::Vector3d p = camera.project(ray.at(0.5 + 5 * u(rng)));
      verifyNear(p.x(), x, 1e-6, "x");
      verifyNear(p.y(), y, 1e-6, "y");
    }
  }

  void matricesAgreeWithProjection() {
    OrbitCamera camera;
    camera.setViewport(640, 480);
    const Eigen::Vector3d world(0.4, -0.3, 0.9);
    const Eigen::Vector4d clip = camera.projection() * camera.view() * world.homogeneous();
    const Eigen::Vector3d p = camera.project(world);
    verifyNear((clip.x() / clip.w() + 1) * 320, p.x(), 1e-9, "x from the matrices");
    verifyNear((1 - clip.y() / clip.w()) * 240, p.y(), 1e-9, "y from the matrices");
    const Eigen::Vector4d eye = camera.view() * camera.eye().homogeneous();
    QVERIFY(eye.head<3>().norm() < 1e-12);
    const Eigen::Vector4d target = camera.view() * camera.target().homogeneous();
    verifyNear(target.z(), -camera.distance(), 1e-12, "target depth");
  }

  void presetsLookAlongTheirAxes() {
    OrbitCamera camera;
    camera.setPreset(ViewPreset::Front);
    QVERIFY(camera.forward().isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
    QVERIFY(camera.up().isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
    camera.setPreset(ViewPreset::Side);
    QVERIFY(camera.forward().isApprox(Eigen::Vector3d::UnitY(), 1e-12));
    QVERIFY(camera.right().isApprox(Eigen::Vector3d::UnitX(), 1e-12));
    camera.setPreset(ViewPreset::Top);
    QVERIFY(camera.forward().isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    QVERIFY(std::abs(camera.right().dot(camera.up())) < 1e-12);
  }

  void fitFramesTheSphere() {
    OrbitCamera camera;
    camera.setViewport(800, 600);
    camera.fit({1, 2, 3}, 0.5);
    QVERIFY(camera.target().isApprox(Eigen::Vector3d(1, 2, 3)));
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(camera.right()), Eigen::Vector3d(camera.up())}) {
      const Eigen::Vector3d p = camera.project(Eigen::Vector3d(1, 2, 3) + 0.5 * d);
      QVERIFY(p.x() > 0 && p.x() < 800 && p.y() > 0 && p.y() < 600);
    }
  }

  void wheelZoomKeepsTheWorldPointUnderThePointer() {
    // Off-centre pixels, in and out, from several orientations: the world point under the pixel
    // before the wheel step (on the scene at any depth) is under it after, within a pixel.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 100; ++i) {
      OrbitCamera camera;
      camera.setViewport(1000, 700);
      camera.setOrientation(u(rng) * 6 - 3, u(rng) * 2.4 - 1.2);
      camera.fit({u(rng), u(rng), u(rng)}, 0.3 + u(rng));
      const double x = 50 + u(rng) * 900, y = 50 + u(rng) * 600;
      const Ray ray = camera.rayThrough(x, y);
      // On the target's plane and nearer or farther along the same ray.
      const double at_target = camera.distance() / ray.direction.dot(camera.forward());
      const Eigen::Vector3d points[] = {ray.at(at_target), ray.at(0.6 * at_target),
                                        ray.at(1.7 * at_target)};
      const Eigen::Vector3d target_before = camera.target();
      const double distance_before = camera.distance();
      const double steps = (i % 2 == 0 ? 1.0 : -1.0) * (1 + i % 3);
      camera.zoomAt(steps, x, y);
      verifyNear(camera.distance(), distance_before * std::pow(0.85, steps), 1e-9, "distance");
      for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d q = camera.project(p);
        if (q.z() <= 0.0) continue;  // zoomed in past it
        verifyNear(q.x(), x, 1.0, "x of the point under the pointer");
        verifyNear(q.y(), y, 1.0, "y of the point under the pointer");
      }
      // Off centre, the scene moved towards the pointer, not only towards the centre.
      QVERIFY(!camera.target().isApprox(target_before, 1e-6));
    }
    // At the centre pixel it is the plain zoom: the target stays.
    OrbitCamera centred;
    centred.setViewport(800, 600);
    const Eigen::Vector3d target = centred.target();
    centred.zoomAt(2.0, 400, 300);
    QVERIFY((centred.target() - target).norm() < 1e-9);
  }

  void primitivesAreHitWhereExpected() {
    const TriangleMesh box = makeBox(1, 1, 1);
    Ray ray;
    ray.origin = {-5, 0.1, 0.2};
    ray.direction = Eigen::Vector3d::UnitX();
    verifyNear(*intersectMesh(ray, box, Eigen::Affine3d::Identity()), 4.5, 1e-6, "unit box");
    // Drawn at twice the size and moved: t stays a world distance.
    const Eigen::Affine3d T = Eigen::Translation3d(1, 0, 0) * Eigen::Scaling(2.0);
    verifyNear(*intersectMesh(ray, box, T), 5.0, 1e-6, "scaled box");
    ray.origin = {-5, 3, 0};
    QVERIFY(!intersectMesh(ray, box, T));
    ray.origin = {-5, 0, 0};
    verifyNear(*intersectSphere(ray, {0, 0, 0}, 1.0), 4.0, 1e-12, "sphere");
    verifyNear(*intersectPlane(ray, {2, 0, 0}, {1, 0, 0}), 7.0, 1e-12, "plane");
    ray.origin = {0.3, 0, 5};
    ray.direction = -Eigen::Vector3d::UnitZ();
    QVERIFY(intersectRing(ray, {0, 0, 0}, {0, 0, 1}, 0.3, 0.01));
    QVERIFY(!intersectRing(ray, {0, 0, 0}, {0, 0, 1}, 0.5, 0.01));
    verifyNear(*intersectSegment(ray, {0, -1, 0.5}, {0, 1, 0.5}, 0.31), 4.5, 1e-9, "segment");
    QVERIFY(!intersectSegment(ray, {0, -1, 0.5}, {0, 1, 0.5}, 0.2));
  }

  void picksTheRobotLinkUnderTheRay() {
    ModelLoadSettings settings;
    const RobotModel model = loadRobotModel(bundledKr5Urdf(), settings);
    const KinematicModel kin = KinematicModel::build(model, findChain(model));
    KinematicData data(kin);
    Eigen::VectorXd q(6);
    q << 0, -1.5707963, 1.5707963, 0, 1.5707963, 0;
    forwardKinematics(kin, data, q);
    // A ray straight down onto the base's centre from just above it hits a link; one far off
    // to the side hits nothing.
    Ray ray;
    ray.origin = {0, 0, 3};
    ray.direction = -Eigen::Vector3d::UnitZ();
    const RobotPick pick =
        pickRobot(model, kin, data.T_base_link, Eigen::Affine3d::Identity(), ray);
    QVERIFY(pick.frame >= 0);
    QVERIFY(pick.point.z() > 0.1);
    ray.origin = {5, 5, 3};
    QCOMPARE(pickRobot(model, kin, data.T_base_link, Eigen::Affine3d::Identity(), ray).frame, -1);
    // The display scale shrinks the robot: the hit point scales with it.
    ray.origin = {0, 0, 3};
    const RobotPick half =
        pickRobot(model, kin, data.T_base_link, Eigen::Affine3d(Eigen::Scaling(0.5)), ray);
    verifyNear(half.point.z(), pick.point.z() * 0.5, 1e-4, "scaled pick height");
  }

  void creaseAnglesKeepCubeFacesFlatAndSpheresSmooth() {
    const std::vector<float> cube = shadedVertices(makeBox(1, 1, 1));
    QCOMPARE(cube.size(), std::size_t(12 * 3 * 6));
    for (std::size_t i = 0; i < cube.size(); i += 6) {
      const Eigen::Vector3f n(cube[i + 3], cube[i + 4], cube[i + 5]);
      QVERIFY(std::abs(n.cwiseAbs().maxCoeff() - 1.0f) < 1e-5f);  // axis-aligned face normal
    }
    const std::vector<float> sphere = shadedVertices(makeSphere(1.0, 12, 24));
    for (std::size_t i = 0; i < sphere.size(); i += 6) {
      const Eigen::Vector3f p(sphere[i], sphere[i + 1], sphere[i + 2]);
      const Eigen::Vector3f n(sphere[i + 3], sphere[i + 4], sphere[i + 5]);
      QVERIFY2(n.dot(p.normalized()) > 0.97f, "sphere normals follow the radius");
    }
  }

  void overlaysHaveTheExpectedGeometry() {
    Overlay overlay;
    addGrid(overlay, 1.0, 0.1);
    // 20 lines per direction besides the axes, plus four half-axis lines.
    QCOMPARE(overlay.lines.size(), std::size_t(2 * (2 * 20 + 4)));
    overlay.clear();
    addHullWireframe(overlay, makeBox(1, 1, 1), Eigen::Vector3d::Zero(), 2.0,
                     Eigen::Affine3d::Identity(), {1, 1, 1, 1});
    QCOMPARE(overlay.lines.size(), std::size_t(2 * 18));  // 12 edges + 6 face diagonals
    for (const LineVertex& v : overlay.lines)
      QVERIFY(std::abs(v.position.cwiseAbs().maxCoeff() - 1.0f) < 1e-6f);
    overlay.clear();
    overlay.arrow({0, 0, 0}, {0, 0, 1}, 0.01, {1, 0, 0, 1});
    QCOMPARE(overlay.solids.size(), std::size_t(2));
    const Eigen::Vector4f tip = overlay.solids[1].T_world * Eigen::Vector4f(0, 0, 1, 1);
    QVERIFY((tip.head<3>() - Eigen::Vector3f(0, 0, 1)).norm() < 1e-6f);
  }

  void theClearanceLineIsColouredByWhatItDoesToMotion() {
    Eigen::Affine3d T_world_base = Eigen::Affine3d::Identity();
    T_world_base.translate(Eigen::Vector3d(1, 2, 0));
    PairClearance pair;
    pair.point_a = Eigen::Vector3d(0.5, 0, 0.3);
    pair.point_b = Eigen::Vector3d(0.5, 0, 0.25);
    pair.stop_m = 0.02;
    auto drawn = [&](double distance) {
      pair.distance_m = distance;
      Overlay overlay;
      addClearanceLine(overlay, &pair, T_world_base);
      return overlay;
    };
    QVERIFY(drawn(0.2).lines_on_top.empty());  // beyond what is shown
    Overlay none;
    addClearanceLine(none, nullptr, T_world_base);
    QVERIFY(none.lines_on_top.empty() && none.solids.empty());
    const Overlay far = drawn(0.12), near = drawn(0.05), stop = drawn(0.015);
    for (const Overlay* o : {&far, &near, &stop}) {
      QCOMPARE(o->lines_on_top.size(), std::size_t(2));
      QCOMPARE(o->solids.size(), std::size_t(2));
      QVERIFY(o->lines_on_top[0].position.isApprox(Eigen::Vector3f(1.5f, 2.0f, 0.3f)));
      QVERIFY(o->lines_on_top[1].position.isApprox(Eigen::Vector3f(1.5f, 2.0f, 0.25f)));
    }
    auto rgb = [](const Overlay& o) { return o.lines_on_top[0].color.head<3>(); };
    QVERIFY(rgb(far).y() > rgb(far).x());                   // green: beyond the slow-down distance
    QVERIFY(rgb(near).x() > 0.9f && rgb(near).y() > 0.5f);  // amber: slowing
    QVERIFY(rgb(stop).x() > 0.9f && rgb(stop).y() < 0.3f);  // red: within the stop distance
  }

  // Issue #27: the clearance line says which margin the stop used, the registration's bound
  // apart from the 2 cm.
  void theClearanceLineNamesTheMarginItUsed() {
    PairClearance pair;
    pair.distance_m = 0.031;
    pair.stop_m = 0.028;
    pair.bound_m = 0.008;
    QCOMPARE(ViewportWidget::clearanceLine(&pair),
             QString("Clearance 3.1 cm (margin 2.0 + 0.8 cm registration)"));
    pair.stop_m = 0.02;
    pair.bound_m = 0.0;  // a manual placement: no bound
    QCOMPARE(ViewportWidget::clearanceLine(&pair), QString("Clearance 3.1 cm (margin 2.0 cm)"));
    pair.distance_m = 0.2;  // beyond what the line shows
    QVERIFY(ViewportWidget::clearanceLine(&pair).isEmpty());
    QVERIFY(ViewportWidget::clearanceLine(nullptr).isEmpty());
  }

  void tintsTheClosestPairsLinksWhileTheySlowOrStopMotion() {
    // Objects 0–5 are links on frames 1–6; 6 is the scan.
    auto frameOf = [](int object) { return object < 6 ? object + 1 : -1; };
    PairClearance scene;
    scene.object_a = 3;
    scene.object_b = 6;
    scene.stop_m = 0.02;
    scene.distance_m = 0.12;  // beyond the slow-down distance: the line is green, no tint
    QVERIFY(clearanceTints(&scene, frameOf).empty());
    QVERIFY(clearanceTints(nullptr, frameOf).empty());
    scene.distance_m = 0.05;
    std::vector<FrameTint> tints = clearanceTints(&scene, frameOf);
    QCOMPARE(tints.size(), std::size_t(1));
    QCOMPARE(tints[0].frame, 4);
    QVERIFY(tints[0].color.isApprox(clearanceColor(0.05, 0.02, 0.10)));
    QVERIFY(tints[0].color.x() > 0.9f && tints[0].color.y() > 0.5f);  // amber
    PairClearance self = scene;
    self.object_b = 5;
    self.self = true;
    self.stop_m = 0.01;
    self.distance_m = 0.005;  // within the stop distance: both links red
    tints = clearanceTints(&self, frameOf);
    QCOMPARE(tints.size(), std::size_t(2));
    QCOMPARE(tints[0].frame, 4);
    QCOMPARE(tints[1].frame, 6);
    for (const FrameTint& t : tints) QVERIFY(t.color.x() > 0.9f && t.color.y() < 0.3f);
  }

  void clustersALargeMeshWithinItsBudget() {
    // A 2 m × 1 m flat grid at z = 0.5 with 80,000 triangles, clustered to 5,000: every vertex
    // stays on the plane (means of points on it), the extent shrinks by less than a cell, and
    // no triangle is degenerate.
    ScanData grid;
    const int nx = 201, ny = 101;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        grid.points.emplace_back(0.01f * i, 0.01f * j, 0.5f);
        grid.colors.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
      }
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        const std::uint32_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
        grid.triangles.emplace_back(a, b, d);
        grid.triangles.emplace_back(a, d, c);
      }
    QCOMPARE(grid.triangles.size(), std::size_t(40000));
    double cell = 0.0;
    const ScanData coarse = clusterVertices(grid, 5000, &cell);
    qInfo("40,000 → %zu triangles, %zu vertices, cell %.3f m", coarse.triangles.size(),
          coarse.points.size(), cell);
    QVERIFY(coarse.triangles.size() <= 5000);
    QVERIFY(coarse.triangles.size() > 1000);  // the surface is still there
    Eigen::AlignedBox3f box;
    for (const Eigen::Vector3f& p : coarse.points) {
      QVERIFY(std::abs(p.z() - 0.5f) < 1e-6f);
      box.extend(p);
    }
    QVERIFY(box.min().x() < cell && box.max().x() > 2.0 - cell);
    QVERIFY(box.min().y() < cell && box.max().y() > 1.0 - cell);
    for (const auto& t : coarse.triangles) QVERIFY(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    QVERIFY(coarse.colors.front().isApprox(Eigen::Vector4f(1, 0, 0, 1)));
    // Within the budget already: unchanged.
    QCOMPARE(clusterVertices(grid, 40000).triangles.size(), grid.triangles.size());
  }
};

QTEST_APPLESS_MAIN(ViewportMathTest)
#include "viewport_math_test.moc"
