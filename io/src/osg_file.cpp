// Reading through osgDB's osgb ReaderWriter from a stream of the file's bytes (read by
// us): no search of OSG's file paths, no object cache shared between reads, and one
// entry for the fuzz target and the files alike.

#include "osg_file.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <mutex>
#include <osg/Notify>
#include <osg/Version>
#include <osgDB/Callbacks>
#include <osgDB/DataTypes>
#include <osgDB/FileUtils>
#include <osgDB/Options>
#include <osgDB/ReaderWriter>
#include <osgDB/Registry>
#include <sstream>
#include <vector>

#include "file_bytes.hpp"
#include "osg_trial.hpp"

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;

// Where the OSG messages of the read running on this thread go (none: dropped).
thread_local std::vector<std::string>* t_messages = nullptr;

// OSG's notify output taken over: libraries do not print. Messages become warnings of
// the file being read.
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

// osgDB's plugin loading, its wrapper registry and the notify stream are process-wide
// state: one read at a time keeps them consistent without relying on OSG's own locking.
std::mutex& osg_mutex() {
  static std::mutex m;
  return m;
}

void take_over_notify() {
  static std::once_flag once;
  std::call_once(once, [] {
    osg::setNotifyHandler(new CollectingNotifyHandler);
    osg::setNotifyLevel(osg::WARN);  // OSG's NOTICE and INFO chatter is not formatted
  });
}

// Reads the images a scene names from files (embedded ones go to the image plugin
// directly, not through this callback), and records them: what tells a referenced
// texture from an embedded one, which the decoded osg::Image does not say. Looked for
// beside the file only: OSG would try the current folder and OSG_FILE_PATH first.
class ExternalImageReader : public osgDB::ReadFileCallback {
 public:
  explicit ExternalImageReader(fs::path folder) : folder_(std::move(folder)) {}
  std::map<const osg::Image*, fs::path> images;
  std::vector<std::string> missing;  // names it could not read

  osgDB::ReaderWriter::ReadResult readImage(const std::string& name,
                                            const osgDB::Options* options) override {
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

 private:
  fs::path folder_;
};

std::string joined(const std::vector<std::string>& messages) {
  std::string s;
  for (const std::string& m : messages)
    s += (s.empty() ? "" : "; ") + m;
  return s;
}

const char* status_text(osgDB::ReaderWriter::ReadResult::ReadStatus s) {
  using RR = osgDB::ReaderWriter::ReadResult;
  switch (s) {
    case RR::FILE_NOT_HANDLED:
      return "OpenSceneGraph's osgb plugin does not recognise it";
    case RR::FILE_NOT_FOUND:
      return "OpenSceneGraph could not read it";
    case RR::ERROR_IN_READING_FILE:
      return "OpenSceneGraph failed reading it (corrupt or cut short?)";
    default:
      return "OpenSceneGraph returned no scene";
  }
}

// The plugins a read may need, loaded here rather than in each trial's child (where a
// load would be lost with it, and dlopen could meet a lock another thread held at fork).
void preload_plugins(osgDB::Registry& registry) {
  static bool done = false;  // under the OSG mutex
  if (done) return;
  done = true;
  registry.loadLibrary(registry.createLibraryNameForExtension("serializers_osg"));
  for (const char* ext : {"jpg", "png"})
    registry.getReaderWriterForExtension(ext);
}

// Empty when OSG reads `bytes` in a trial child without crashing; else why not.
std::string survives_osg(const osgDB::ReaderWriter& rw, const std::string& bytes,
                         const osgDB::Options* options) {
  preload_plugins(*osgDB::Registry::instance());
  const Trial trial = trial_read(rw, bytes, options);
  switch (trial.outcome) {
    case TrialOutcome::Crashed:
      return "not an OSGB file OpenSceneGraph can read: its osgb plugin crashes on it (" +
             signal_name(trial.signal) +
             "; in a trial process): the file is corrupt (write it "
             "again, or get it again from the delivery)";
    case TrialOutcome::Failed:
      return "not an OSGB file OpenSceneGraph can read: its osgb plugin fails on it (the trial "
             "process exited with " +
             std::to_string(trial.exit_code) + "): the file is corrupt";
    case TrialOutcome::TimedOut:
      return "not an OSGB file OpenSceneGraph can read: its osgb plugin did not finish "
             "reading it (in a trial process, stopped): the file is corrupt";
    case TrialOutcome::OutOfMemory:
      return "not an OSGB file OpenSceneGraph can read: its osgb plugin would need more than "
             "64 times the file's size in memory (in a trial process): a corrupt size?";
    case TrialOutcome::Survived:
    case TrialOutcome::NotRun:
      break;
  }
  return {};
}

}  // namespace

