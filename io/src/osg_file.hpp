#pragma once
// One OSG file read into a scene graph by OpenSceneGraph's own osgb plugin (internal to
// io; with osgb_scene.hpp the only headers that include OSG, for the osgb*.cpp files).

#include <filesystem>
#include <map>
#include <osg/Image>
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

struct OsgFile {
  osg::ref_ptr<osg::Node> node;
  // The images OSG loaded from files the scene names (not embedded), with where they lie.
  std::map<const osg::Image*, std::filesystem::path> external_images;
};

// The scene of an .osgb file. Errors name the file: missing, empty, not OSG's binary
// format, OSG's plugin missing or failing to read it (with what OSG said). What OSG says
// while reading a file that it reads is kept as warnings on the file (OSG prints nothing:
// its notify output is taken over, process wide, on first use).
// Serialised: one OSG read at a time in the process. With `trial`, the bytes are first
// read in a child process (osg_trial.hpp): a file OSG crashes on is an error.
Result<OsgFile> read_osg_file(const std::filesystem::path& path, bool trial);

// The same for bytes in memory; external images are looked for in `base_dir`.
Result<OsgFile> parse_osg_bytes(std::string bytes, const std::string& display_name,
                                const std::filesystem::path& base_dir, bool trial);

}  // namespace semanticmesh::io::detail
