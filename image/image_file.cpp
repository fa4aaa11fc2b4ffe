#include "image/image_file.h"

#include "image/image_io_module.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace image {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::string lower_extension(const std::string& path) {
    return lower(fs::path(path).extension().string());
}

// Appends `item` to a `sep`-separated list.
void append(std::string& list, const std::string& item, const char* sep = ",") {
    if (!list.empty()) list += sep;
    list += item;
}

// ---- The module ---------------------------------------------------------------------------

struct Loaded {
    const io_module::Table* table = nullptr;
    std::string error; // when table is null: every path tried and why it failed
};

// Tries one path; on failure returns why.
std::string try_load(const std::string& file, const io_module::Table*& table) {
    std::error_code ec;
    if (!fs::exists(file, ec)) return "no such file";
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return ::dlerror();
    const auto entry =
        reinterpret_cast<io_module::EntryPoint>(::dlsym(handle, io_module::kEntryPoint));
    const io_module::Table* t = entry ? entry() : nullptr;
    if (!t || t->abi_version != io_module::kAbiVersion) {
        const std::string why = !t ? std::string("no ") + io_module::kEntryPoint + " in it"
                                   : "interface version " + std::to_string(t->abi_version) +
                                         ", expected " + std::to_string(io_module::kAbiVersion) +
                                         " (a module of another build)";
        ::dlclose(handle);
        return why;
    }
    table = t; // kept loaded until the program ends
    return "";
}

Loaded load_module() {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("MARCHLAB_IMAGE_IO"); env && *env) {
        candidates.push_back(env);
    } else {
        std::error_code ec;
        const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        if (!ec) {
            const fs::path dir = exe.parent_path();
            candidates.push_back((dir / io_module::kModuleFile).string());
            candidates.push_back((dir / io_module::kInstalledDir / io_module::kModuleFile)
                                     .lexically_normal()
                                     .string());
        }
        // The build tree's own module, for its programs in other folders (tests/, ...) only:
        // an installed program that fell back on it would work here and fail on any other
        // machine, and hide a package that lacks its module.
        const fs::path tree = fs::path(io_module::kBuildTreeModule).parent_path();
        const auto [end, _] = std::mismatch(tree.begin(), tree.end(), exe.begin(), exe.end());
        if (!ec && end == tree.end()) candidates.push_back(io_module::kBuildTreeModule);
    }
    Loaded loaded;
    std::vector<std::string> tried;
    for (const std::string& file : candidates) {
        if (std::find(tried.begin(), tried.end(), file) != tried.end()) continue;
        const std::string why = try_load(file, loaded.table);
        if (loaded.table) return loaded;
        tried.push_back(file);
        append(loaded.error, file + " (" + why + ")", "; ");
    }
    const bool named = std::getenv("MARCHLAB_IMAGE_IO") && *std::getenv("MARCHLAB_IMAGE_IO");
    loaded.error = "cannot load marchlab's image module, which reads and writes PNG and EXR; "
                   "tried " +
                   loaded.error +
                   (named ? "; MARCHLAB_IMAGE_IO names it" : "; set MARCHLAB_IMAGE_IO to its path");
    return loaded;
}

const io_module::Table& module(const std::string& path) {
    return io_module::table(path);
}

// ---- Channels -----------------------------------------------------------------------------

// One plane of an AovImage and its file channels (as many floats a pixel as it has channels).
struct Group {
    const char* name; // as parse_exr_channels reads it
    std::vector<std::string> channels;
    std::vector<float> AovImage::*plane;
    bool ExrChannels::*chosen;
    bool may_be_half;
};

const std::vector<Group>& groups() {
    static const std::vector<Group> g = {
        {"RGB", {"R", "G", "B"}, &AovImage::rgb, &ExrChannels::rgb, true},
        {"Z", {"Z"}, &AovImage::z, &ExrChannels::z, false},
        {"N", {"N.X", "N.Y", "N.Z"}, &AovImage::normal, &ExrChannels::normal, true},
        {"mask", {"mask"}, &AovImage::mask, &ExrChannels::mask, false},
        {"steps", {"steps"}, &AovImage::steps, &ExrChannels::steps, false},
        {"id", {"id"}, &AovImage::id, &ExrChannels::id, false},
    };
    return g;
}

constexpr float kHalfMax = 65504.0f;

