// What the replayed page (view_page.cpp) and the live one (live_view.cpp) share: the arm drawn
// (its chain, each body's visuals, the meta that describes them) and the page put together
// around the meta, the frames and the viewer's bundle.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "body_geometry.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"

namespace jb::view {

using Json = nlohmann::ordered_json;

struct ArmScene {
  std::filesystem::path model;
  Chain chain;
  std::vector<BodyGeometry> bodies;  ///< the base and one per joint
  std::vector<std::string> notes;    ///< what is drawn otherwise than the model says
};

/// The robot of `model` between `base` and `tip`, with its URDF's visuals (a DH table: none).
Result<ArmScene> load_arm_scene(const std::filesystem::path& model, const std::string& base,
                                const std::string& tip);

/// The meta's part that describes the arm: robot, model, dof, bodies (visuals, joints),
/// tip_capsule_end.
Json arm_meta(const ArmScene& arm);

/// Every body's pose for the joint values `q` (the base first, at the identity), seven floats
/// each: x y z, then the quaternion x y z w. `poses` is scratch of chain.size() poses.
void body_poses(const Chain& chain, std::span<const double> q, std::span<Pose> poses, float* out);

std::string base64(const void* data, std::size_t size);

/// The page: the meta as JSON, the frames as base64 float32, the viewer's bundle.
std::string page_html(const std::string& title, const Json& meta, const std::string& frames_base64,
                      const std::string& bundle);

/// The viewer's bundle's text; an error says how to build it.
Result<std::string> read_bundle();

}  // namespace jb::view
