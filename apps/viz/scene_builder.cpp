#include "scene_builder.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "services/model/kinematics.hpp"

namespace tauguard::viz {

using json = nlohmann::json;

namespace {

json stamp(std::uint64_t ns) {
  return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}};
}
json vec(const Eigen::Vector3d& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
}
json quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}
json pose(const model::SE3& X) {
  return {{"position", vec(X.p)}, {"orientation", quat(X.R)}};
}
json color(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
const json kVolumeColor = color(0.35, 0.55, 0.85, 0.55);

json sphere(const Eigen::Vector3d& c, double radius, const json& colour = kVolumeColor) {
  model::SE3 X;
  X.p = c;
  const double d = 2 * radius;
  return {{"pose", pose(X)}, {"size", {{"x", d}, {"y", d}, {"z", d}}}, {"color", colour}};
}

/// A cylinder of \p radius between world points a and b (its z axis along b - a).
json cylinderBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                     const json& colour = kVolumeColor) {
  model::SE3 X;
  X.p = 0.5 * (a + b);
  const Eigen::Vector3d axis = b - a;
  const double length = axis.norm();
  if (length > 1e-12)
    X.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
              .toRotationMatrix();
  const double d = 2 * radius;
  return {{"pose", pose(X)},
          {"size", {{"x", d}, {"y", d}, {"z", length}}},
          {"bottom_scale", 1.0},
          {"top_scale", 1.0},
          {"color", colour}};
}

/// A lozenge (rectangle \p corner, world, in order; \p radius) as the shape it is: the slab
/// over its rectangle (a cube 2 radius thick), a cylinder along each edge, a sphere at each
/// corner.
void addLozenge(const Eigen::Vector3d corner[4], double radius, const json& colour, json& cubes,
                json& cylinders, json& spheres) {
  collision::SsvCore core;
  core.n = 4;
  for (int k = 0; k < 4; ++k) core.v[k] = corner[k];
  const collision::Rectangle r = collision::rectangleOf(core);
  model::SE3 X;
  X.p = r.centre;
  X.R.col(0) = r.u;
  X.R.col(1) = r.w;
  X.R.col(2) = r.n;
  cubes.push_back({{"pose", pose(X)},
                   {"size", vec(Eigen::Vector3d(2 * r.hx, 2 * r.hy, 2 * radius))},
                   {"color", colour}});
  for (int k = 0; k < 4; ++k) {
    cylinders.push_back(cylinderBetween(corner[k], corner[(k + 1) % 4], radius, colour));
    spheres.push_back(sphere(corner[k], radius, colour));
  }
}

/// Activation 0 (green) to 1 (red); unknown: grey.
json activationColor(double a) {
  if (a < 0) return color(0.6, 0.6, 0.6, 1.0);
  a = std::clamp(a, 0.0, 1.0);
  return color(a, 1.0 - a, 0.1, 1.0);
}

}  // namespace

SceneBuilder::SceneBuilder(const model::Model& model, const collision::CollisionModel& collision)
    : model_(model), collision_(collision), data_(model) {}

std::string SceneBuilder::frameTransforms(const Eigen::VectorXd& q, std::uint64_t time_ns) {
  model::forwardKinematics(model_, data_, q);
  json transforms = json::array();
  for (int l = 0; l < static_cast<int>(model_.links.size()); ++l) {
    const model::SE3 X = model::linkPlacement(model_, data_, l);
    transforms.push_back({{"timestamp", stamp(time_ns)},
                          {"parent_frame_id", "world"},
                          {"child_frame_id", model_.links[static_cast<std::size_t>(l)].name},
                          {"translation", vec(X.p)},
                          {"rotation", quat(X.R)}});
  }
  return json{{"transforms", transforms}}.dump();
}

