#pragma once
// A material as OBJ/MTL describe it: a name, a diffuse colour and a diffuse texture.
// Statements we do not interpret are kept verbatim so a round trip loses nothing. Tile
// formats that carry their textures inside (OSGB, glTF) hand the image over in memory.

#include <array>
#include <filesystem>
#include <memory>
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
  // The image itself (JPEG or PNG bytes) when the file it came from embeds it; then
  // texture_path names where it would lie beside that file, and nothing is there.
  // Shared: a tile's materials often use one atlas.
  std::shared_ptr<const std::string> texture_bytes;

  // Embedded images compare by content.
  bool operator==(const Material& other) const;
};

}  // namespace semanticmesh
