// Meshes in the obstacle world: loading (OBJ, binary STL) and its errors, the pose baked in
// at load time, FCL distances against a brute-force point-triangle distance, inside tests
// for closed meshes, and the export of every obstacle as a closed outward TriangleMesh.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "geoflight/world/mesh_io.hpp"
#include "geoflight/world/obstacle_world.hpp"

namespace gw = geoflight::world;
namespace fs = std::filesystem;

namespace {

const std::string kData = GEOFLIGHT_DATA_DIR;

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double brute_distance(const gw::TriangleMesh& m, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const Eigen::Vector3i& t : m.triangles)
    best = std::min(best, (p - closest_on_triangle(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]])).norm());
  return best;
}

// Divergence theorem: positive for a closed mesh whose triangles are CCW from outside.
double signed_volume(const gw::TriangleMesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

// The L building in its file frame: footprint union of [0,4]x[0,1.5] and [0,1.5]x[0,4], z in [-3, 0].
bool inside_l_file_frame(const Eigen::Vector3d& p) {
  const bool foot = (p.x() >= 0 && p.x() <= 4 && p.y() >= 0 && p.y() <= 1.5) ||
                    (p.x() >= 0 && p.x() <= 1.5 && p.y() >= 0 && p.y() <= 4);
  return foot && p.z() >= -3.0 && p.z() <= 0.0;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("geoflight_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const gw::GeometryError& e) {
    return e.what();
  }
  return "(no GeometryError)";
}

gw::MeshPose l_pose() {
  gw::MeshPose pose;
  pose.translation_m = Eigen::Vector3d(10.0, -3.0, 0.0);
  pose.R = gw::rotation_from_yaw_pitch_roll(0.5, 0.0, 0.0);
  pose.scale = 2.0;
  return pose;
}

}  // namespace

TEST(GeometryMesh, LoadsObjAndStlCubesAsClosedOutwardMeshes) {
  const gw::TriangleMesh obj = gw::load_mesh_file(kData + "/meshes/unit_cube.obj");
  const gw::TriangleMesh stl = gw::load_mesh_file(kData + "/meshes/unit_cube.stl");
  for (const gw::TriangleMesh* m : {&obj, &stl}) {
    EXPECT_EQ(m->vertices.size(), 8u);  // the STL's per-triangle copies are merged
    EXPECT_EQ(m->triangles.size(), 12u);
    EXPECT_TRUE(gw::is_closed(*m));
    EXPECT_NEAR(signed_volume(*m), 1.0, 1e-12);
    for (const Eigen::Vector3d& v : m->vertices) EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 0.5, 1e-12);
  }
  // A relative path is found under the data directory.
  EXPECT_EQ(gw::load_mesh(gw::MeshFileSpec{"meshes/unit_cube.obj", {}}).mesh.triangles.size(), 12u);
}

TEST(GeometryMesh, PoseIsBakedIntoTheVerticesAndMirroringKeepsOrientation) {
  const gw::TriangleMesh file = gw::load_obj(kData + "/meshes/l_building.obj");
  const gw::MeshPose pose = l_pose();
  const gw::MeshShape shape = gw::load_mesh({kData + "/meshes/l_building.obj", pose});
  ASSERT_EQ(shape.mesh.vertices.size(), file.vertices.size());
  for (std::size_t i = 0; i < file.vertices.size(); ++i)
    EXPECT_LT((shape.mesh.vertices[i] - (pose.translation_m + pose.R * (2.0 * file.vertices[i]))).norm(), 1e-12);
  EXPECT_TRUE(shape.closed);
  EXPECT_NEAR(signed_volume(shape.mesh), 8.0 * 9.75 * 3.0, 1e-9);
  gw::MeshPose mirror;
  mirror.R = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  EXPECT_NEAR(signed_volume(gw::apply_pose(file, mirror)), 9.75 * 3.0, 1e-9);
}

