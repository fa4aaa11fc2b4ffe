#include "reference/povray/sdl_writer.h"

#include "reference/povray/csg_writer.h"
#include "reference/povray/isosurface_writer.h"
#include "reference/povray/material_writer.h"
#include "reference/povray/sdl_format.h"

#include <glm/glm.hpp>

#include <cmath>
#include <sstream>

namespace reference::povray {
namespace {

void camera(const scene::Scene& s, std::ostream& out) {
    const auto& c = s.camera;
    const glm::dvec3 w = glm::normalize(glm::dvec3(c.lookfrom) - glm::dvec3(c.lookat));
    const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(c.vup), w));
    const glm::dvec3 v = glm::cross(w, u);
    const double half_h = std::tan(0.5 * double(c.vfov_deg) * M_PI / 180.0);
    const double half_w = half_h * double(s.image.width) / double(s.image.height);
    out << "camera {\n  perspective\n  location " << vec(glm::dvec3(c.lookfrom)) << "\n  direction "
        << vec(-w) << "\n  right " << vec(2.0 * half_w * u) << "\n  up " << vec(2.0 * half_h * v)
        << "\n}\n";
    // The same frame for the trace() loop.
    out << "#declare ML_Eye = " << vec(glm::dvec3(c.lookfrom)) << ";\n"
        << "#declare ML_U = " << vec(u) << ";\n#declare ML_V = " << vec(v)
        << ";\n#declare ML_W = " << vec(w) << ";\n#declare ML_HalfW = " << num(half_w)
        << ";\n#declare ML_HalfH = " << num(half_h) << ";\n";
}

void background(const scene::Scene& s, std::ostream& out) {
    if (const auto* sky = std::get_if<scene::SkyBackground>(&s.background)) {
        // gradient y is frac(y); scale 2 and translate -y make it (dir.y + 1) / 2 on the unit
        // sphere of directions.
        out << "sky_sphere { pigment { gradient y color_map { [0 " << rgb(glm::dvec3(sky->horizon))
            << "] [1 " << rgb(glm::dvec3(sky->zenith)) << "] } scale 2 translate -y } }\n";
        return;
    }
    out << "background { "
        << rgb(glm::dvec3(std::get<scene::ConstantBackground>(s.background).color)) << " }\n";
}

void trace_loop(const scene::Scene& s, const std::string& file, std::ostream& out) {
    out << "#fopen ML_Trace \"" << file << "\" write\n"
        << "#declare ML_J = 0;\n#while (ML_J < " << s.image.height << ")\n"
        << "  #declare ML_SY = (1 - 2 * (ML_J + 0.5) / " << s.image.height << ") * ML_HalfH;\n"
        << "  #declare ML_I = 0;\n  #while (ML_I < " << s.image.width << ")\n"
        << "    #declare ML_SX = (2 * (ML_I + 0.5) / " << s.image.width << " - 1) * ML_HalfW;\n"
        << "    #declare ML_D = vnormalize(ML_SX * ML_U + ML_SY * ML_V - ML_W);\n"
        << "    #declare ML_Best = -1;\n    #declare ML_BestT = 0;\n"
        << "    #declare ML_BestN = <0, 0, 0>;\n";
    for (size_t i = 0; i < s.surfaces.size(); ++i)
        out << "    #declare ML_N = <0, 0, 0>;\n"
            << "    #declare ML_P = trace(" << surface_name(i) << ", ML_Eye, ML_D, ML_N);\n"
            << "    #if (vlength(ML_N) > 0)\n"
            << "      #declare ML_T = vlength(ML_P - ML_Eye);\n"
            << "      #if (ML_Best < 0 | ML_T < ML_BestT)\n"
            << "        #declare ML_Best = " << i << ";\n"
            << "        #declare ML_BestT = ML_T;\n"
            << "        #declare ML_BestN = ML_N;\n"
            << "      #end\n    #end\n";
    out << "    #if (ML_Best < 0)\n      #write (ML_Trace, \"-1\\n\")\n    #else\n"
        << "      #write (ML_Trace, str(ML_Best, 0, 0), \" \", str(ML_BestT, 0, 14), \" \", "
           "vstr(3, ML_BestN, \" \", 0, 14), \"\\n\")\n"
        << "    #end\n    #declare ML_I = ML_I + 1;\n  #end\n"
        << "  #declare ML_J = ML_J + 1;\n#end\n#fclose ML_Trace\n";
}

} // namespace

void write_sdl(const scene::Scene& s, std::ostream& out, const SdlOptions& opt) {
    out << "// " << (s.source.empty() ? "scene" : s.source)
        << ", written by marchlab for POV-Ray 3.7 (reference/povray/sdl_writer.h)\n"
        << "#version 3.7;\n"
        << "global_settings { assumed_gamma 1.0 ambient_light rgb <1, 1, 1> }\n";
    camera(s, out);
    background(s, out);
    for (const auto& l : s.lights)
        out << "light_source { " << vec(1e6 * glm::normalize(glm::dvec3(l.direction))) << ", "
            << rgb(glm::dvec3(l.color) * double(l.intensity)) << " parallel point_at <0, 0, 0> }\n";
    write_materials(s, out);
    IsosurfaceWriter iso(s, out);
    const bool all_iso = opt.geometry == SdlOptions::Geometry::Isosurface;
    for (size_t i = 0; i < s.surfaces.size(); ++i) {
        if (all_iso || needs_function(s.surfaces[i]))
            iso.surface(i);
        else
            write_exact_surface(s, i, out);
    }
    for (size_t i = 0; i < s.surfaces.size(); ++i)
        out << "object { " << surface_name(i) << " no_shadow }\n";
    if (!opt.trace_file.empty()) trace_loop(s, opt.trace_file, out);
}

std::string to_sdl(const scene::Scene& s, const SdlOptions& opt) {
    std::ostringstream out;
    write_sdl(s, out, opt);
    return out.str();
}

} // namespace reference::povray
