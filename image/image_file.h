// An AovImage's files. Files are written atomically: into a temporary file beside the target,
// then renamed, so a failed or interrupted write leaves any previous file untouched and never a
// partial one. No NaN or infinity is ever written (write_image refuses the image instead).
//
// File layout: PNG holds the colour alone (8 bits, values as rendered, clamped to [0, 1], no
// transfer curve, as in the paper). EXR holds the channels below, ZIP-compressed, with the
// metadata as string attributes (OpenEXR keeps channels sorted by name: read them by name):
//
//   group   channels          what                                        type
//   RGB     R, G, B           mean colour over the pixel's samples        float, or half
//   Z       Z                 distance along the unit pixel-centre ray    float
//   N       N.X, N.Y, N.Z     unit normal at the pixel-centre hit         float, or half
//   mask    mask              1 where the pixel-centre ray hit, else 0    float
//   steps   steps             the pixel-centre ray's march steps          float
//   id      id                top-level surface index, -1 on a miss       float
//
// By default (write_image without options) every group is written as 32-bit float. WriteOptions
// choose the groups (ExrChannels) and whether colour and normals are 16-bit half floats
// (`exr_half`): half keeps 11 significant bits, so a normal moves by at most 2^-12 per
// component (under 0.03 degrees) and a colour in [0, 1] by at most 2^-12. Z, mask, steps and id
// stay 32-bit float whatever `exr_half` says: a miss's Z (1e10) is beyond half's range (65504)
// and depth needs more than 11 bits; steps and id are counts and labels that must stay exact
// (half holds integers exactly only up to 2048), and mask goes with them.
//
// All of this layer's OpenImageIO use is in a module, marchlab_image_io.so, that write_image,
// read_image, read_channels and raster.h's operations load the first time they need it
// (OpenImageIO loads ~260 shared libraries, 0.4 s of every start otherwise); file_kind and
// check_writable never load it. It is looked up, first found:
//   - $MARCHLAB_IMAGE_IO, the module's path, when set (then nothing else is tried);
//   - beside the running program (a build tree: marchlab, the benchmarks);
//   - in <libdir>/marchlab/ of an installed program (bin/marchlab finds ../lib/marchlab/...);
//   - where this build tree made it (test programs in tests/ and other folders).
// When none loads, ImageError names every path tried and why.
#pragma once

#include "image/aov_image.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace image {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Text attributes stored in the file's metadata (command, commit, parameters...).
using Metadata = std::vector<std::pair<std::string, std::string>>;

enum class FileKind { Png, Exr };

// The kind for a path's extension (.png, .exr, any case). Throws ImageError otherwise.
FileKind file_kind(const std::string& path);

// Throws ImageError unless `path` can be written: a supported extension and a writable
// directory. Meant for before a render, so that a bad path fails fast.
void check_writable(const std::string& path);

// Loads the image module now rather than at the first read or write, so that a command about
// to render for minutes fails at once when it is missing. Throws ImageError naming `path` (the
// file that will need it) and every place the module was looked for.
void load_image_io(const std::string& path);

// The EXR channel groups to write (table above); all of them by default.
struct ExrChannels {
    bool rgb = true, z = true, normal = true, mask = true, steps = true, id = true;

    bool operator==(const ExrChannels&) const = default;
    bool any() const { return rgb || z || normal || mask || steps || id; }
    bool any_aov() const { return z || normal || mask || steps || id; }
};

// Parses a comma-separated list of group names, any case, e.g. "RGB,Z,N" or "rgb,mask,id":
// RGB (also "colour", "color"), Z, N (also "normal"), mask, steps, id, or "all" for every
// group. Spaces around names are ignored; a name may repeat. Throws ImageError, naming the
// vocabulary, on an unknown name or an empty list.
ExrChannels parse_exr_channels(const std::string& list);

// The groups as parse_exr_channels reads them, in file order: "RGB,Z,N,mask,steps,id".
std::string to_string(const ExrChannels& channels);

// Where an image lies in a larger one (a crop of a render): its top-left pixel there and the
// larger image's size. An EXR records it as its data window inside the display window, so
// that a compositor places the crop where it was rendered.
struct Placement {
    int x = 0, y = 0;
    int full_width = 0, full_height = 0;
};

struct WriteOptions {
    ExrChannels exr_channels; // EXR only (a PNG is always the colour)
    bool exr_half = false;    // EXR only: R, G, B and N.* as 16-bit half (Z, mask, steps, id
                              // stay float); a colour beyond half's range is refused
    std::optional<Placement> exr_placement; // EXR only; none: the image is the whole frame
};

// Writes `img` to `path` atomically, all channels as float (an EXR needs the AOVs). Throws
// ImageError, also when a value is NaN or infinite (nothing is written then).
void write_image(const AovImage& img, const std::string& path, const Metadata& meta = {});

// The same with options: an EXR holds the chosen groups, each of which needs its plane in
// `img` (the colour is always there; an AOV group needs that AOV rendered), in the chosen
// types. At least one group must be chosen. A PNG is written as by the overload above.
void write_image(const AovImage& img, const std::string& path, const Metadata& meta,
                 const WriteOptions& options);

// Reads a file written by write_image, or another PNG or EXR (any bit depth; values as
// stored, no transfer curve applied; half channels widened exactly). A plane comes back filled
// when the file has all of its channels (R, G, B for rgb; N.X, N.Y, N.Z for normal; Z, mask,
// steps, id by name) and empty when it has none of them, so img.has_aovs() says whether all
// the AOVs were in the file and a caller tests a single plane with `.empty()`; nothing is made
// up for a missing channel. A PNG gives the colour alone (alpha is ignored). Throws ImageError
// when the file cannot be read, or has part of a group only (N.X without N.Y), or neither
// colour nor any AOV.
AovImage read_image(const std::string& path);

// Named channels of any image file that OpenImageIO reads (such as Blender's multilayer EXR,
// "ViewLayer.Depth.Z"), each as one float plane, rows from the top. Throws ImageError when
// the file cannot be read or lacks one of `names` (naming it).
struct Channels {
    int width = 0, height = 0;
    std::vector<std::vector<float>> planes; // in the order of `names`
};
Channels read_channels(const std::string& path, const std::vector<std::string>& names);

} // namespace image
