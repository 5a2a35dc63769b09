#include "file_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include "semanticmesh/io/durable_file.hpp"

namespace semanticmesh::io::detail {

namespace fs = std::filesystem;

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
}  // namespace

Result<std::string> read_file_bytes(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    return make_error<std::string>(path.string(), 0, "is a folder, expected a file");
  }
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    return make_error<std::string>(path.string(), 0,
                                   std::string("cannot open: ") + std::strerror(errno));
  }
  std::string bytes;
  const auto size = fs::file_size(path, ec);
  if (!ec) bytes.resize(size);
  size_t got = ec ? 0 : std::fread(bytes.data(), 1, bytes.size(), f.get());
  if (got != bytes.size() || std::ferror(f.get())) {
    return make_error<std::string>(path.string(), 0,
                                   std::string("read failed: ") + std::strerror(errno));
  }
  // The size may have changed since stat (or was unknown): read on until end of file.
  char buf[65536];
  while (size_t n = std::fread(buf, 1, sizeof buf, f.get()))
    bytes.append(buf, n);
  return make_result(std::move(bytes), {});
}

int64_t line_at(std::string_view text, size_t pos) {
  int64_t line = 1;
  pos = std::min(pos, text.size());
  for (size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n')))
      ++line;
  }
  return line;
}

Result<MappedFile> MappedFile::open(const fs::path& path) {
  MappedFile file;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    // MAP_POPULATE: fault the whole file in at once rather than a page at a time.
    void* p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ,
                     MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (p != MAP_FAILED) {
      file.data_ = static_cast<const char*>(p);
      file.size_ = static_cast<size_t>(st.st_size);
      file.mapped_ = true;
      return make_result(std::move(file), {});
    }
  } else if (fd >= 0) {
    ::close(fd);
  }
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return {std::nullopt, std::move(bytes.diagnostics)};
  file.fallback_ = std::move(*bytes);
  file.data_ = file.fallback_.data();
  file.size_ = file.fallback_.size();
  return make_result(std::move(file), {});
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : data_(other.data_),
      size_(other.size_),
      mapped_(other.mapped_),
      fallback_(std::move(other.fallback_)) {
  if (!mapped_) data_ = fallback_.data();
  other.data_ = nullptr;
  other.size_ = 0;
  other.mapped_ = false;
}

MappedFile::~MappedFile() {
  if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

Diagnostics write_file_atomically(const fs::path& path, std::string_view bytes) {
  AtomicFile file(path);
  file.write(bytes);
  return file.commit();
}

}  // namespace semanticmesh::io::detail