std::string format_value(float v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// The chosen groups of `img`, interleaved; throws when a plane is missing or a value cannot be
// stored (NaN, infinity, beyond half's range).
io_module::Pixels channels_of(const AovImage& img, const std::string& path, bool exr,
                              const WriteOptions& opt, std::vector<bool>& half) {
    const size_t n = img.pixels();
    std::vector<const Group*> chosen;
    std::string missing;
    int missing_count = 0;
    for (const Group& g : groups()) {
        if (exr ? !(opt.exr_channels.*g.chosen) : g.plane != &AovImage::rgb) continue;
        const std::vector<float>& plane = img.*g.plane;
        if (plane.empty()) {
            append(missing, g.name), ++missing_count;
            continue;
        }
        if (plane.size() != g.channels.size() * n)
            throw ImageError(path + ": the image's " + g.name + " plane holds " +
                             std::to_string(plane.size()) + " values, not " +
                             std::to_string(g.channels.size() * n) + " (a bug: please report it)");
        chosen.push_back(&g);
    }
    if (exr && !opt.exr_channels.any())
        throw ImageError(path + ": no EXR channel group chosen (expected some of " +
                         to_string(ExrChannels{}) + ")");
    if (!missing.empty()) {
        const bool no_aovs = img.z.empty() && img.normal.empty() && img.mask.empty() &&
                             img.steps.empty() && img.id.empty();
        if (!exr) throw ImageError(path + ": a PNG needs the colour, which the image lacks");
        if (opt.exr_channels == ExrChannels{} && no_aovs && !img.rgb.empty())
            throw ImageError(path + ": an EXR needs the AOVs, which were not rendered");
        throw ImageError(path + ": the EXR channel group" + (missing_count > 1 ? "s " : " ") +
                         missing + (missing_count > 1 ? " were" : " was") +
                         " asked for, but the image has no such plane (not rendered)");
    }

    io_module::Pixels px;
    px.width = img.width, px.height = img.height;
    half.clear();
    for (const Group* g : chosen)
        for (const std::string& c : g->channels) {
            px.names.push_back(c);
            half.push_back(exr && opt.exr_half && g->may_be_half);
        }
    const size_t nc = px.names.size();
    px.values.resize(n * nc);
    size_t col = 0;
    for (const Group* g : chosen) {
        const std::vector<float>& plane = img.*g->plane;
        const size_t w = g->channels.size();
        for (size_t i = 0; i < n; ++i)
            for (size_t k = 0; k < w; ++k) px.values[i * nc + col + k] = plane[i * w + k];
        col += w;
    }

    // A NaN or Inf would be a silent wrong image (PNG clamps it away, EXR keeps it): refuse,
    // and a value that half would turn into infinity too.
    for (size_t k = 0; k < px.values.size(); ++k) {
        const float v = px.values[k];
        const bool finite = std::isfinite(v), fits = !half[k % nc] || std::abs(v) <= kHalfMax;
        if (finite && fits) continue;
        const size_t p = k / nc;
        throw ImageError(path + ": channel " + px.names[k % nc] + " of pixel (" +
                         std::to_string(p % size_t(img.width)) + ", " +
                         std::to_string(p / size_t(img.width)) + ") is " +
                         (!finite ? (std::isnan(v) ? "NaN" : "infinite")
                                  : format_value(v) + ", beyond half's range (65504)") +
                         "; nothing written" +
                         (!finite ? " (a renderer bug: please report it)" : ""));
    }
    return px;
}

} // namespace

// Loaded on first use (thread-safe); a failure is remembered and reported on every call.
const io_module::Table& io_module::table(const std::string& what) {
    static const Loaded loaded = load_module();
    if (!loaded.table) throw ImageError(what + ": " + loaded.error);
    return *loaded.table;
}

void load_image_io(const std::string& path) {
    (void)io_module::table(path);
}

FileKind file_kind(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") return FileKind::Png;
    if (ext == ".exr") return FileKind::Exr;
    throw ImageError(path + ": unsupported output format \"" + ext + "\" (expected .png or .exr)");
}

void check_writable(const std::string& path) {
    file_kind(path);
    const fs::path dir =
        fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw ImageError(path + ": " +
                         (fs::exists(dir, ec) ? dir.string() + " is not a directory"
                                              : "output directory does not exist"));
    if (::access(dir.c_str(), W_OK) != 0)
        throw ImageError(path + ": output directory is not writable");
    if (fs::is_directory(path, ec)) throw ImageError(path + ": is a directory");
}

