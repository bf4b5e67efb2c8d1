/// \file
/// libFuzzer target: the YAML collision-model loader (services/collision/collision_model.hpp,
/// collision::loadCollisionYaml). Its API takes a path, so each input is written to a private
/// directory in /dev/shm (fuzz_common.hpp) beside a small SRDF (`robot.srdf`) and a
/// tetrahedron STL (`tetra.stl`) that the inputs may reference (`srdf:`, `mesh:`).
///
/// The model the YAML refers to: justin_hands.urdf if the input mentions "justin_hands",
/// else justin19.urdf (both from config/robots, loaded once).
///
/// Fine: a tauguard::ConfigError. A bug: any other exception, a crash or sanitizer report, or an
/// accepted model with non-finite geometry (placements, radii, sizes, core points, vertices,
/// bounding spheres), bad pair indices, non-finite reporting options, or - for a model of sane
/// size - a non-finite distance, point or normal between the volumes of a checked pair at q = 0.

#include <cstdint>
#include <memory>
#include <string>

#include "services/collision/collision_model.hpp"
#include "fuzz/fuzz_common.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

#ifndef TAUGUARD_SOURCE_DIR
#error "TAUGUARD_SOURCE_DIR must name the source tree (for config/robots)"
#endif

using namespace tauguard;
using tauguard::fuzz::require;

