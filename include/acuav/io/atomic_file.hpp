/// \file atomic_file.hpp
/// \brief AtomicFile: write an output file so that a failed or interrupted write never leaves a
///        truncated file behind and never destroys the previous one. Needs the standard library
///        only (no Eigen, no JSON).
///
/// The content goes to a temporary file "<path>.tmp.<pid>.<n>" next to the destination (the same
/// directory, so the same file system; <n> counts the temporary files of the process and the
/// file is created exclusively, so no two writers share one, in one process or in two);
/// commit() flushes it, checks the stream, fsyncs it, renames it over <path>, which the
/// operating system does atomically, and fsyncs the directory:
/// a reader sees either the old file or the complete new one, and after a power loss the
/// destination is either the old file or the complete new one too (POSIX; on Windows only the
/// rename is done). Without commit() (an exception, an early return) the destructor
/// removes the temporary file and the previous <path>, if any, is left as it was.
///
/// \code
///   acuav::io::AtomicFile out("results/traj.csv");   // throws if it cannot be written
///   out.stream() << "t,x\n" << ...;
///   out.commit();                                    // throws if a write failed
/// \endcode
///
/// Special cases:
///  - `path` is a symbolic link: the file it points to is replaced; the link stays.
///  - `path` exists and is not a regular file (/dev/null, /dev/stdout, a FIFO): it is written
///    directly, without a temporary file (renaming over a device would replace the device).
///  - Two AtomicFile objects that write the same path at the same time each have their own
///    temporary file; the last commit() wins. (A caller that writes several outputs should refuse
///    two that name one file before opening them: the CLI does, src/cli/common.hpp.)
///
/// Errors (each message names the path and, where the system gave one, strerror(errno)):
///  - InvalidInputError from the constructor: an empty path, a directory, or a path whose
///    temporary file cannot be created (a missing directory, no permission, a read-only file
///    system, /proc). The CLI treats these as bad input (exit 2).
///  - IoError from commit(): a write that failed (disk full, I/O error) or a rename
///    that failed. The previous file is intact and the temporary file is removed.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <streambuf>
#include <stdexcept>
#include <string>
#include <system_error>

#if defined(_WIN32)
#include <process.h>
#else
#include <fcntl.h>
#include <unistd.h>
#endif

#include "acuav/errors.hpp"

