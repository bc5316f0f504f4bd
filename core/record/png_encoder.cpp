#include "record/png_encoder.h"

#include <csetjmp>

#include <png.h>
#include <zlib.h>

namespace waymark::rec {

namespace {

// Each filter's name and libpng's flag for it.
struct FilterRow {
  PngFilter filter;
  const char* name;
  int libpng;
};
constexpr FilterRow kFilters[] = {
    {PngFilter::kNone, "none", PNG_FILTER_NONE},
    {PngFilter::kSub, "sub", PNG_FILTER_SUB},
    {PngFilter::kUp, "up", PNG_FILTER_UP},
    {PngFilter::kAverage, "average", PNG_FILTER_AVG},
    {PngFilter::kPaeth, "paeth", PNG_FILTER_PAETH},
    {PngFilter::kAdaptive, "adaptive", PNG_ALL_FILTERS},
};

const FilterRow& rowOf(PngFilter f) {
  for (const FilterRow& r : kFilters)
    if (r.filter == f) return r;
  return kFilters[4];  // paeth
}

}  // namespace

std::string pngFilterName(PngFilter f) {
  return rowOf(f).name;
}

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}

void flushNothing(png_structp) {}

/// Writes the file into `out`; false when libpng fails (its longjmp lands here, where no C++
/// object with a destructor lives).
bool writePng(const cv::Mat& image, const PngSettings& s, std::vector<uint8_t>& out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &out, appendBytes, flushNothing);
  const bool colour = image.channels() == 3;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), 8,
               colour ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, rowOf(s.filter).libpng);
  png_set_compression_level(png, s.zlib_level);
  png_set_compression_strategy(png, s.huffman_only ? Z_HUFFMAN_ONLY : Z_DEFAULT_STRATEGY);
  png_set_compression_buffer_size(png, 1 << 17);
  png_write_info(png, info);
  if (colour) png_set_bgr(png);
  for (int y = 0; y < image.rows; ++y)
    png_write_row(png, const_cast<png_bytep>(image.ptr<uint8_t>(y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<uint8_t> encodePng(const cv::Mat& image, const PngSettings& s) {
  std::vector<uint8_t> out;
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    return out;
  out.reserve(image.total() * image.elemSize() / 2);
  if (!writePng(image, s, out)) out.clear();
  return out;
}

}  // namespace waymark::rec
