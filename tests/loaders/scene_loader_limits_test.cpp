// The loader's limits on input and its behaviour on pathological text: every case must end in a
// SceneError naming the problem (or a scene that keeps the loader's promises), never a crash, a
// hang or memory out of proportion to the input. Also runs the fuzz target's property on every
// seed of the fuzz corpus.

#include <sys/mman.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../fuzz/scene_fuzz_check.h"
#include "gale/loaders/scene_loader.h"

namespace gale {
namespace {

// The errors of loading `text`; fails the test if it loads.
std::vector<SceneDiagnostic> errorsOf(std::string_view text) {
  try {
    parseScene(text, "t.scene");
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    return e.errors();
  }
  return {};
}

// True when one of the errors of loading `text` starts with `expected` (as `file:line: text`).
::testing::AssertionResult rejectedWith(std::string_view text, const std::string& expected) {
  std::string all;
  for (const SceneDiagnostic& d : errorsOf(text)) {
    if (d.str().rfind(expected, 0) == 0) return ::testing::AssertionSuccess();
    all += d.str().substr(0, 300) + "\n";
  }
  return ::testing::AssertionFailure() << "expected: " << expected << "\ngot:\n" << all;
}

// The fuzz property. No input here may take long: a hang or a blow-up shows as the test
// exceeding its ctest timeout (300 s), not as a wall-time assertion.
void expectPropertyQuickly(std::string_view text) { EXPECT_EQ(fuzz::checkSceneText(text), ""); }

const char* kSphere = "Sphere\nName: A\nRadius: 1\nMass: 1\n";

TEST(SceneFuzzProperty, HoldsOnEverySeed) {
  int n = 0;
  for (const char* dir : {"/scenes", "/tests/loaders/bad"}) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(GALE_SOURCE_DIR) + dir)) {
      if (e.path().extension() != ".scene") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(fuzz::checkSceneText(text), "") << e.path();
      ++n;
    }
  }
  EXPECT_GE(n, 40);
}

TEST(SceneLimits, TextLargerThanTheLimitIsRejectedUnread) {
  // Untouched anonymous pages cost nothing: the loader must not read them.
  const std::size_t size = kMaxSceneBytes + 1;
  void* p = mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  EXPECT_TRUE(rejectedWith(std::string_view(static_cast<const char*>(p), size),
                           "t.scene: the scene is " + std::to_string(size) +
                               " bytes, more than the limit of " + std::to_string(kMaxSceneBytes)));
  munmap(p, size);
}

TEST(SceneLimits, FileLargerThanTheLimitIsRejectedUnread) {
  const std::string path = std::string(GALE_BINARY_DIR) + "/scene_limits_huge.scene";
  std::ofstream(path).put('#');
  std::filesystem::resize_file(path, kMaxSceneBytes + 1);  // sparse: no disk used
  try {
    loadSceneFile(path);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.errors().at(0).str().rfind(path + ": the scene is " +
                                               std::to_string(kMaxSceneBytes + 1) + " bytes",
                                           0),
              0u)
        << e.what();
  }
  std::filesystem::remove(path);
}

TEST(SceneLimits, TokensLongerThanTheLimit) {
  const std::string longWord(kMaxSceneTokenLength + 1, 'x');
  const std::string limit = "more than the limit of " + std::to_string(kMaxSceneTokenLength);
  EXPECT_TRUE(rejectedWith(longWord + "\n", "t.scene:1: the block name is 4097 characters long, " + limit));
  EXPECT_TRUE(rejectedWith("Sphere\n" + longWord + ": 1\n", "t.scene:2: the key is 4097 characters long, " + limit));
  EXPECT_TRUE(rejectedWith(std::string(kSphere) + "Position: " + longWord + "\n",
                           "t.scene:5: Sphere Position: the value is 4097 characters long, " + limit));
  // At the limit a value is read: 4096 characters of a number are still the number.
  const std::string longOne = std::string(kMaxSceneTokenLength - 1, '0') + "1";
  const Scene s = parseScene("Sphere\nName: A\nRadius: " + longOne + "\nMass: 1\n").scene;
  EXPECT_EQ(s.bodies.at(0).shape.radius, 1.0);
}

