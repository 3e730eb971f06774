// tinygltf's implementation, compiled with the fuzzing flags so that the glTF target's coverage
// and sanitizers reach into the parser that reads its input (the suite links Debian's shared
// library instead). Images are never decoded: io/ sets a loader that ignores them, so the image
// codecs are left out.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