TEST(GeometryMesh, DistancesMatchBruteForcePointTriangle) {
  gw::ObstacleWorld world;
  world.add(gw::MeshFileSpec{kData + "/meshes/l_building.obj", l_pose()});
  const gw::TriangleMesh& m = std::get<gw::MeshShape>(world.obstacle(0).shape).mesh;
  const gw::MeshPose pose = l_pose();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 5.0), uz(-4.0, 1.0);  // file frame
  const double r = 0.1;
  int inside = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d p_file(u(rng), u(rng), uz(rng));
    const Eigen::Vector3d q = pose.translation_m + pose.R * (pose.scale * p_file);
    const double ref = brute_distance(m, q);
    const bool ref_inside = inside_l_file_frame(p_file);
    gw::ObstacleDistance d;
    world.min_distance(q, r, &d);
    ASSERT_EQ(d.inside, ref_inside) << p_file.transpose();
    ASSERT_NEAR(d.distance_m, ref_inside ? -ref - r : ref - r, 1e-9) << p_file.transpose();
    // The nearest point is on the surface and at the reference distance (robust to ties).
    ASSERT_LT(brute_distance(m, d.nearest_m), 1e-9);
    ASSERT_NEAR((q - d.nearest_m).norm(), ref, 1e-9);
    ASSERT_EQ(world.inside(q), ref_inside);
    inside += ref_inside;
  }
  EXPECT_GT(inside, 50);
}

