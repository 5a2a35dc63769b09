#pragma once
// A decoded osg::Image back to 8-bit RGB rows (internal to io, for osgb.cpp).

#include <optional>
#include <osg/Image>
#include <string>

#include "semanticmesh/core/image.hpp"

namespace semanticmesh::io::detail {

// The image's first layer as RGB, top row first. osg::Image rows run bottom-up (OpenGL's
// order: row 0 is v = 0) unless its origin is TOP_LEFT; either way the result looks as
// the texture file did, so OBJ's v-up texture coordinates keep sampling the same texels.
// Uncompressed formats of any type and DXT1/3/5 (through osg::Image::getColor); alpha is
// dropped. nullopt with `problem` set for what cannot be converted.
std::optional<ImageRgb> image_rgb(const osg::Image& image, std::string& problem);

}  // namespace semanticmesh::io::detail