namespace {

struct Robot {
  model::Model model;
  model::Data data;
  explicit Robot(const std::string& urdf) : model(model::loadUrdfFile(urdf)), data(model) {
    model::forwardKinematics(model, data, model::VectorX::Zero(model.nv));
  }
};

struct Fixture {
  fuzz::ScratchDir dir{"collision"};
  std::unique_ptr<Robot> justin19, justin_hands;
  std::string yaml_path;
  Fixture() {
    const std::string robots = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/";
    justin19 = std::make_unique<Robot>(robots + "justin19.urdf");
    justin_hands = std::make_unique<Robot>(robots + "justin_hands.urdf");
    yaml_path = dir.file("input.collision.yaml");
    const std::string srdf =
        "<robot name=\"justin19\">\n"
        "  <disable_collisions link1=\"left_hand\" link2=\"left_arm_link_5\" reason=\"fuzz\"/>\n"
        "  <disable_collisions link1=\"head\" link2=\"torso_link_3\"/>\n"
        "</robot>\n";
    dir.write("robot.srdf", srdf.data(), srdf.size());
    // Binary STL: 80-byte header, u32 count, then per triangle normal, 3 vertices, u16 attribute.
    std::string stl(80, '\0');
    const float v[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
    const int tri[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    const std::uint32_t count = 4;
    stl.append(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : tri) {
      const float normal[3] = {0, 0, 0};
      stl.append(reinterpret_cast<const char*>(normal), 12);
      for (int k : t) stl.append(reinterpret_cast<const char*>(v[k]), 12);
      stl.append(2, '\0');
    }
    dir.write("tetra.stl", stl.data(), stl.size());
  }
};

Fixture* g_fixture = nullptr;

double magnitude(const collision::Volume& v) {
  double m = std::max({v.X_link_volume.p.cwiseAbs().maxCoeff(), v.radius, v.length,
                       v.half_extents.cwiseAbs().maxCoeff()});
  for (int i = 0; i < 4; ++i) m = std::max(m, v.core.v[i].cwiseAbs().maxCoeff());
  for (const auto& x : v.vertices) m = std::max(m, x.cwiseAbs().maxCoeff());
  return m;
}

void checkModel(const Robot& robot, const collision::CollisionModel& cm) {
  using collision::VolumeType;
  const model::Model& m = robot.model;
  const std::size_t nv = cm.volumes.size();
  require(cm.volume_body.size() == nv && cm.X_body_volume.size() == nv && cm.fcl.size() == nv,
          "per-volume vectors do not have one entry per volume");
  double biggest = 0.0;
  for (std::size_t i = 0; i < nv; ++i) {
    const collision::Volume& v = cm.volumes[i];
    const std::string w = "volume " + std::to_string(i) + " '" + v.name + "'";
    require(v.link >= 0 && v.link < static_cast<int>(m.links.size()),
            w + ": link index out of range");
    require(cm.volume_body[i] == m.links[static_cast<std::size_t>(v.link)].body,
            w + ": body is not its link's body");
    fuzz::requireAllFinite(v.X_link_volume.R, w + " origin rotation");
    fuzz::requireAllFinite(v.X_link_volume.p, w + " origin xyz");
    fuzz::requireAllFinite(cm.X_body_volume[i].R, w + " X_body_volume rotation");
    fuzz::requireAllFinite(cm.X_body_volume[i].p, w + " X_body_volume translation");
    fuzz::requireFinite(v.radius, w + " radius");
    fuzz::requireFinite(v.length, w + " length");
    fuzz::requireAllFinite(v.half_extents, w + " half extents");
    for (int k = 0; k < 4; ++k)
      fuzz::requireAllFinite(v.core.v[k], w + " core point " + std::to_string(k));
    for (const auto& x : v.vertices) fuzz::requireAllFinite(x, w + " mesh vertex");
    require(v.radius >= 0.0 && v.length >= 0.0 && (v.half_extents.array() >= 0.0).all(),
            w + ": negative size");
    if (v.type != VolumeType::Halfspace) {
      fuzz::requireAllFinite(v.bs_center, w + " bounding sphere centre");
      fuzz::requireFinite(v.bs_radius, w + " bounding sphere radius");
    }
    require(cm.fcl[i].geometry != nullptr, w + ": no FCL geometry");
    biggest = std::max(biggest, magnitude(v));
  }
  for (const auto& p : cm.pairs)
    require(p.a >= 0 && p.a < p.b && p.b < static_cast<int>(nv),
            "pair indices out of order or range");
  const auto& o = cm.options;
  fuzz::requireFinite(o.d0, "reporting.d0");
  fuzz::requireFinite(o.z2, "reporting.z2");
  fuzz::requireFinite(o.margin, "reporting.margin");
  fuzz::requireFinite(o.reportingDistance(), "reporting distance max(d0, z2) + margin");
  require(o.max_pairs >= 1 && o.max_pairs <= collision::kMaxReportedPairs,
          "max_pairs out of range");

  // Distances at q = 0 between the volumes of checked pairs (closed form, FCL for the rest).
  if (biggest > 1e6) return;  // huge sizes may overflow in products: not the loader's business
  std::vector<collision::PlacedVolume> placed(nv);
  for (std::size_t i = 0; i < nv; ++i)
    collision::placeVolume(cm.volumes[i], model::linkPlacement(m, robot.data, cm.volumes[i].link),
                           placed[i]);
  const std::size_t stride = cm.pairs.size() > 300 ? cm.pairs.size() / 300 : 1;
  for (std::size_t s = 0; s < cm.pairs.size(); s += stride) {
    const auto [a, b] = cm.pairs[s];
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    const collision::SsvResult r = collision::volumeDistance(
        cm.volumes[ia], placed[ia], cm.volumes[ib], placed[ib], &cm.fcl[ia], &cm.fcl[ib]);
    const std::string w =
        "distance of pair ('" + cm.volumes[ia].name + "', '" + cm.volumes[ib].name + "')";
    fuzz::requireFinite(r.distance, w);
    fuzz::requireAllFinite(r.x_a, w + " point a");
    fuzz::requireAllFinite(r.x_b, w + " point b");
    fuzz::requireAllFinite(r.normal, w + " normal");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static Fixture fixture;
  g_fixture = &fixture;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size, [&] {
    Fixture& f = *g_fixture;
    const std::string text(reinterpret_cast<const char*>(data), size);
    const Robot& robot =
        text.find("justin_hands") != std::string::npos ? *f.justin_hands : *f.justin19;
    f.dir.write("input.collision.yaml", data, size);
    collision::CollisionModel cm;
    const bool ok = fuzz::runExpecting<ConfigError>(
        [&] { cm = collision::loadCollisionYaml(robot.model, f.yaml_path); },
        "collision::loadCollisionYaml");
    if (ok) checkModel(robot, cm);
  });
}
