#include "bounded_file.h"

#include <array>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "gale/loaders/scene_loader.h"

namespace gale::loaders::detail {

std::string readBoundedFile(const std::string& path, std::size_t maxBytes, std::string_view what,
                            const TooLargeMessage& tooLarge) {
  const auto fail = [&path](std::string message) {
    return SceneError({{path, 0, std::move(message)}});
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > maxBytes) throw fail(tooLarge(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot open the " + std::string(what));
  // Read no more than one chunk past the limit, whatever the file is (a pipe has no size).
  std::string text;
  std::array<char, 1 << 16> chunk;
  while (text.size() <= maxBytes) {
    in.read(chunk.data(), chunk.size());
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  if (in.bad()) throw fail("cannot read the " + std::string(what));
  if (text.size() > maxBytes) throw fail(tooLarge(std::nullopt));
  return text;
}

}  // namespace gale::loaders::detail
