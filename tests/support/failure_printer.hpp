#pragma once
// GoogleTest prints a fusion::Failure by its name ("off_the_facade"), not as bytes. For the
// test programs that link fusion (header only: test_support links core alone).

#include <ostream>

#include "semanticmesh/fusion/option_names.hpp"

namespace semanticmesh::fusion {

inline void PrintTo(Failure failure, std::ostream* os) {
  *os << failure_name(failure);
}

}  // namespace semanticmesh::fusion