TEST(SceneLimits, NamesLongerThanTheLimit) {
  const std::string name(kMaxSceneNameLength + 1, 'n');
  EXPECT_TRUE(rejectedWith("Sphere\nName: " + name + "\nRadius: 1\nMass: 1\n",
                           "t.scene:2: Sphere Name: '" + name.substr(0, 60) + "... (257 characters)' "
                           "is longer than the limit of 256 characters"));
  expectPropertyQuickly("Sphere\nName: " + std::string(kMaxSceneNameLength, 'n') + "\nRadius: 1\nMass: 1\n");
  // An Emitter's Name leaves room for the copies' suffix `_999999`; the longest loads and writes back.
  const std::string emitter = "\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (3, 1, 1)\nSpacing: (3, 0, 0)\n";
  EXPECT_TRUE(rejectedWith("Emitter\nName: " + std::string(kMaxSceneNameLength - 6, 'n') + emitter,
                           "t.scene:2: Emitter Name: '"));
  expectPropertyQuickly("Emitter\nName: " + std::string(kMaxSceneNameLength - 7, 'n') + emitter);
  EXPECT_EQ(parseScene("Emitter\nName: " + std::string(kMaxSceneNameLength - 7, 'n') + emitter)
                .scene.bodies.at(2).name.size(),
            kMaxSceneNameLength - 5);
}

TEST(SceneLimits, BodiesOfEmittersAndBlocksTogether) {
  // A huge grid is refused from its GridSize alone, before any copy is made.
  EXPECT_TRUE(rejectedWith(
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (1000000, 1000000, 1000000)\n"
      "Spacing: (1, 1, 1)\n",
      "t.scene:6: Emitter GridSize: 1000000 x 1000000 x 1000000 bodies, more than the limit of "
      "1000000 bodies in a scene"));
  EXPECT_TRUE(rejectedWith(
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (1e300, 1, 1)\nSpacing: (1, 1, 1)\n",
      "t.scene:6: Emitter GridSize: (1e300, 1, 1) is more than the limit of 1000000 bodies in a scene"));
  EXPECT_TRUE(rejectedWith(
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nPattern: Random\nCount: 1e300\n"
      "Extent: (1, 1, 1)\n",
      "t.scene:7: Emitter Count: must be a whole number in [1, 1000000]"));
  // One emitter at the limit plus one more body, even one given later in the file.
  EXPECT_TRUE(rejectedWith(
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nPattern: Random\nCount: 1000000\n"
      "Extent: (1, 1, 1)\n\n" + std::string(kSphere),
      "t.scene:7: Emitter: 1000000 bodies and the scene's other 1 are more than the limit of "
      "1000000 bodies in a scene"));
  // Two emitters that fit alone but not together: the second is refused before its copies.
  EXPECT_TRUE(rejectedWith(
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (2, 1, 1)\nSpacing: (1, 1, 1)\n\n"
      "Emitter\nName: F\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (1000, 1000, 1)\nSpacing: (1, 1, 1)\n",
      "t.scene:14: Emitter: 1000000 bodies and the scene's other 2 are more than the limit of "
      "1000000 bodies in a scene"));
}

TEST(SceneLimits, BodyJointAndGustBlocks) {
  std::string bodies;
  for (std::size_t i = 0; i <= kMaxSceneBodies; ++i) bodies += "Box\n";
  EXPECT_TRUE(rejectedWith(bodies, "t.scene:1000001: too many bodies (the limit is 1000000 in a scene)"));
  std::string joints;
  for (std::size_t i = 0; i <= kMaxSceneJoints; ++i) joints += "FixedJoint\n";
  EXPECT_TRUE(rejectedWith(joints, "t.scene:1000001: too many joints (the limit is 1000000 in a scene)"));
  std::string gusts;
  for (std::size_t i = 0; i <= kMaxSceneGusts; ++i) gusts += "Gust\nAmplitude: (1, 0, 0)\n";
  EXPECT_TRUE(rejectedWith(gusts, "t.scene:20001: too many Gust blocks (the limit is 10000 in a scene)"));
}

TEST(SceneLimits, ErrorsAreCappedAndSummarised) {
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "Bxo\n";
  const auto errors = errorsOf(text);
  ASSERT_EQ(errors.size(), kMaxSceneErrors + 1);
  EXPECT_EQ(errors[0].str(), "t.scene:1: unknown block 'Bxo' (did you mean 'Box'?)");
  EXPECT_EQ(errors.back().str(), "t.scene: more than 100 errors; only the first 100 are listed");
}