ExrChannels parse_exr_channels(const std::string& list) {
    ExrChannels out{false, false, false, false, false, false};
    std::stringstream in(list);
    std::string item;
    bool any = false;
    while (std::getline(in, item, ',')) {
        const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
        const std::string name = b == std::string::npos ? "" : lower(item.substr(b, e - b + 1));
        if (name == "all") {
            out = ExrChannels{}, any = true;
            continue;
        }
        bool known = false;
        for (const Group& g : groups()) {
            const std::string group = lower(g.name);
            if (name == group || (group == "rgb" && (name == "colour" || name == "color")) ||
                (group == "n" && name == "normal")) {
                out.*g.chosen = true, known = any = true;
            }
        }
        if (!known)
            throw ImageError("EXR channels \"" + list + "\": unknown group \"" + item +
                             "\" (expected a comma-separated list of " + to_string(ExrChannels{}) +
                             ", or all)");
    }
    if (!any)
        throw ImageError("EXR channels \"" + list + "\": no group given (expected some of " +
                         to_string(ExrChannels{}) + ", or all)");
    return out;
}

std::string to_string(const ExrChannels& channels) {
    std::string s;
    for (const Group& g : groups())
        if (channels.*g.chosen) append(s, g.name);
    return s;
}

void write_image(const AovImage& img, const std::string& path, const Metadata& meta) {
    write_image(img, path, meta, WriteOptions{});
}

void write_image(const AovImage& img, const std::string& path, const Metadata& meta,
                 const WriteOptions& options) {
    const bool exr = file_kind(path) == FileKind::Exr;
    io_module::WriteRequest request;
    const io_module::Pixels pixels = channels_of(img, path, exr, options, request.half);
    request.format = exr ? "openexr" : "png";
    request.pixels = &pixels;
    request.attributes = meta;
    if (exr && options.exr_placement) {
        const Placement& p = *options.exr_placement;
        if (p.x < 0 || p.y < 0 || p.x + img.width > p.full_width ||
            p.y + img.height > p.full_height)
            throw ImageError(path + ": a " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + " image at (" + std::to_string(p.x) +
                             ", " + std::to_string(p.y) + ") does not fit in a " +
                             std::to_string(p.full_width) + "x" + std::to_string(p.full_height) +
                             " frame");
        request.x = p.x, request.y = p.y;
        request.full_width = p.full_width, request.full_height = p.full_height;
    }
    const io_module::Table& io = module(path);

    request.path = path + ".tmp-" + std::to_string(::getpid());
    std::string err;
    bool ok = io.write(request, err);
    if (ok && std::rename(request.path.c_str(), path.c_str()) != 0)
        ok = false, err = "cannot rename into place";
    if (!ok) {
        std::remove(request.path.c_str());
        throw ImageError(path + ": write failed: " + err);
    }
}

AovImage read_image(const std::string& path) {
    io_module::Pixels px;
    std::string err;
    if (!module(path).read(path, px, err)) throw ImageError(path + ": " + err);

    AovImage img;
    img.width = px.width, img.height = px.height;
    const size_t n = img.pixels(), nc = px.names.size();
    bool any = false;
    for (const Group& g : groups()) {
        std::vector<int> at;
        std::string absent;
        for (const std::string& c : g.channels) {
            const auto it = std::find(px.names.begin(), px.names.end(), c);
            if (it == px.names.end())
                append(absent, c, ", ");
            else
                at.push_back(int(it - px.names.begin()));
        }
        if (at.empty()) continue;
        if (!absent.empty())
            throw ImageError(path + ": has part of the channel group " + g.name + " only (no " +
                             absent + ")");
        std::vector<float>& plane = img.*g.plane;
        const size_t w = at.size();
        plane.resize(n * w);
        for (size_t i = 0; i < n; ++i)
            for (size_t k = 0; k < w; ++k) plane[i * w + k] = px.values[i * nc + size_t(at[k])];
        any = true;
    }
    if (!any)
        throw ImageError(path + ": has neither colour (R, G, B) nor any of marchlab's AOV "
                                "channels (Z, N.X, N.Y, N.Z, mask, steps, id)");
    return img;
}

Channels read_channels(const std::string& path, const std::vector<std::string>& names) {
    io_module::Pixels px;
    std::string err;
    if (!module(path).read(path, px, err)) throw ImageError(path + ": " + err);
    Channels out;
    out.width = px.width, out.height = px.height;
    const size_t n = size_t(px.width) * size_t(px.height), nc = px.names.size();
    for (const std::string& name : names) {
        const auto it = std::find(px.names.begin(), px.names.end(), name);
        if (it == px.names.end()) throw ImageError(path + ": has no channel " + name);
        const size_t c = size_t(it - px.names.begin());
        std::vector<float>& plane = out.planes.emplace_back(n);
        for (size_t i = 0; i < n; ++i) plane[i] = px.values[i * nc + c];
    }
    return out;
}

} // namespace image
