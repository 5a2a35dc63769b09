#pragma once
// What every OpenSceneGraph read of ours sets up, in the reading process and in the trial
// server alike (internal to io, for osg_file.cpp and osg_trial_server.cpp): OSG's notify
// output taken over, the plugins loaded, the osgb plugin found, and the read options.

#include <filesystem>
#include <map>
#include <osgDB/Options>
#include <osgDB/ReaderWriter>
#include <string>
#include <vector>

namespace semanticmesh::io::detail {

// OSG's notify output routed to the OsgMessages of the thread it comes from (dropped when
// there is none): libraries do not print. Process wide, once; idempotent.
void take_over_osg_notify();

// Collects what OSG says on this thread while alive (at most 20 messages).
class OsgMessages {
 public:
  OsgMessages();
  ~OsgMessages();
  OsgMessages(const OsgMessages&) = delete;
  OsgMessages& operator=(const OsgMessages&) = delete;
  std::vector<std::string> said;
};

// The plugins a read may need (the osg serializers, jpg, png), loaded once: in a trial's
// child a load would be lost with it. Call with OSG reads serialised.
void preload_osg_plugins();

// OSG's osgb plugin; null when it is not installed.
osgDB::ReaderWriter* osgb_reader_writer();

// Reads the images a scene names from files (embedded ones go to the image plugin
// directly, not through this callback), and records them: what tells a referenced
// texture from an embedded one, which the decoded osg::Image does not say. Looked for
// beside the file only: OSG would try the current folder and OSG_FILE_PATH first.
class ExternalImageReader : public osgDB::ReadFileCallback {
 public:
  explicit ExternalImageReader(std::filesystem::path folder) : folder_(std::move(folder)) {}
  std::map<const osg::Image*, std::filesystem::path> images;
  std::vector<std::string> missing;  // names it could not read (at most 20)

  osgDB::ReaderWriter::ReadResult readImage(const std::string& name,
                                            const osgDB::Options* options) override;

 private:
  std::filesystem::path folder_;
};

// The options of every read: `base_dir` as the database path, no object cache shared
// between reads, images through `images`.
osg::ref_ptr<osgDB::Options> osgb_read_options(const std::filesystem::path& base_dir,
                                               ExternalImageReader* images);

}  // namespace semanticmesh::io::detail
