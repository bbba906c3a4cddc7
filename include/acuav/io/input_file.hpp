/// \file input_file.hpp
/// \brief The checks every reader of an input file makes before it reads (parameter and scenario
///        files, the trajectory CSV of `acuav replay`): the path names a regular file (a device
///        such as /dev/zero never ends, a FIFO blocks, a directory has no text), of at most a
///        documented size, and the read stops at that size (files of /proc report none).
///        Link `acuav::io`.
///
/// The messages read "not a regular file (a character device)" and
/// "too large (70000000 bytes, the limit is 67108864)"; the loaders put the file in front.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "acuav/errors.hpp"

namespace acuav::io {

/// The largest JSON input (a parameter or a scenario file), in bytes: 64 MiB. The largest
/// scenario shipped is about 3 kB; the limit only keeps a wrong path (a log, an image, a disk)
/// from being read into memory.
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{64} << 20;

namespace detail {

/// "too large (N bytes, the limit is M)"; `size` is the number N, or a phrase such as "over M".
inline std::string tooLargeMessage(const std::string& size, std::uintmax_t limit) {
  return "too large (" + size + " bytes, the limit is " + std::to_string(limit) + ")";
}

/// Why the file at `path` cannot be read as an input of at most `limit` bytes:
/// "not a regular file (a directory)" (or a character device, a block device, a FIFO, a socket),
/// "too large (N bytes, the limit is M)", or "" when it can be read, and also when it does not
/// exist or cannot be examined (opening it then gives the system's reason). Symbolic links are
/// followed.
inline std::string inputFileProblem(const std::string& path, std::uintmax_t limit) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "";
  switch (st.type()) {
    case fs::file_type::regular: break;
    case fs::file_type::directory: return "not a regular file (a directory)";
    case fs::file_type::character: return "not a regular file (a character device)";
    case fs::file_type::block: return "not a regular file (a block device)";
    case fs::file_type::fifo: return "not a regular file (a FIFO)";
    case fs::file_type::socket: return "not a regular file (a socket)";
    default: return "not a regular file";
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > limit) return tooLargeMessage(std::to_string(size), limit);
  return "";
}

/// An input file that cannot be read: kCannotOpen (the message is the system's reason, e.g.
/// "No such file or directory"), or another problem (the message says it: not a regular file,
/// too large, a read error).
class InputFileError : public IoError {
 public:
  InputFileError(bool cannot_open, const std::string& msg) : IoError(msg), cannot_open_(cannot_open) {}
  bool cannotOpen() const { return cannot_open_; }

 private:
  bool cannot_open_;
};

/// The whole content of the file at `path`, at most `limit` bytes (inputFileProblem() first,
/// then a read that stops after `limit` + 1 bytes). \throws InputFileError.
inline std::string readInputFile(const std::string& path, std::uintmax_t limit) {
  if (const std::string problem = inputFileProblem(path, limit); !problem.empty())
    throw InputFileError(false, problem);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputFileError(true, err ? std::strerror(err) : "unreadable");
  }
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit) throw InputFileError(false, tooLargeMessage("over " + std::to_string(limit), limit));
  }
  if (in.bad()) throw InputFileError(false, "cannot read the file");
  return text;
}

}  // namespace detail
}  // namespace acuav::io
