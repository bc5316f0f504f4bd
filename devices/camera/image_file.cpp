#include "camera/image_file.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace waymark::dev {
namespace {

uint32_t be32(const std::string& b, size_t i) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(b[i])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 2])) << 8) |
         static_cast<uint8_t>(b[i + 3]);
}
uint32_t le16(const std::string& b, size_t i) {
  return static_cast<uint8_t>(b[i]) | (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 1])) << 8);
}
uint32_t le32(const std::string& b, size_t i) {
  return le16(b, i) | (le16(b, i + 2) << 16);
}

Status load(const std::string& path, cv::Mat& out, int flags, const ImageLimits& lim) {
  out.release();
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return {StatusCode::kNotFound, "file not found", path};
  if (S_ISDIR(st.st_mode)) return {StatusCode::kInvalidArgument, "is a folder, not an image", path};
  if (st.st_size == 0) return {StatusCode::kCorrupt, "file is empty", path};
  if (st.st_size > lim.max_file_bytes)
    return {StatusCode::kTooLarge, "file is larger than the accepted maximum", path};
  std::ifstream f(path, std::ios::binary);
  if (!f) return {StatusCode::kIoError, "cannot read file", path};
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  int w = 0, h = 0;
  if (!peekImageSize(bytes, w, h))
    return {StatusCode::kCorrupt, "image header is damaged (truncated file?)", path};
  if (static_cast<long long>(w) * h > lim.max_pixels)
    return {StatusCode::kTooLarge,
            "image is " + std::to_string(w) + "x" + std::to_string(h) +
                " pixels, larger than the accepted maximum of " + std::to_string(lim.max_pixels),
            path};
  // OpenCV also refuses images above OPENCV_IO_MAX_IMAGE_PIXELS; keep it no larger than ours for
  // formats whose size we could not read ourselves.
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(lim.max_pixels).c_str(), 0);
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, bytes.data());
    out = cv::imdecode(buf, flags);
  } catch (const cv::Exception& e) {
    out.release();
    return {StatusCode::kCorrupt, std::string("cannot decode image: ") + e.err, path};
  }
  if (out.empty())
    return {StatusCode::kCorrupt, "not a readable image (unknown format or truncated)", path};
  if (out.depth() != CV_8U) {
    cv::Mat c;
    out.convertTo(c, CV_8U, out.depth() == CV_16U ? 1.0 / 256 : 1.0);
    out = c;
  }
  return Status::ok();
}

}  // namespace

bool peekImageSize(const std::string& b, int& w, int& h) {
  w = h = 0;
  const size_t n = b.size();
  if (n >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    if (n < 24 || b.compare(12, 4, "IHDR") != 0) return false;
    w = static_cast<int>(std::min<uint32_t>(be32(b, 16), 1u << 30));
    h = static_cast<int>(std::min<uint32_t>(be32(b, 20), 1u << 30));
    return w > 0 && h > 0;
  }
  if (n >= 3 && static_cast<uint8_t>(b[0]) == 0xFF && static_cast<uint8_t>(b[1]) == 0xD8) {
    size_t i = 2;
    while (i + 9 < n) {
      if (static_cast<uint8_t>(b[i]) != 0xFF) return false;
      const uint8_t marker = static_cast<uint8_t>(b[i + 1]);
      if (marker == 0xFF) {
        ++i;
        continue;
      }
      const size_t len = (static_cast<uint8_t>(b[i + 2]) << 8) | static_cast<uint8_t>(b[i + 3]);
      const bool sof =
          marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        h = (static_cast<uint8_t>(b[i + 5]) << 8) | static_cast<uint8_t>(b[i + 6]);
        w = (static_cast<uint8_t>(b[i + 7]) << 8) | static_cast<uint8_t>(b[i + 8]);
        return w > 0 && h > 0;
      }
      if (len < 2) return false;
      i += 2 + len;
    }
    return false;
  }
  if (n >= 12 && b.compare(0, 4, "RIFF") == 0 && b.compare(8, 4, "WEBP") == 0) {
    if (n < 30) return false;
    const std::string chunk = b.substr(12, 4);
    if (chunk == "VP8 ") {
      w = le16(b, 26) & 0x3FFF;
      h = le16(b, 28) & 0x3FFF;
    } else if (chunk == "VP8L") {
      const uint32_t v = le32(b, 21);
      w = static_cast<int>((v & 0x3FFF) + 1);
      h = static_cast<int>(((v >> 14) & 0x3FFF) + 1);
    } else if (chunk == "VP8X") {
      w = static_cast<int>((le32(b, 24) & 0xFFFFFF) + 1);
      h = static_cast<int>((le32(b, 27) & 0xFFFFFF) + 1);
    } else {
      return false;
    }
    return w > 0 && h > 0;
  }
  if (n >= 26 && b[0] == 'B' && b[1] == 'M') {
    w = static_cast<int>(le32(b, 18));
    // A negative height is a top-down bitmap; INT32_MIN has no positive counterpart (refused).
    const int64_t hh = static_cast<int32_t>(le32(b, 22));
    const int64_t ah = hh < 0 ? -hh : hh;
    h = ah > INT32_MAX ? 0 : static_cast<int>(ah);
    return w > 0 && h > 0;
  }
  if (n >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
    // PNM: "P5 <w> <h> ..." with comments.
    size_t i = 2;
    long vals[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      while (i < n && (isspace(static_cast<unsigned char>(b[i])) || b[i] == '#')) {
        if (b[i] == '#')
          while (i < n && b[i] != '\n') ++i;
        else
          ++i;
      }
      if (i >= n || !isdigit(static_cast<unsigned char>(b[i]))) return false;
      while (i < n && isdigit(static_cast<unsigned char>(b[i])) && vals[k] < (1L << 30))
        vals[k] = vals[k] * 10 + (b[i++] - '0');
    }
    w = static_cast<int>(vals[0]);
    h = static_cast<int>(vals[1]);
    return w > 0 && h > 0;
  }
  return true;  // unknown to us: let OpenCV decide (its own pixel limit applies)
}

Status loadGrayImage(const std::string& path, cv::Mat& gray, const ImageLimits& limits) {
  return load(path, gray, cv::IMREAD_GRAYSCALE, limits);
}

Status loadColorImage(const std::string& path, cv::Mat& bgr, const ImageLimits& limits) {
  return load(path, bgr, cv::IMREAD_COLOR, limits);
}

}  // namespace waymark::dev
