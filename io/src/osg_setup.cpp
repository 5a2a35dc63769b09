#include "osg_setup.hpp"

#include <algorithm>
#include <mutex>
#include <osg/Notify>
#include <osgDB/Registry>

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;

// Where the OSG messages of the read running on this thread go (none: dropped).
thread_local std::vector<std::string>* t_messages = nullptr;

class CollectingNotifyHandler : public osg::NotifyHandler {
 public:
  void notify(osg::NotifySeverity, const char* message) override {
    if (!t_messages) return;
    std::string m(message);
    while (!m.empty() && (m.back() == '\n' || m.back() == '\r' || m.back() == ' '))
      m.pop_back();
    if (!m.empty() && t_messages->size() < 20) t_messages->push_back(std::move(m));
  }
};

}  // namespace

void take_over_osg_notify() {
  static std::once_flag once;
  std::call_once(once, [] {
    osg::setNotifyHandler(new CollectingNotifyHandler);
    osg::setNotifyLevel(osg::WARN);  // OSG's NOTICE and INFO chatter is not formatted
  });
}

OsgMessages::OsgMessages() {
  t_messages = &said;
}

OsgMessages::~OsgMessages() {
  t_messages = nullptr;
}

void preload_osg_plugins() {
  static bool done = false;  // OSG reads are serialised by the caller
  if (done) return;
  done = true;
  osgDB::Registry& registry = *osgDB::Registry::instance();
  registry.loadLibrary(registry.createLibraryNameForExtension("serializers_osg"));
  for (const char* ext : {"jpg", "png"})
    registry.getReaderWriterForExtension(ext);
}

osgDB::ReaderWriter* osgb_reader_writer() {
  return osgDB::Registry::instance()->getReaderWriterForExtension("osgb");
}

osgDB::ReaderWriter::ReadResult ExternalImageReader::readImage(const std::string& name,
                                                               const osgDB::Options* options) {
  std::string n = name;
  std::replace(n.begin(), n.end(), '\\', '/');
  const fs::path given(n);
  std::error_code ec;
  fs::path file = given.is_absolute() ? given : folder_ / given;
  if (!fs::is_regular_file(file, ec))
    file = folder_ / given.filename();  // an absolute name from the machine that wrote it
  osgDB::ReaderWriter::ReadResult r(osgDB::ReaderWriter::ReadResult::FILE_NOT_FOUND);
  if (fs::is_regular_file(file, ec))
    r = osgDB::ReadFileCallback::readImage(file.lexically_normal().string(), options);
  if (r.validImage()) {
    images[r.getImage()] = file.lexically_normal();
  } else if (missing.size() < 20) {
    missing.push_back(name);
  }
  return r;
}

osg::ref_ptr<osgDB::Options> osgb_read_options(const fs::path& base_dir,
                                               ExternalImageReader* images) {
  osg::ref_ptr<osgDB::Options> options = new osgDB::Options;
  options->setDatabasePath(base_dir.string());
  options->setObjectCacheHint(osgDB::Options::CACHE_NONE);
  options->setReadFileCallback(images);
  return options;
}

}  // namespace semanticmesh::io::detail