Result<OsgFile> parse_osg_bytes(std::string bytes, const std::string& display_name,
                                const fs::path& base_dir, bool trial) {
  if (bytes.empty()) return make_error<OsgFile>(display_name, 0, "the file is empty (0 bytes)");
  uint32_t header[2] = {0, 0};
  if (bytes.size() >= sizeof header) std::memcpy(header, bytes.data(), sizeof header);
  if (header[0] != OSG_HEADER_LOW || header[1] != OSG_HEADER_HIGH) {
    return make_error<OsgFile>(
        display_name, 0,
        "not an OSGB file OpenSceneGraph can read: it does not start with the osgb header "
        "(OpenSceneGraph's osgb plugin, osgdb_osg, reads the binary .osgb format only; "
        "convert other formats with osgconv)");
  }
  take_over_notify();
  std::lock_guard<std::mutex> lock(osg_mutex());
  osgDB::ReaderWriter* rw = osgDB::Registry::instance()->getReaderWriterForExtension("osgb");
  if (!rw) {
    return make_error<OsgFile>(
        display_name, 0,
        "OpenSceneGraph's osgb plugin (osgdb_osg.so in osgPlugins-" + std::string(osgGetVersion()) +
            ") was not found: install the libopenscenegraph package scripts/setup names, or "
            "point OSG_LIBRARY_PATH at the folder holding osgPlugins-*");
  }
  osg::ref_ptr<osgDB::Options> options = new osgDB::Options;
  options->setDatabasePath(base_dir.string());
  options->setObjectCacheHint(osgDB::Options::CACHE_NONE);
  osg::ref_ptr<ExternalImageReader> recorder = new ExternalImageReader(base_dir);
  options->setReadFileCallback(recorder.get());
  if (std::string problem = trial ? survives_osg(*rw, bytes, options.get()) : ""; !problem.empty())
    return make_error<OsgFile>(display_name, 0, std::move(problem));

  std::vector<std::string> messages;
  t_messages = &messages;
  osgDB::ReaderWriter::ReadResult rr;
  std::string exception;
  try {
    std::istringstream in(std::move(bytes), std::ios::in | std::ios::binary);
    // A read past the end throws out of OSG's parser: its serializers go on looping over a
    // corrupt count (2^31 attributes) on a failed stream, which never ends otherwise.
    in.exceptions(std::ios::failbit | std::ios::badbit);
    rr = rw->readNode(in, options.get());
  } catch (const std::ios_base::failure&) {
    exception = "it ends before the scene does: cut short or corrupt";
  } catch (const std::exception& e) {  // bad_alloc on a corrupt array size
    exception = e.what();
  } catch (...) {
    exception = "unknown exception";
  }
  t_messages = nullptr;

  Diagnostics diags;
  OsgFile file;
  file.node = rr.getNode();
  if (!file.node) {
    std::string m = "not an OSGB file OpenSceneGraph can read: ";
    m += exception.empty() ? status_text(rr.status()) : "reading it failed (" + exception + ")";
    std::string said = joined(messages);
    if (!rr.message().empty()) said = rr.message() + (said.empty() ? "" : "; " + said);
    if (!said.empty()) m += "; OpenSceneGraph says: " + said;
    m += " (write it again, or convert it with osgconv)";
    diags.error(display_name, 0, std::move(m));
    return {std::nullopt, std::move(diags)};
  }
  for (const std::string& m : messages) {
    // Said below, with what it means for the faces.
    if (!recorder->missing.empty() && m.find("readImage") != std::string::npos) continue;
    diags.warning(display_name, 0, "OpenSceneGraph: " + m);
  }
  for (const std::string& name : recorder->missing) {
    diags.warning(display_name, 0,
                  "texture '" + name +
                      "' cannot be read (not found beside the file, or not an "
                      "image): its faces are read untextured",
                  Lost::Appearance);
  }
  file.external_images = std::move(recorder->images);
  options->setReadFileCallback(nullptr);
  return make_result(std::move(file), std::move(diags));
}

Result<OsgFile> read_osg_file(const fs::path& path, bool trial) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return make_error<OsgFile>(path.string(), 0, "no such file");
  Result<std::string> bytes = read_file_bytes(path);
  if (!bytes) return {std::nullopt, std::move(bytes.diagnostics)};
  return parse_osg_bytes(std::move(*bytes), path.string(), path.parent_path(), trial);
}

}  // namespace semanticmesh::io::detail
