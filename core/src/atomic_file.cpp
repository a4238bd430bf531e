#include "gale/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace gale {

namespace {

constexpr const char* kPrefix = ".gale-tmp-";

std::atomic<unsigned long> gCounter{0};

[[noreturn]] void fail(const std::string& target, const std::string& why) {
  throw std::runtime_error("cannot write '" + target + "': " + why);
}

}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  const std::filesystem::path path(target_);
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..") fail(target_, "not a file name");
  const std::filesystem::path dir = path.parent_path();
  // A fresh name for each attempt; O_EXCL makes sure no existing file is ever reused, and the
  // mode 0666 lets the umask decide the permissions, as for a file the program creates directly.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string tempName = std::string(kPrefix) + std::to_string(::getpid()) + "-" +
                                 std::to_string(gCounter.fetch_add(1)) + "-" + name;
    const std::string candidate = (dir / tempName).string();
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      temp_ = candidate;
      return;
    }
    if (errno != EEXIST) fail(target_, std::strerror(errno));
  }
  fail(target_, "no free temporary name");
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

std::ostream& AtomicFile::stream() {
  if (!open_) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    open_ = true;
  }
  return out_;
}

void AtomicFile::commit() {
  if (committed_) return;
  if (removed_) fail(target_, "the temporary was discarded");
  if (open_) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok || out_.fail()) {
      discard();
      fail(target_, "writing the temporary '" + temp_ + "' failed");
    }
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    discard();
    fail(target_, "renaming '" + temp_ + "' failed: " + why);
  }
  committed_ = true;
}

void AtomicFile::discard() noexcept {
  if (removed_ || committed_) return;
  if (open_) out_.close();
  ::unlink(temp_.c_str());
  removed_ = true;
}

void writeFileAtomically(const std::string& target,
                         const std::function<void(const std::string& tempPath)>& write) {
  AtomicFile file(target);
  write(file.tempPath());
  file.commit();
}

bool isAtomicTemporary(const std::string& name) { return name.rfind(kPrefix, 0) == 0; }

}  // namespace gale
