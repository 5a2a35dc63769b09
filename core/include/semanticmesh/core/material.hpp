#pragma once
// A material as OBJ/MTL describe it: a name, a diffuse colour and a diffuse texture.
// Statements we do not interpret are kept verbatim so a round trip loses nothing.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace semanticmesh {

struct Material {
  std::string name;
  std::optional<std::array<double, 3>> diffuse;  // Kd
  std::string texture;                           // map_Kd file name as written in the .mtl
  std::string texture_options;                   // map_Kd options before it ("-s 1 1 1")
  std::filesystem::path texture_path;            // resolved against the .mtl's folder
  std::vector<std::string> other_statements;     // e.g. "Ns 10", "illum 2", verbatim

  bool operator==(const Material&) const = default;
};

}  // namespace semanticmesh
