// The tinygltf implementation, compiled once for the whole program (it may be defined in
// exactly one translation unit). Debian also ships it prebuilt (libtinygltf.so, the
// TinyGLTF::TinyGLTF target), but that copy carries its own stb_image through libstb;
// linking it next to this one would put two definitions of every tinygltf function in
// the program. So we compile it here and do not link the library.
// Image decoding and encoding are off (TINYGLTF_NO_STB_IMAGE, TINYGLTF_NO_STB_IMAGE_WRITE,
// TINYGLTF_NO_EXTERNAL_IMAGE: compile definitions of semanticmesh_io, public so every file
// including tiny_gltf.h sees the same class layout): textures are embedded as their
// original bytes, never re-encoded, and stb lives in stb_impl.cpp alone.
// TINYGLTF_ENABLE_DRACO is not defined although it would leave the class definitions as
// they are (it is only read inside the implementation): tinygltf 2.7 indexes the Draco
// extension's views and attributes unchecked, so gltf_decompress.cpp decodes Draco itself.

#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
