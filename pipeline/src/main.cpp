#include <exception>
#include <iostream>

#include "semanticmesh/pipeline/cli.hpp"

int main(int argc, char** argv) {
  try {
    return semanticmesh::pipeline::run_cli(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "semanticmesh: error: out of memory\n";
  } catch (const std::exception& e) {
    // Reaching here is a bug: bad input must come back as diagnostics, not exceptions.
    std::cerr << "semanticmesh: internal error: " << e.what() << "\n";
  }
  return 3;
}
