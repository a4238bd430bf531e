#pragma once
/// \file
/// Output files that appear whole or not at all.
///
/// An AtomicFile writes to a temporary file in the target's directory and renames it onto the
/// target on commit(); rename(2) within one file system replaces the target in one step, so a
/// reader sees either the old file or the complete new one, never a half-written one. Until the
/// rename an existing target is left untouched. An AtomicFile destroyed without commit() (an
/// error, an exception, an interrupted run) removes its temporary. The guarantee covers the
/// program failing or being stopped; it does not cover the machine losing power (no fsync).

#include <fstream>
#include <functional>
#include <ostream>
#include <string>

namespace gale {

class AtomicFile {
 public:
  /// Creates the temporary file `DIR/.gale-tmp-PID-N-NAME` for target `DIR/NAME` (same name at
  /// the end, so a program that reads the kind of file from its extension still can). Throws
  /// std::runtime_error with the reason when it cannot be created.
  explicit AtomicFile(std::string target);
  /// Removes the temporary unless committed.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The path the file will have after commit().
  const std::string& target() const { return target_; }
  /// The temporary's path, for writers that open a path themselves (they truncate it).
  const std::string& tempPath() const { return temp_; }
  /// A stream on the temporary (opened on the first call; binary mode).
  std::ostream& stream();

  /// Flushes and closes the stream (if opened), then renames the temporary onto the target.
  /// Throws std::runtime_error naming the target when writing or renaming failed; the
  /// temporary is then removed and the target left as it was.
  void commit();
  /// Removes the temporary now; the target is left as it was.
  void discard() noexcept;
  bool committed() const { return committed_; }

 private:
  std::string target_;
  std::string temp_;
  std::ofstream out_;
  bool open_ = false;
  bool committed_ = false;
  bool removed_ = false;
};

/// Writes `target` atomically: calls `write` with the temporary's path, then commits. When
/// `write` throws, the temporary is removed and the exception passes on.
void writeFileAtomically(const std::string& target,
                         const std::function<void(const std::string& tempPath)>& write);

/// True when `name` (a file name without directory) is an AtomicFile temporary.
bool isAtomicTemporary(const std::string& name);

}  // namespace gale
