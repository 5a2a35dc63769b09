#pragma once
// A trial read of OSG bytes in a forked child process (internal to io, for osg_file.cpp).
// OpenSceneGraph's osgb parser crashes on some corrupt files (a null primitive set it
// then dereferences, in Geometry::setPrimitiveSetList), and a corrupt size can make it
// allocate or loop without end: in a child, that is an error about the file instead of
// the end of a district run. The child reads and exits; nothing comes back but how.

#include <osgDB/Options>
#include <osgDB/ReaderWriter>
#include <string>

namespace semanticmesh::io::detail {

enum class TrialOutcome { Survived, Crashed, Failed, TimedOut, OutOfMemory, NotRun };

struct Trial {
  TrialOutcome outcome = TrialOutcome::NotRun;
  int signal = 0;     // what ended the child, when it crashed
  int exit_code = 0;  // its exit status, when it failed otherwise (a sanitizer's abort)
};

// The caller holds the OSG mutex, so no other thread of ours is inside OSG while the
// child runs (a fork copies only this thread). The child's address space is capped at
// what the process uses plus 64 times the file plus 1 GiB, and it is killed after
// 30 s + 1 s per MB. NotRun when fork() fails (the caller reads in-process then).
Trial trial_read(const osgDB::ReaderWriter& rw, const std::string& bytes,
                 const osgDB::Options* options);

// "segmentation fault" for SIGSEGV...
std::string signal_name(int signal);

}  // namespace semanticmesh::io::detail