TEST(ScenePathological, TenMegabyteLines) {
  const std::string huge(10 << 20, 'B');
  expectPropertyQuickly(huge);
  expectPropertyQuickly("Sphere\nName: " + huge + "\n");
  expectPropertyQuickly(huge + ": 1\n");
  expectPropertyQuickly("# " + huge + "\n" + kSphere);  // a long comment is fine
  EXPECT_TRUE(parseScene("# " + huge + "\n" + kSphere).warnings.empty());
  // A huge vector value: rejected by length, not split into millions of components.
  std::string commas = "(";
  for (int i = 0; i < (1 << 20); ++i) commas += "1,";
  expectPropertyQuickly(std::string(kSphere) + "Position: " + commas + "1)\n");
}

TEST(ScenePathological, BinaryGarbageAndControlCharacters) {
  using namespace std::string_literals;
  std::uint64_t x = 42;
  std::string garbage;
  for (int i = 0; i < (4 << 20); ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    garbage += static_cast<char>(x >> 56);
  }
  expectPropertyQuickly(garbage);
  EXPECT_LE(errorsOf(garbage).size(), kMaxSceneErrors + 1);
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\0B\nRadius: 1\nMass: 1\n"s,
                           "t.scene:2: control character 0x00 (NUL) at column 8: a scene file is text"));
  EXPECT_TRUE(rejectedWith("Sphere\rName: A\rRadius: 1\r",
                           "t.scene:1: control character 0x0d (carriage return) at column 7"));
  EXPECT_TRUE(rejectedWith(std::string(2000, '\0'), "t.scene:1: control character 0x00 (NUL) at column 1"));
  // CRLF line ends, tabs and a UTF-8 byte order mark are fine.
  const Scene s = parseScene("\xEF\xBB\xBFSphere\r\nName:\tA\r\nRadius: 1\r\nMass: 1\r\n").scene;
  EXPECT_EQ(s.bodies.at(0).name, "A");
}

TEST(ScenePathological, ExtremeNumbers) {
  const std::string s = kSphere;
  EXPECT_TRUE(rejectedWith(s + "Position: (1e999, 0, 0)\n",
                           "t.scene:5: Sphere Position: '1e999' is too large for a double-precision number"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: -1e999\nMass: 1\n",
                           "t.scene:3: Sphere Radius: '-1e999' is too large for a double-precision number"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1e-999\nMass: 1\n",
                           "t.scene:3: Sphere Radius: '1e-999' is too small for a double-precision number"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: -0\nMass: 1\n", "t.scene:3: Sphere Radius: must be > 0, got -0"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1\nMass: nan(123)\n", "t.scene:4: Sphere Mass: value must be finite"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1\nMass: 0x10\n", "t.scene:4: Sphere Mass: '0x10' is not a number"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1\nMass: +1\n", "t.scene:4: Sphere Mass: '+1' is not a number"));
  // -0 where zero is fine; a subnormal is a number.
  const Scene ok = parseScene(s + "Position: (-0, 4.9e-324, 0)\n").scene;
  EXPECT_EQ(ok.bodies.at(0).position.y(), 4.9e-324);
  // Finite numbers whose products are not: the mass and inertia are checked, and so is the length
  // of a rotation, a hinge axis and a camera's view.
  EXPECT_TRUE(rejectedWith("Box\nName: B\nWidth: 1e200\nLength: 1e200\nHeight: 1e200\nDensity: 1\n",
                           "t.scene:1: Box: the mass from these sizes and Density is not a finite number > 0"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1e-200\nMass: 1\n",
                           "t.scene:1: Sphere: the inertia from these sizes and Mass is not a finite number > 0"));
  EXPECT_TRUE(rejectedWith("Sphere\nName: A\nRadius: 1e300\nStatic: true\n",
                           "t.scene:1: Sphere: the inertia from these sizes"));
  EXPECT_TRUE(rejectedWith(s + "Rotation: (1e300, 1e300, 0, 0)\n",
                           "t.scene:5: Sphere Rotation: components too large to normalise"));
  EXPECT_TRUE(rejectedWith(s + "HingeJoint\nRigidBody1: A\nWorldLocation: (0, 0, 0)\nWorldAxis: (1e300, 1e300, 0)\n",
                           "t.scene:8: HingeJoint WorldAxis: components too large to normalise"));
  EXPECT_TRUE(rejectedWith("Camera\nEye: (1e308, 0, 0)\nTarget: (-1e308, 0, 0)\n",
                           "t.scene:1: Camera: Eye and Target are too far apart"));
  EXPECT_TRUE(rejectedWith("Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (3, 1, 1)\n"
                           "Spacing: (1e308, 0, 0)\n",
                           "t.scene:1: Emitter: the position of E_2 overflows"));
}

