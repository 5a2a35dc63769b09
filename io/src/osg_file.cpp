// Reading through osgDB's osgb ReaderWriter from a stream of the file's bytes (read by
// us): no search of OSG's file paths, no object cache shared between reads, and one
// entry for the fuzz target and the files alike.

#include "osg_file.hpp"

#include <cstring>
#include <exception>
#include <mutex>
#include <osg/Version>
#include <osgDB/DataTypes>  // the osgb header
#include <osgDB/Options>
#include <osgDB/ReaderWriter>
#include <sstream>
#include <vector>

#include "file_bytes.hpp"
#include "osg_setup.hpp"
#include "osg_trial.hpp"

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;

// osgDB's plugin loading, its wrapper registry and the notify stream are process-wide
// state: one read at a time keeps them consistent without relying on OSG's own locking.
std::mutex& osg_mutex() {
  static std::mutex m;
  return m;
}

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

// Empty when OSG read the bytes in the trial process without failing; else why not.
std::string trial_problem(const Trial& trial) {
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
  take_over_osg_notify();
  std::unique_lock<std::mutex> lock(osg_mutex());
  preload_osg_plugins();
  osgDB::ReaderWriter* rw = osgb_reader_writer();
  if (!rw) {
    return make_error<OsgFile>(
        display_name, 0,
        "OpenSceneGraph's osgb plugin (osgdb_osg.so in osgPlugins-" + std::string(osgGetVersion()) +
            ") was not found: install the libopenscenegraph package scripts/setup names, or "
            "point OSG_LIBRARY_PATH at the folder holding osgPlugins-*");
  }
  Diagnostics diags;
  if (trial) {
    lock.unlock();  // the trial reads in another process: several may run at once
    const Trial t = trial_read(bytes, base_dir);
    if (std::string problem = trial_problem(t); !problem.empty())
      return make_error<OsgFile>(display_name, 0, std::move(problem));
    if (t.outcome == TrialOutcome::NotRun) {
      diags.warning(display_name, 0,
                    "read without a trial process first (" + t.not_run_because +
                        "): had the file been corrupt, OpenSceneGraph could have ended this "
                        "process");
    }
    lock.lock();
  }
  osg::ref_ptr<ExternalImageReader> recorder = new ExternalImageReader(base_dir);
  osg::ref_ptr<osgDB::Options> options = osgb_read_options(base_dir, recorder.get());

  OsgMessages osg_said;
  std::vector<std::string>& messages = osg_said.said;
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
