#pragma once
/// \file
/// Private to the loaders: reading a whole file no larger than a byte limit.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace gale::loaders::detail {

/// The message for a file past the limit: given the file's size in bytes when the file system
/// tells it before reading, or nothing when the limit was found passed while reading (a pipe).
using TooLargeMessage = std::function<std::string(std::optional<std::uintmax_t> sizeBytes)>;

/// The contents of the file at `path`, at most `maxBytes` bytes. Whatever the file is, no more
/// than one 64 KiB chunk past the limit is read. Throws SceneError with one diagnostic for
/// `path`: "cannot open the <what>", "cannot read the <what>", or tooLarge's message.
std::string readBoundedFile(const std::string& path, std::size_t maxBytes, std::string_view what,
                            const TooLargeMessage& tooLarge);

}  // namespace gale::loaders::detail
