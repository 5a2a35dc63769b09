#include "webp_cache.hpp"

#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <tuple>

namespace semanticmesh::io::detail {
namespace {

// A few dozen images: a district's tile atlases come in the order of its tiles, so the
// recent ones are the ones met again; older ones go first.
constexpr size_t kRemembered = 64;

struct Entry {
  std::shared_ptr<const std::string> image;  // compared byte for byte on a hash match
  std::shared_ptr<const std::string> webp;
};

class Cache {
 public:
  void put(const std::shared_ptr<const std::string>& image, int quality,
           const std::shared_ptr<const std::string>& webp) {
    const Key key{std::hash<std::string>{}(*image), image->size(), quality};
    std::lock_guard<std::mutex> lock(mutex_);
    if (!entries_.emplace(key, Entry{image, webp}).second) return;
    order_.push_back(key);
    if (order_.size() > kRemembered) {
      entries_.erase(order_.front());
      order_.pop_front();
    }
  }
  std::shared_ptr<const std::string> get(const std::string& image, int quality) const {
    const Key key{std::hash<std::string>{}(image), image.size(), quality};
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end() || *it->second.image != image) return nullptr;
    return it->second.webp;
  }

 private:
  using Key = std::tuple<size_t, size_t, int>;  // hash, size, quality (-1: any)
  mutable std::mutex mutex_;
  std::map<Key, Entry> entries_;
  std::deque<Key> order_;
};

Cache& cache() {
  static Cache c;
  return c;
}

Cache& decoded() {  // WebP -> the PNG it was decoded to
  static Cache c;
  return c;
}

}  // namespace

void remember_webp_source(const std::shared_ptr<const std::string>& png,
                          const std::shared_ptr<const std::string>& webp) {
  cache().put(png, -1, webp);
  decoded().put(webp, -1, png);
}

void remember_webp_encoding(const std::string& image, int quality,
                            const std::shared_ptr<const std::string>& webp) {
  cache().put(std::make_shared<const std::string>(image), quality, webp);
}

std::shared_ptr<const std::string> remembered_png(const std::string& webp) {
  return decoded().get(webp, -1);
}

std::shared_ptr<const std::string> remembered_webp(const std::string& image, int quality) {
  if (auto source = cache().get(image, -1)) return source;
  return cache().get(image, quality);
}

}  // namespace semanticmesh::io::detail
