// bsn_render_png_stats: facts of a PNG file for tests/render_smoke.cmake (a test program, not installed).
//   bsn_render_png_stats A.png [B.png]
// prints one "key=value" a line:
//   width=W, height=H   A's size, as decoded
//   colours=N           how many distinct RGB colours A has
//   background=R,G,B    A's most frequent colour (the lowest of equally frequent ones)
//   content=F           the fraction of A's pixels that are not of that colour
// and, given B (of A's size):
//   differing=F         the fraction of pixels whose colour differs between A and B
//   mean_abs_diff=D     |A - B| averaged over the pixels and the channels, in 8-bit steps
// Exits with 1 and a message on stderr when a file cannot be decoded or B's size is not A's.

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <unordered_map>
#include <vector>

namespace {

struct Picture {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;  ///< 3 bytes a pixel, row by row from the top

    std::size_t pixels() const { return rgb.size() / 3; }
    std::uint32_t colour(std::size_t i) const {
        return std::uint32_t(rgb[3 * i]) << 16 | std::uint32_t(rgb[3 * i + 1]) << 8 | std::uint32_t(rgb[3 * i + 2]);
    }
};

std::optional<Picture> decode(const char* file) {
    Picture p;
    int channels = 0;
    unsigned char* data = stbi_load(file, &p.width, &p.height, &channels, 3);
    if (!data) {
        std::fprintf(stderr, "%s: cannot decode the picture (%s)\n", file, stbi_failure_reason());
        return std::nullopt;
    }
    p.rgb.assign(data, data + std::size_t(p.width) * std::size_t(p.height) * 3);
    stbi_image_free(data);
    return p;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2 && argc != 3) {
        std::fprintf(stderr, "usage: %s A.png [B.png]\n", argv[0]);
        return 2;
    }
    const std::optional<Picture> a = decode(argv[1]);
    if (!a) return 1;
    std::unordered_map<std::uint32_t, std::size_t> counts;
    for (std::size_t i = 0; i < a->pixels(); ++i) ++counts[a->colour(i)];
    std::uint32_t background = 0;
    std::size_t most = 0;
    for (const auto& [colour, count] : counts)
        if (count > most || (count == most && colour < background)) {
            background = colour;
            most = count;
        }
    const double total = double(a->pixels());
    std::printf("width=%d\nheight=%d\ncolours=%zu\nbackground=%u,%u,%u\ncontent=%.4f\n", a->width, a->height, counts.size(),
                background >> 16, background >> 8 & 0xffu, background & 0xffu, total > 0 ? double(a->pixels() - most) / total : 0.);
    if (argc == 2) return 0;

    const std::optional<Picture> b = decode(argv[2]);
    if (!b) return 1;
    if (b->width != a->width || b->height != a->height) {
        std::fprintf(stderr, "%s is %dx%d, %s is %dx%d\n", argv[1], a->width, a->height, argv[2], b->width, b->height);
        return 1;
    }
    std::size_t differing = 0;
    double sum = 0.;
    for (std::size_t i = 0; i < a->pixels(); ++i) {
        differing += a->colour(i) != b->colour(i);
        for (std::size_t c = 0; c < 3; ++c) sum += std::abs(int(a->rgb[3 * i + c]) - int(b->rgb[3 * i + c]));
    }
    std::printf("differing=%.4f\nmean_abs_diff=%.3f\n", total > 0 ? double(differing) / total : 0.,
                total > 0 ? sum / (3. * total) : 0.);
    return 0;
}