TEST(GeometryMesh, InsidePointsOfAClosedMeshAreDetectedAndOpenMeshesHaveNoInside) {
  gw::ObstacleWorld world;
  world.add(gw::MeshFileSpec{kData + "/meshes/unit_cube.obj", {}});
  EXPECT_TRUE(world.inside(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_TRUE(world.inside(Eigen::Vector3d(0.49, -0.49, 0.49)));
  EXPECT_FALSE(world.inside(Eigen::Vector3d(0.51, 0.0, 0.0)));
  // Deep inside: negative clearance, nearest point on the nearest face, collision reported.
  gw::ObstacleDistance d;
  EXPECT_NEAR(world.min_distance(Eigen::Vector3d(0.3, 0.0, 0.0), 0.05, &d), -0.2 - 0.05, 1e-12);
  EXPECT_LT((d.nearest_m - Eigen::Vector3d(0.5, 0.0, 0.0)).norm(), 1e-12);
  EXPECT_TRUE(world.in_collision(Eigen::Vector3d(0.3, 0.0, 0.0), 0.05));
  std::vector<gw::ObstacleDistance> out;
  world.distances_within(Eigen::Vector3d(0.0, 0.0, 0.0), 0.0, 0.1, out);
  ASSERT_EQ(out.size(), 1u);  // inside counts as in range even with a small range
  EXPECT_TRUE(out[0].inside);

  gw::MeshShape open = gw::load_mesh({kData + "/meshes/unit_cube.obj", {}});
  open.mesh.triangles.pop_back();
  EXPECT_FALSE(gw::is_closed(open.mesh));
  gw::ObstacleWorld w2;
  w2.add(gw::Obstacle{open, std::nullopt, "open cube"});
  EXPECT_FALSE(w2.inside(Eigen::Vector3d(0.0, 0.0, 0.0)));
}

TEST(GeometryMesh, LoaderErrorsNameTheFileAndWhatWasExpected) {
  const std::string missing = kData + "/meshes/no_such_mesh.obj";
  std::string msg = error_of([&] { gw::load_mesh({missing, {}}); });
  EXPECT_NE(msg.find("no_such_mesh.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  const std::string bad_vertex = write_temp("bad_vertex.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n");
  msg = error_of([&] { gw::load_obj(bad_vertex); });
  EXPECT_NE(msg.find("bad_vertex.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;

  const std::string short_vertex = write_temp("short_vertex.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(error_of([&] { gw::load_obj(short_vertex); }).find("fewer than 3"), std::string::npos);

  const std::string nan_vertex = write_temp("nan_vertex.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(error_of([&] { gw::load_obj(nan_vertex); }).find("not finite"), std::string::npos);

  const std::string bad_face = write_temp("bad_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  EXPECT_NE(error_of([&] { gw::load_obj(bad_face); }).find("face"), std::string::npos);

  const std::string out_of_range = write_temp("out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_NE(error_of([&] { gw::load_obj(out_of_range); }), "(no GeometryError)");

  const std::string empty = write_temp("empty.obj", "# nothing here\nv 0 0 0\n");
  msg = error_of([&] { gw::load_obj(empty); });
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;

  const std::string truncated = write_temp("truncated.stl", std::string(84, '\0') + "xyz");
  msg = error_of([&] { gw::load_stl(truncated); });
  EXPECT_NE(msg.find("truncated.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected"), std::string::npos) << msg;

  EXPECT_NE(error_of([&] { gw::load_mesh_file(kData + "/meshes/unit_cube.ply"); }).find(".obj or .stl"),
            std::string::npos);
  gw::MeshPose bad;
  bad.scale = -1.0;
  EXPECT_NE(error_of([&] { gw::load_mesh({kData + "/meshes/unit_cube.obj", bad}); }).find("scale"), std::string::npos);
}

TEST(GeometryMesh, StlRoundTripKeepsTheMesh) {
  const gw::TriangleMesh l = gw::load_obj(kData + "/meshes/l_building.obj");
  const std::string path = (fs::temp_directory_path() / "geoflight_test_l.stl").string();
  gw::write_stl(l, path);
  const gw::TriangleMesh back = gw::load_stl(path);
  EXPECT_EQ(back.triangles.size(), l.triangles.size());
  EXPECT_EQ(back.vertices.size(), l.vertices.size());
  EXPECT_TRUE(gw::is_closed(back));
  EXPECT_NEAR(signed_volume(back), signed_volume(l), 1e-5);
}

TEST(GeometryMesh, ObstaclesExportAsClosedOutwardTriangleMeshes) {
  const gw::CylinderSpec c{3.0, 3.0, 0.7, 3.0, -1.0};
  const gw::TriangleMesh cm = gw::to_triangle_mesh(c);
  EXPECT_TRUE(gw::is_closed(cm));
  const std::size_t n = (cm.vertices.size() - 2) / 2;
  // Inscribed n-gon prism volume, and the chord (sagitta) error below 0.1 mm.
  const double two_pi = 2.0 * 3.14159265358979323846;
  EXPECT_NEAR(signed_volume(cm), 0.5 * n * c.radius_m * c.radius_m * std::sin(two_pi / n) * c.height_m, 1e-9);
  EXPECT_LT(c.radius_m * (1.0 - std::cos(two_pi / (2.0 * n))), 1e-4);
  for (std::size_t i = 0; i < 2 * n; ++i) {
    EXPECT_NEAR(std::hypot(cm.vertices[i].x() - 3.0, cm.vertices[i].y() - 3.0), 0.7, 1e-12);
    EXPECT_TRUE(std::abs(cm.vertices[i].z() + 1.0) < 1e-12 || std::abs(cm.vertices[i].z() + 4.0) < 1e-12);
  }
  gw::BoxSpec b;
  b.center_m = Eigen::Vector3d(1.0, 2.0, -3.0);
  b.size_m = Eigen::Vector3d(1.0, 2.0, 3.0);
  b.R = gw::rotation_from_yaw_pitch_roll(0.3, -0.2, 0.9);
  const gw::TriangleMesh bm = gw::to_triangle_mesh(b);
  EXPECT_TRUE(gw::is_closed(bm));
  EXPECT_NEAR(signed_volume(bm), 6.0, 1e-12);

  gw::ObstacleWorld world;
  world.add(c);
  world.add(b);
  world.add(gw::MeshFileSpec{"meshes/l_building.obj", l_pose()});
  const std::vector<gw::TriangleMesh> all = world.triangle_meshes();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2].vertices, std::get<gw::MeshShape>(world.obstacle(2).shape).mesh.vertices);
  // Every exported vertex lies on its obstacle's surface.
  for (std::size_t i = 0; i < all.size(); ++i)
    for (const Eigen::Vector3d& v : all[i].vertices) {
      std::vector<gw::ObstacleDistance> out;
      world.distances_within(v, 0.0, 1e-6, out);
      const auto it = std::find_if(out.begin(), out.end(), [&](const gw::ObstacleDistance& d) { return d.index == i; });
      ASSERT_NE(it, out.end());
      EXPECT_NEAR(it->distance_m, 0.0, 1e-9);
    }
}
