// Replays inputs through a fuzz target without libFuzzer, for the normal build's tests:
// `fuzz_replay_<target> DIR_OR_FILE...` feeds every regular file (folders are walked, dot
// files skipped, sorted by path) to LLVMFuzzerTestOneInput once. A crash or a sanitizer report ends
// the process abnormally, which fails the test; an exception escaping the target is caught here,
// named with its input, and fails it too. Exit 0 when every input ran, 1 otherwise.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(arg)) {
        // Dot files (.gitkeep holding an empty folder in git) are not inputs.
        if (e.is_regular_file() && !e.path().filename().string().starts_with("."))
          inputs.push_back(e.path());
      }
    } else if (fs::is_regular_file(arg, ec)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or folder\n", arg.c_str());
      return 1;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs given\n");
    return 1;
  }
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "replay: %s: cannot open\n", path.c_str());
      return 1;
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "replay: %s: exception escaped the parser: %s\n", path.c_str(),
                   e.what());
      return 1;
    } catch (...) {
      std::fprintf(stderr, "replay: %s: exception escaped the parser\n", path.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "replay: %zu input(s) ran\n", inputs.size());
  return 0;
}