namespace acuav::io {

/// An output file written to a temporary file and renamed on commit() (see the file comment).
class AtomicFile {
 public:
  /// Opens "<path>.tmp.<pid>.<n>" for writing (binary, truncated).
  /// \throws InvalidInputError naming the path: empty, a directory, or not writable.
  explicit AtomicFile(const std::string& path) : path_(path) {
    namespace fs = std::filesystem;
    if (path.empty()) throw InvalidInputError("output file: expected a file name, got an empty string");
    std::error_code ec;
    if (fs::is_directory(path, ec))
      throw InvalidInputError("output file '" + path + "': is a directory; expected a file name");
    if (fs::is_symlink(path, ec)) {
      const fs::path target = fs::weakly_canonical(path, ec);
      if (!ec) target_ = target.string();
    }
    if (target_.empty()) target_ = path;
    const fs::file_status st = fs::status(target_, ec);
    direct_ = !ec && fs::exists(st) && !fs::is_regular_file(st);  // /dev/null, a FIFO, ...
    tmp_ = direct_ ? target_ : reserveTemporary(target_);
    if (tmp_.empty())
      throw InvalidInputError("output file '" + path + "': cannot create a temporary file beside it "
                                  "(1000 names '" + target_ + ".tmp.*' exist)");
    errno = 0;
    if (!buf_.open(tmp_, std::ios::out | std::ios::binary | std::ios::trunc)) {
      const int err = errno;
      if (!direct_) fs::remove(tmp_, ec);  // reserved by reserveTemporary(), if it could be
      throw InvalidInputError("output file '" + path + "': cannot write " +
                                  (direct_ ? std::string("it") : "the temporary file '" + tmp_ + "'") +
                                  ": " + (err ? std::strerror(err) : "cannot open"));
    }
  }

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Removes the temporary file unless commit() succeeded; never throws.
  ~AtomicFile() {
    if (committed_) return;
    buf_.close();
    if (!direct_) {
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }

  /// The stream to write the content to.
  std::ostream& stream() { return os_; }

  /// The destination as given.
  const std::string& path() const { return path_; }
  /// Where the content goes until commit() (the destination itself for a non-regular file).
  const std::string& temporaryPath() const { return tmp_; }
  bool committed() const { return committed_; }

  /// For a run that failed part-way: keeps what was written so far as "<path>.partial" (renamed
  /// from the temporary file; the destination is not touched) and returns that name, or "" when
  /// nothing can be kept (a non-regular destination, a failed rename). Never throws.
  std::string keepPartial() noexcept {
    if (committed_ || direct_) return "";
    try {
      os_.flush();
      buf_.close();
      std::string partial = target_ + ".partial";
      std::error_code ec;
      std::filesystem::rename(tmp_, partial, ec);
      if (ec) return "";
      committed_ = true;  // nothing left for the destructor to remove
      return partial;
    } catch (...) {
      return "";
    }
  }

  /// Flushes, checks that every write succeeded, closes and renames the temporary file over the
  /// destination (keeping the permission bits of a file it replaces). Calling it twice is a no-op.
  /// \throws IoError naming the path if a write, the close or the rename failed; the
  ///         previous file is then intact and the destructor removes the temporary file.
  void commit() {
    namespace fs = std::filesystem;
    if (committed_) return;
    os_.flush();
    const bool written = static_cast<bool>(os_);
    const bool closed = buf_.close() != nullptr;
    if (!written || !closed) {
      const int err = buf_.error();
      throw IoError("output file '" + path_ + "': writing '" + tmp_ + "' failed: " +
                               (err ? std::strerror(err) : "stream error (disk full?)") +
                               (direct_ ? "" : "; the previous file, if any, is left as it was"));
    }
    if (!direct_) {
      if (const int err = syncPath(tmp_, false))  // the data on disk before the rename
        throw IoError("output file '" + path_ + "': fsync of '" + tmp_ +
                                 "' failed: " + std::strerror(err) +
                                 "; the previous file, if any, is left as it was");
      std::error_code ec;
      const fs::file_status old = fs::status(target_, ec);
      if (!ec && fs::is_regular_file(old)) fs::permissions(tmp_, old.permissions(), ec);
      fs::rename(tmp_, target_, ec);
      if (ec)
        throw IoError("output file '" + path_ + "': cannot rename '" + tmp_ + "' to '" +
                                 target_ + "': " + ec.message() +
                                 "; the previous file, if any, is left as it was");
      committed_ = true;
      // The rename on disk: fsync the directory. Some file systems cannot sync a directory
      // (EINVAL); only an I/O error is reported.
      fs::path dir = fs::path(target_).parent_path();
      if (dir.empty()) dir = ".";
      if (syncPath(dir.string(), true) == EIO)
        throw IoError("output file '" + path_ + "': written, but fsync of the directory '" +
                                 dir.string() + "' failed: " + std::strerror(EIO));
    }
    committed_ = true;
  }

 private:
  /// fsync(2) of a file or directory; 0 or the errno of the failure (always 0 on Windows).
  static int syncPath(const std::string& p, bool directory) {
#if defined(_WIN32)
    (void)p;
    (void)directory;
    return 0;
#else
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
    if (fd < 0) return errno;
    int err = 0;
    if (::fsync(fd) != 0) err = errno;
    ::close(fd);
    return err;
#endif
  }

  /// A temporary name "<target>.tmp.<pid>.<n>" that no other writer has: <n> is this process's
  /// count of names handed out, and on POSIX the file is created with O_EXCL (a name that exists,
  /// e.g. left by a killed process of the same pid, is skipped). When the file cannot be created
  /// at all (a missing directory), the name is returned and the caller's open reports why; ""
  /// when 1000 names in a row exist.
  static std::string reserveTemporary(const std::string& target) {
    static std::atomic<unsigned long> count{0};  // one per program: an inline function's static
    const std::string prefix = target + ".tmp." + std::to_string(processId()) + ".";
    std::string name = prefix + std::to_string(count.fetch_add(1) + 1);
#if !defined(_WIN32)
    for (int attempt = 0; attempt < 1000; ++attempt, name = prefix + std::to_string(count.fetch_add(1) + 1)) {
      const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        break;
      }
      if (errno != EEXIST) break;
      if (attempt == 999) return "";
    }
#endif
    return name;
  }

  static long processId() {
#if defined(_WIN32)
    return static_cast<long>(_getpid());
#else
    return static_cast<long>(::getpid());
#endif
  }

  std::string path_;    ///< as given
  std::string target_;  ///< the file replaced: path_, or the target of a symbolic link
  std::string tmp_;     ///< "<target>.tmp.<pid>.<n>", or target_ when direct_
  /// A filebuf that remembers errno of its first failed write (a later call may change errno).
  class Buffer : public std::filebuf {
   public:
    int error() const { return err_; }

   protected:
    int_type overflow(int_type c) override {
      errno = 0;
      const int_type r = std::filebuf::overflow(c);
      if (traits_type::eq_int_type(r, traits_type::eof())) remember();
      return r;
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
      errno = 0;
      const std::streamsize r = std::filebuf::xsputn(s, n);
      if (r < n) remember();
      return r;
    }
    int sync() override {
      errno = 0;
      const int r = std::filebuf::sync();
      if (r != 0) remember();
      return r;
    }

   private:
    void remember() {
      if (!err_) err_ = errno;
    }
    int err_ = 0;
  };

  Buffer buf_;
  std::ostream os_{&buf_};
  bool direct_ = false;  ///< the destination is not a regular file: written in place
  bool committed_ = false;
};

}  // namespace acuav::io
