// libFuzzer target for the scene loader: every input must keep the property of
// scene_fuzz_check.h; a broken property aborts, and so does any sanitizer report.
// Built by scripts/fuzz (clang, -fsanitize=fuzzer,address,undefined).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "scene_fuzz_check.h"

// A lower body limit than the loader's: an Emitter of a million bodies is valid input but takes
// seconds under the sanitizers; the limit's code paths are the same at 2000.
constexpr std::size_t kFuzzBodies = 2000;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gale::SceneLimits limits;
  limits.bodies = kFuzzBodies;
  const std::string problem = gale::fuzz::checkSceneText(
      std::string_view(reinterpret_cast<const char*>(data), size), limits);
  if (!problem.empty()) {
    std::fprintf(stderr, "scene loader property broken: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