TEST(ScenePathological, ManyBadJointReferencesInABigSceneStayLinear) {
  // Joints are resolved by name through a map, and suggestions draw on a bounded budget: 50 000
  // bodies and as many joints naming missing bodies must not take O(bodies x joints) (that would
  // run past the test's ctest timeout; the test itself asserts no wall time).
  std::string text =
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (1000, 50, 1)\nSpacing: (3, 3, 0)\n";
  for (int i = 0; i < 50000; ++i) text += "\nFixedJoint\nRigidBody1: E_" + std::to_string(i) + "x\n";
  EXPECT_TRUE(rejectedWith(text, "t.scene:10: FixedJoint RigidBody1: no body named 'E_0x'"));
  // And valid references to them resolve.
  std::string good =
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (1000, 50, 1)\nSpacing: (3, 3, 0)\n";
  for (int i = 1; i < 50000; ++i)
    good += "\nFixedJoint\nRigidBody1: E_" + std::to_string(i) + "\nRigidBody2: E_" + std::to_string(i - 1) + "\n";
  const Scene s = parseScene(good).scene;
  ASSERT_EQ(s.joints.size(), 49999u);
  EXPECT_EQ(s.joints.back().body1, 49999u);
  EXPECT_EQ(*s.joints.back().body2, 49998u);
}

}  // namespace
}  // namespace gale

namespace gale {
namespace {

TEST(SceneLimits, CallersMayLowerButNotRaiseThem) {
  SceneLimits low;
  low.bodies = 3;
  low.bytes = 100;
  const std::string emitter =
      "Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nGridSize: (2, 2, 1)\nSpacing: (3, 3, 0)\n";
  try {
    parseScene(emitter, "t.scene", low);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.errors().at(0).str(),
              "t.scene:6: Emitter GridSize: 2 x 2 x 1 bodies, more than the limit of 3 bodies in a scene");
  }
  EXPECT_THROW(parseScene(std::string(101, '#'), "t.scene", low), SceneError);
  EXPECT_EQ(parseScene(emitter).scene.bodies.size(), 4u);
  SceneLimits high;
  high.bodies = 10 * kMaxSceneBodies;
  try {
    parseScene("Emitter\nName: E\nShape: Sphere\nRadius: 1\nMass: 1\nPattern: Random\nCount: 1000001\n"
               "Extent: (1, 1, 1)\n",
               "t.scene", high);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.errors().at(0).str(), "t.scene:7: Emitter Count: must be a whole number in [1, 1000000]");
  }
}

}  // namespace
}  // namespace gale

namespace gale {
namespace {

// Found by the fuzz target on scenes/frisbee.scene: a rotation of unit length to rounding was
// normalised again on load, moving it by an ulp, so an exported scene read back differently.
TEST(SceneFuzzRegression, AUnitRotationIsKeptAsWritten) {
  const Scene s = parseScene("Sphere\nName: A\nRadius: 1\nMass: 1\n"
                             "Rotation: (0.9990482209902031, 0, -0.04361940091645235, 0)\n")
                      .scene;
  EXPECT_EQ(s.bodies.at(0).orientation.w(), 0.9990482209902031);
  EXPECT_EQ(s.bodies.at(0).orientation.y(), -0.04361940091645235);
  const Scene h = parseScene("Sphere\nName: A\nRadius: 1\nMass: 1\nHingeJoint\nRigidBody1: A\n"
                             "WorldLocation: (0, 0, 0)\nWorldAxis: (0.6, 0.8, 0)\n")
                      .scene;
  EXPECT_EQ(h.joints.at(0).axis, Vec3(0.6, 0.8, 0));
}

}  // namespace
}  // namespace gale
