#include "semanticmesh/io/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

// What to do about a failed write, by its errno.
std::string advice(int e) {
  switch (e) {
    case ENOSPC:
      return "the disk is full: free some space and write it again";
    case EDQUOT:
      return "the disk quota is used up: free some space and write it again";
    case EFBIG:
      return "the file-size limit, ulimit -f, is lower: raise it and write it again";
    case ENOENT:
    case ENOTDIR:
      return "is the folder there?";
    case EACCES:
    case EPERM:
    case EROFS:
      return "the folder is not writable: choose another or make it writable";
    default:
      return "check the disk and write it again";
  }
}

// "what: the errno's text; nothing was left behind (what to do)".
std::string failure(const std::string& what, int e) {
  return what + ": " + std::strerror(e) + "; nothing was left behind (" + advice(e) + ")";
}

// fsync of `path` opened read-only with `flags`: 0 or the errno.
int sync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return errno;
  const int e = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return e;
}

// A folder's fsync; EINVAL is where the file system cannot sync folders at all (some
// network and FUSE ones): nothing more can be done there, so it is not an error.
int sync_folder_errno(const fs::path& folder) {
  const int e = sync_path(folder, O_DIRECTORY);
  return e == EINVAL ? 0 : e;
}

fs::path folder_of(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void remove_quietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

// The durable `part` renamed over `path`, and the rename made durable. When only the
// folder's fsync fails the new file stays: it is whole, and the old one is gone already,
// so removing it would leave neither; the error says the rename may not survive a crash.
Diagnostics rename_durably(const fs::path& part, const fs::path& path) {
  Diagnostics d;
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) {
    remove_quietly(part);
    d.error(path.string(), 0, failure("cannot move the finished file into place", ec.value()));
  } else if (const int e = sync_folder_errno(folder_of(path)); e != 0) {
    d.error(path.string(), 0,
            failure("written whole, but its folder cannot be made durable (fsync), so a crash "
                    "may lose the file",
                    e));
  }
  return d;
}

}  // namespace

Diagnostics sync_folder(const fs::path& folder) {
  Diagnostics d;
  if (const int e = sync_folder_errno(folder.empty() ? fs::path(".") : folder); e != 0)
    d.error(folder.string(), 0,
            std::string("cannot make the folder durable (fsync): ") + std::strerror(e) + " (" +
                advice(e) + ")");
  return d;
}

Diagnostics create_folders(const fs::path& folder) {
  std::error_code ec;
  if (folder.empty() || fs::is_directory(folder, ec)) return {};
  Diagnostics d = create_folders(folder.parent_path());
  if (d.has_errors()) return d;
  if (fs::exists(folder, ec)) {  // a file has its name
    d.error(folder.string(), 0, "cannot create the folder: a file of that name is there");
    return d;
  }
  fs::create_directory(folder, ec);
  if (ec) {
    d.error(folder.string(), 0,
            "cannot create the folder: " + ec.message() + " (" + advice(ec.value()) + ")");
  } else {
    d.append(sync_folder(folder_of(folder)));
  }
  return d;
}

Diagnostics move_into_place(const fs::path& part, const fs::path& path) {
  if (const int e = sync_path(part, 0); e != 0) {
    remove_quietly(part);
    Diagnostics d;
    d.error(path.string(), 0, failure("cannot make the file durable (fsync)", e));
    return d;
  }
  return rename_durably(part, path);
}

Diagnostics copy_file_atomically(const fs::path& from, const fs::path& to) {
  Diagnostics d = create_folders(to.parent_path());
  if (d.has_errors()) return d;
  // Copied through AtomicFile rather than fs::copy_file, which reports a copy cut short
  // (a full disk, the file-size limit) as an I/O error without the reason.
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) {
    d.error(to.string(), 0, failure("cannot copy " + from.string() + " here", errno));
    return d;
  }
  AtomicFile out(to);
  std::vector<char> buffer(1 << 16);
  ssize_t n = 0;
  while ((n = ::read(in, buffer.data(), buffer.size())) != 0) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.write({buffer.data(), static_cast<size_t>(n)});
  }
  const int read_errno = n < 0 ? errno : 0;
  ::close(in);
  if (read_errno != 0) {
    d.error(to.string(), 0,
            failure("cannot copy " + from.string() + " here: reading it failed", read_errno));
    return d;  // `out` uncommitted: its .part goes
  }
  return out.commit();
}

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)), part_(path_.string() + ".part") {
  // A .part a crash left goes first rather than being written through: it may be a hard
  // link to a file that must stay as it is (merge links the shards' files).
  remove_quietly(part_);
  file_ = std::fopen(part_.c_str(), "wbe");  // e: close-on-exec
  if (!file_) error_ = errno;
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) remove_quietly(part_);
}

void AtomicFile::write(std::string_view bytes) {
  if (!file_ || error_ != 0) return;
  errno = 0;
  const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), file_);
  wrote_ += n;
  if (n != bytes.size()) error_ = errno != 0 ? errno : EIO;
}

Diagnostics AtomicFile::commit() {
  Diagnostics d;
  if (committed_) return d;
  committed_ = true;
  if (!file_) {
    d.error(path_.string(), 0,
            std::string("cannot write: ") + std::strerror(error_) + " (" + advice(error_) + ")");
    return d;
  }
  // The bytes to the kernel, then to the disk: only then may the name point at them.
  std::string what = "write failed after " + std::to_string(wrote_) + " bytes";
  if (error_ == 0 && std::fflush(file_) != 0) error_ = errno;
  if (error_ == 0 && ::fsync(::fileno(file_)) != 0) {
    error_ = errno;
    what = "cannot make the file durable (fsync)";
  }
  if (std::fclose(file_) != 0 && error_ == 0) error_ = errno;
  file_ = nullptr;
  if (error_ != 0) {
    remove_quietly(part_);
    d.error(path_.string(), 0, failure(what, error_));
    return d;
  }
  return rename_durably(part_, path_);
}

}  // namespace semanticmesh::io
