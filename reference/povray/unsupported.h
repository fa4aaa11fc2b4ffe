// The one error of the POV-Ray exporter: a scene, or part of one, that SDL cannot express here.
#pragma once

#include <stdexcept>

namespace reference::povray {

// The message names the node path (or the material) and says why.
class Unsupported : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace reference::povray
