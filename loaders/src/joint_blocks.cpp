#include "joint_blocks.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

namespace gale::loaders::detail {

const std::vector<std::string_view>& hingeJointKeys() {
  static const std::vector<std::string_view> kKeys = {
      "Name", "RigidBody1", "RigidBody2", "WorldLocation", "WorldAxis", "LowerLimit", "UpperLimit"};
  return kKeys;
}

const std::vector<std::string_view>& fixedJointKeys() {
  static const std::vector<std::string_view> kKeys = {"Name", "RigidBody1", "RigidBody2"};
  return kKeys;
}

const std::vector<std::string_view>& ballAndSocketJointKeys() {
  static const std::vector<std::string_view> kKeys = {"Name", "RigidBody1", "RigidBody2",
                                                      "WorldLocation"};
  return kKeys;
}

namespace {

// Builds one joint block at a time; holds the body names for suggestions, made once.
class JointBuilder {
 public:
  explicit JointBuilder(SceneBuild& state) : build_(state), v_(state.values) {}

  void build(const Block& b) {
    const std::string type(b.schema->name);
    JointSpec joint;
    joint.sourceLine = b.line;
    joint.type = b.schema->kind == BlockKind::HingeJoint   ? JointType::Hinge
                 : b.schema->kind == BlockKind::FixedJoint ? JointType::Fixed
                                                           : JointType::BallAndSocket;
    if (const Entry* e = Values::entry(b, "Name"); e && v_.nameFits(b, *e)) joint.name = e->value;
    const auto body1 = bodyRef(b, "RigidBody1", true);
    const auto body2 = bodyRef(b, "RigidBody2", false);
    bool ok = body1 && !(Values::entry(b, "RigidBody2") && !body2);
    if (joint.type != JointType::Fixed) {
      const auto location = v_.requiredVec3(b, "WorldLocation");
      ok = ok && location;
      if (location) joint.anchor = *location;
    }
    if (joint.type == JointType::Hinge) ok = readHinge(b, joint) && ok;
    if (!ok) return;
    if (body2 && *body1 == *body2) {
      v_.error(Values::entry(b, "RigidBody2")->line, type + ": RigidBody1 and RigidBody2 are the same body");
      return;
    }
    const std::vector<BodySpec>& bodies = build_.scene.bodies;
    if (bodies[*body1].isStatic && (!body2 || bodies[*body2].isStatic)) {
      v_.error(b.line, type + ": needs at least one non-static body");
      return;
    }
    joint.body1 = *body1;
    joint.body2 = body2;
    build_.scene.joints.push_back(joint);
  }

 private:
  // The index of the body named by `key`; reported when missing (if `required`) or unknown.
  std::optional<std::size_t> bodyRef(const Block& b, std::string_view key, bool required) {
    const Entry* e = Values::entry(b, key);
    if (!e) {
      if (required) v_.missing(b, key);
      return std::nullopt;
    }
    const auto it = build_.bodyNames.find(e->value);
    if (it != build_.bodyNames.end()) return it->second.index;
    // The list of names is made once, and only while errors are still being listed.
    std::string hint;
    Diagnostics& d = v_.diagnostics();
    if (d.listing()) {
      if (bodyNameList_.empty())
        for (const BodySpec& body : build_.scene.bodies) bodyNameList_.push_back(body.name);
      hint = suggestion(e->value, bodyNameList_, d.suggestionBudget);
    }
    v_.error(e->line, Values::where(b, key) + ": no body named '" + shown(e->value) + "'" + hint);
    return std::nullopt;
  }

  // The hinge's axis and limits; false when they are unusable.
  bool readHinge(const Block& b, JointSpec& joint) {
    const std::string type(b.schema->name);
    bool ok = true;
    const auto a = v_.requiredVec3(b, "WorldAxis");
    if (a && !(a->norm() > 1e-12)) {
      v_.error(Values::entry(b, "WorldAxis")->line, type + " WorldAxis: must not be zero");
      ok = false;
    } else if (a && !std::isfinite(a->norm())) {
      v_.error(Values::entry(b, "WorldAxis")->line, type + " WorldAxis: components too large to normalise");
      ok = false;
    } else if (a) {
      joint.axis = unitLength(*a);
    }
    ok = ok && a;
    const auto lower = v_.getNumber(b, "LowerLimit"), upper = v_.getNumber(b, "UpperLimit");
    if (lower.has_value() != upper.has_value()) {
      v_.error(b.line, type + ": give both LowerLimit and UpperLimit, or neither");
      return false;
    }
    if (!lower) return ok;
    if (*lower < -180.0 || *upper > 180.0 || *lower > *upper) {
      v_.error(Values::entry(b, "LowerLimit")->line,
               type + " LowerLimit: limits must satisfy -180 <= LowerLimit <= UpperLimit <= 180 "
                      "degrees");
      ok = false;
    }
    // The file gives RigidBody1's angle relative to RigidBody2 (or the world); the backend
    // measures RigidBody2 relative to RigidBody1, the opposite sign.
    const double deg = std::numbers::pi / 180.0;
    joint.limits = HingeLimits{-*upper * deg, -*lower * deg};
    return ok;
  }

  SceneBuild& build_;
  Values& v_;
  std::vector<std::string_view> bodyNameList_;  // of build_.scene.bodies, for suggestions
};

}  // namespace

void buildJoints(SceneBuild& build, const std::vector<Block>& blocks) {
  JointBuilder builder(build);
  for (const Block& b : blocks) {
    const BlockKind k = b.schema->kind;
    if (k == BlockKind::BallAndSocketJoint || k == BlockKind::HingeJoint || k == BlockKind::FixedJoint)
      builder.build(b);
  }
}

}  // namespace gale::loaders::detail
