// An AovImage's files, through OpenImageIO. Files are written atomically: into a temporary
// file beside the target, then renamed, so a failed or interrupted write leaves any previous
// file untouched and never a partial one.
//
// File layout: PNG holds the colour alone (8 bits, values as rendered, clamped to [0, 1], no
// transfer curve, as in the paper). EXR holds 32-bit float channels R, G, B, Z (distance along
// the unit pixel-centre ray), N.X, N.Y, N.Z (unit normal), mask, steps and id.
#pragma once

#include "image/aov_image.h"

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

// Writes `img` to `path` atomically. An EXR needs the AOVs. Throws ImageError, also when a
// value is NaN or infinite (nothing is written then).
void write_image(const AovImage& img, const std::string& path, const Metadata& meta = {});

// Reads a file written by write_image (PNG: colour only). Throws ImageError.
AovImage read_image(const std::string& path);

} // namespace image