std::string SceneBuilder::sceneUpdate(const Eigen::VectorXd& q, const std::vector<PairLine>& pairs,
                                      std::uint64_t time_ns, const std::string& pairs_source,
                                      const std::vector<collision::Obstacle>& obstacles) {
  model::forwardKinematics(model_, data_, q);
  json cubes = json::array(), spheres = json::array(), cylinders = json::array(),
       triangles = json::array();
  for (std::size_t i = 0; i < collision_.volumes.size(); ++i) {
    const auto& v = collision_.volumes[i];
    const int body = collision_.volume_body[i];
    const model::SE3 oMb =
        body < 0 ? model::SE3::Identity() : data_.oMi[static_cast<std::size_t>(body)];
    const model::SE3 X = oMb * collision_.X_body_volume[i];
    using collision::VolumeType;
    switch (v.type) {
      case VolumeType::Sphere:
        spheres.push_back(sphere(X.act(v.core.v[0]), v.radius));
        break;
      case VolumeType::Capsule: {
        const Eigen::Vector3d a = X.act(v.core.v[0]), b = X.act(v.core.v[1]);
        cylinders.push_back(cylinderBetween(a, b, v.radius));
        spheres.push_back(sphere(a, v.radius));
        spheres.push_back(sphere(b, v.radius));
        break;
      }
      case VolumeType::SweptTriangle: {
        json points = json::array();
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d p = X.act(v.core.v[k]);
          const Eigen::Vector3d n = X.act(v.core.v[(k + 1) % 3]);
          points.push_back(vec(p));
          spheres.push_back(sphere(p, v.radius));
          cylinders.push_back(cylinderBetween(p, n, v.radius));
        }
        triangles.push_back({{"pose", pose(model::SE3::Identity())},
                             {"points", points},
                             {"color", kVolumeColor},
                             {"colors", json::array()},
                             {"indices", json::array()}});
        break;
      }
      case VolumeType::Lozenge: {
        Eigen::Vector3d corner[4];
        for (int k = 0; k < 4; ++k) corner[k] = X.act(v.core.v[k]);
        addLozenge(corner, v.radius, kVolumeColor, cubes, cylinders, spheres);
        break;
      }
      case VolumeType::Box:
        cubes.push_back(
            {{"pose", pose(X)}, {"size", vec(2 * v.half_extents)}, {"color", kVolumeColor}});
        break;
      case VolumeType::Cylinder: {
        const double d = 2 * v.radius;
        cylinders.push_back({{"pose", pose(X)},
                             {"size", {{"x", d}, {"y", d}, {"z", v.length}}},
                             {"bottom_scale", 1.0},
                             {"top_scale", 1.0},
                             {"color", kVolumeColor}});
        break;
      }
      case VolumeType::Convex: {
        // Faces in FCL's format (n, i0..in-1, ...), each fanned into triangles.
        json points = json::array();
        for (std::size_t f = 0; f < v.faces.size();) {
          const int n = v.faces[f];
          for (int k = 1; k + 1 < n; ++k)
            for (int idx : {v.faces[f + 1], v.faces[f + 1 + static_cast<std::size_t>(k)],
                            v.faces[f + 2 + static_cast<std::size_t>(k)]})
              points.push_back(vec(X.act(v.vertices[static_cast<std::size_t>(idx)])));
          f += 1 + static_cast<std::size_t>(n);
        }
        triangles.push_back({{"pose", pose(model::SE3::Identity())},
                             {"points", points},
                             {"color", kVolumeColor},
                             {"colors", json::array()},
                             {"indices", json::array()}});
        break;
      }
      case VolumeType::Halfspace: {
        // {z <= 0} of V: a 4 m x 4 m plate 1 cm thick under the boundary plane.
        model::SE3 plate = X;
        plate.p = X.act(Eigen::Vector3d(0, 0, -0.005));
        cubes.push_back({{"pose", pose(plate)},
                         {"size", {{"x", 4.0}, {"y", 4.0}, {"z", 0.01}}},
                         {"color", color(0.5, 0.5, 0.5, 0.4)}});
        break;
      }
    }
  }
  json points = json::array(), colors = json::array();
  for (const auto& p : pairs) {
    points.push_back({{"x", p.a[0]}, {"y", p.a[1]}, {"z", p.a[2]}});
    points.push_back({{"x", p.b[0]}, {"y", p.b[1]}, {"z", p.b[2]}});
    colors.push_back(activationColor(p.activation));
    colors.push_back(activationColor(p.activation));
  }
  json lines = json::array();
  lines.push_back({{"type", 2},  // LINE_LIST
                   {"pose", pose(model::SE3::Identity())},
                   {"thickness", 0.004},
                   {"scale_invariant", false},
                   {"points", points},
                   {"color", color(0.6, 0.6, 0.6, 1.0)},
                   {"colors", colors},
                   {"indices", json::array()}});
  auto entity = [&](const char* id) {
    return json{{"timestamp", stamp(time_ns)},
                {"frame_id", "world"},
                {"id", id},
                {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                {"frame_locked", false},
                {"metadata", json::array()},
                {"arrows", json::array()},
                {"cubes", json::array()},
                {"spheres", json::array()},
                {"cylinders", json::array()},
                {"lines", json::array()},
                {"triangles", json::array()},
                {"texts", json::array()},
                {"models", json::array()}};
  };
  json volumes = entity("volumes");
  volumes["cubes"] = cubes;
  volumes["spheres"] = spheres;
  volumes["cylinders"] = cylinders;
  volumes["triangles"] = triangles;
  // The obstacles, in a colour of their own (orange).
  json obstacle_entity = entity("obstacles");
  const json kObstacleColor = color(1.0, 0.55, 0.1, 0.5);
  for (const auto& o : obstacles) {
    using collision::ObstacleShape;
    switch (o.shape) {
      case ObstacleShape::Sphere:
        obstacle_entity["spheres"].push_back(sphere(o.oMo.p, o.radius, kObstacleColor));
        break;
      case ObstacleShape::Capsule: {
        const Eigen::Vector3d a = o.oMo.act(Eigen::Vector3d(0, 0, -o.half_length));
        const Eigen::Vector3d b = o.oMo.act(Eigen::Vector3d(0, 0, o.half_length));
        obstacle_entity["cylinders"].push_back(cylinderBetween(a, b, o.radius, kObstacleColor));
        obstacle_entity["spheres"].push_back(sphere(a, o.radius, kObstacleColor));
        obstacle_entity["spheres"].push_back(sphere(b, o.radius, kObstacleColor));
        break;
      }
      case ObstacleShape::Box:
        obstacle_entity["cubes"].push_back(
            {{"pose", pose(o.oMo)}, {"size", vec(2 * o.half_extents)}, {"color", kObstacleColor}});
        break;
      case ObstacleShape::SweptRectangle: {
        const double hx = o.half_extents.x(), hy = o.half_extents.y();
        const Eigen::Vector3d corner[4] = {
            o.oMo.act(Eigen::Vector3d(-hx, -hy, 0)), o.oMo.act(Eigen::Vector3d(hx, -hy, 0)),
            o.oMo.act(Eigen::Vector3d(hx, hy, 0)), o.oMo.act(Eigen::Vector3d(-hx, hy, 0))};
        addLozenge(corner, o.radius, kObstacleColor, obstacle_entity["cubes"],
                   obstacle_entity["cylinders"], obstacle_entity["spheres"]);
        break;
      }
    }
  }
  json pair_entity = entity("pairs");
  pair_entity["lines"] = lines;
  if (!pairs_source.empty())
    pair_entity["metadata"] = json::array({{{"key", "contact_pairs"}, {"value", pairs_source}}});
  return json{{"deletions", json::array()}, {"entities", {volumes, pair_entity, obstacle_entity}}}
      .dump();
}

}  // namespace tauguard::viz
