// PNG stills through libpng's simplified API (png_image, libpng >= 1.6), area-average resizing and
// contact sheets.
#include "render/image.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "render/error.h"
#include "render/file_io.h"
#include "render/limits.h"

namespace gesturelab::render {

namespace {

void checkImage(const Image& img, const std::string& what) {
  if (img.width < kMinImageSize || img.height < kMinImageSize) {
    throw RenderError(what + ": image size " + std::to_string(img.width) + "x" +
                      std::to_string(img.height) + " is not positive");
  }
  const auto expected =
      static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4;
  if (img.rgba.size() != expected) {
    throw RenderError(what + ": image has " + std::to_string(img.rgba.size()) +
                      " bytes, expected width*height*4 = " + std::to_string(expected));
  }
}

// Frees the png_image's internal state on every path (RAII over png_image_free).
struct PngImageGuard {
  png_image* image;
  ~PngImageGuard() { png_image_free(image); }
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// One pixel interval of the area-average filter: source pixels [first, first + weights.size()).
struct Span {
  int first = 0;
  std::vector<double> weights;  // sum to 1
};

// Destination pixel i covers the source interval [i*s, (i+1)*s), s = src/dst.
std::vector<Span> boxSpans(int src, int dst) {
  std::vector<Span> spans(static_cast<std::size_t>(dst));
  const double s = static_cast<double>(src) / dst;
  for (int i = 0; i < dst; ++i) {
    const double a = i * s, b = (i + 1) * s;
    const int first = std::min(src - 1, static_cast<int>(std::floor(a)));
    const int last = std::min(src - 1, std::max(first, static_cast<int>(std::ceil(b)) - 1));
    Span& sp = spans[static_cast<std::size_t>(i)];
    sp.first = first;
    double total = 0;
    for (int k = first; k <= last; ++k) {
      const double w = std::max(0.0, std::min(b, k + 1.0) - std::max(a, static_cast<double>(k)));
      sp.weights.push_back(w);
      total += w;
    }
    if (total <= 0) {
      sp.weights.assign(1, 1.0);
    } else {
      for (double& w : sp.weights) w /= total;
    }
  }
  return spans;
}

}  // namespace

void writePng(const Image& img, const std::string& path) {
  checkImage(img, "cannot write PNG '" + path + "'");
  renderFileIo([&] {
    base::AtomicFile out(path);
    const auto fail = [&](const std::string& why) {
      throw RenderError(path, "cannot write PNG: " + why);
    };
    // libpng writes to a stdio stream: one over a duplicate of the temporary's descriptor, closed
    // (and so flushed) before commit().
    const int fd = ::dup(out.fd());
    if (fd < 0) fail(std::strerror(errno));
    std::unique_ptr<std::FILE, FileCloser> file(fdopen(fd, "wb"));
    if (!file) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      fail(why);
    }
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(img.width);
    image.height = static_cast<png_uint_32>(img.height);
    image.format = PNG_FORMAT_RGBA;
    {
      PngImageGuard guard{&image};
      if (!png_image_write_to_stdio(&image, file.get(), 0, img.rgba.data(), img.width * 4,
                                    nullptr)) {
        fail(image.message);
      }
    }
    if (std::fflush(file.get()) != 0 || std::ferror(file.get())) fail(std::strerror(errno));
    if (std::fclose(file.release()) != 0) fail(std::strerror(errno));
    out.commit();
  });
}

Image readPng(const std::string& path) {
  const std::string bytes = renderFileIo([&] { return base::readFile(path); });
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  PngImageGuard guard{&image};
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    throw RenderError("cannot read PNG '" + path + "': " + image.message);
  }
  image.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), out.width * 4, nullptr)) {
    throw RenderError("cannot read PNG '" + path + "': " + image.message);
  }
  return out;
}

Image resizeImage(const Image& src, int width, int height) {
  checkImage(src, "resizeImage");
  if (width < kMinImageSize || height < kMinImageSize) {
    throw RenderError("resizeImage: target size " + std::to_string(width) + "x" +
                      std::to_string(height) + " is not positive");
  }
  const std::vector<Span> xs = boxSpans(src.width, width);
  const std::vector<Span> ys = boxSpans(src.height, height);
  // Horizontal pass: src.height rows of `width` pixels, in doubles.
  std::vector<double> tmp(static_cast<std::size_t>(src.height) * width * 4, 0.0);
  for (int y = 0; y < src.height; ++y) {
    const std::uint8_t* row = src.rgba.data() + static_cast<std::size_t>(y) * src.width * 4;
    double* trow = tmp.data() + static_cast<std::size_t>(y) * width * 4;
    for (int x = 0; x < width; ++x) {
      const Span& sp = xs[static_cast<std::size_t>(x)];
      for (std::size_t k = 0; k < sp.weights.size(); ++k) {
        const std::uint8_t* p = row + (static_cast<std::size_t>(sp.first) + k) * 4;
        for (int c = 0; c < 4; ++c) trow[x * 4 + c] += sp.weights[k] * p[c];
      }
    }
  }
  Image out;
  out.width = width;
  out.height = height;
  out.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  std::vector<double> acc(static_cast<std::size_t>(width) * 4);
  for (int y = 0; y < height; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0);
    const Span& sp = ys[static_cast<std::size_t>(y)];
    for (std::size_t k = 0; k < sp.weights.size(); ++k) {
      const double* trow = tmp.data() + (static_cast<std::size_t>(sp.first) + k) * width * 4;
      for (std::size_t i = 0; i < acc.size(); ++i) acc[i] += sp.weights[k] * trow[i];
    }
    std::uint8_t* orow = out.rgba.data() + static_cast<std::size_t>(y) * width * 4;
    for (std::size_t i = 0; i < acc.size(); ++i) {
      orow[i] = static_cast<std::uint8_t>(std::clamp(std::lround(acc[i]), 0L, 255L));
    }
  }
  return out;
}

ContactSheetLayout contactSheetLayout(int count, int still_width, int still_height, int columns,
                                      int thumb_width, bool with_captions) {
  if (count < 1) throw RenderError("contact sheet: needs at least one still");
  if (columns < 1) throw RenderError("contact sheet: columns must be >= 1");
  if (thumb_width < kMinImageSize) throw RenderError("contact sheet: thumb_width must be >= 1");
  if (still_width < kMinImageSize || still_height < kMinImageSize) {
    throw RenderError("contact sheet: still size must be positive");
  }
  ContactSheetLayout L;
  const int cols = std::min(columns, count);
  const int rows = (count + cols - 1) / cols;
  L.thumb_width = thumb_width;
  L.thumb_height = std::max(
      kMinImageSize,
      static_cast<int>(std::lround(static_cast<double>(thumb_width) * still_height / still_width)));
  const int caption = with_captions ? kContactSheetCaptionHeight : 0;
  const int g = kContactSheetGap;
  L.width = cols * L.thumb_width + (cols + 1) * g;
  L.height = rows * (L.thumb_height + caption) + (rows + 1) * g;
  for (int i = 0; i < count; ++i) {
    const int c = i % cols, r = i / cols;
    const int x = g + c * (L.thumb_width + g);
    const int y = g + r * (L.thumb_height + caption + g);
    L.cells.push_back({x, y, L.thumb_width, L.thumb_height});
    if (with_captions) L.captions.push_back({x, y + L.thumb_height, L.thumb_width, caption});
  }
  return L;
}

Image contactSheet(const std::vector<Image>& stills, const std::vector<std::string>& captions,
                   int columns, int thumb_width) {
  if (stills.empty()) throw RenderError("contact sheet: needs at least one still");
  for (std::size_t i = 0; i < stills.size(); ++i) {
    checkImage(stills[i], "contact sheet still " + std::to_string(i));
  }
  if (!captions.empty() && captions.size() != stills.size()) {
    throw RenderError("contact sheet: " + std::to_string(captions.size()) + " captions for " +
                      std::to_string(stills.size()) + " stills (give none or one per still)");
  }
  const ContactSheetLayout L =
      contactSheetLayout(static_cast<int>(stills.size()), stills[0].width, stills[0].height,
                         columns, thumb_width, !captions.empty());
  Image sheet;
  sheet.width = L.width;
  sheet.height = L.height;
  sheet.rgba.resize(static_cast<std::size_t>(L.width) * L.height * 4);
  for (std::size_t i = 0; i < sheet.rgba.size(); i += 4) {
    sheet.rgba[i] = sheet.rgba[i + 1] = sheet.rgba[i + 2] = kContactSheetGrey;
    sheet.rgba[i + 3] = 255;
  }
  for (std::size_t i = 0; i < stills.size(); ++i) {
    const Image& s = stills[i];
    const PixelRect& cell = L.cells[i];
    // Fit inside the cell, aspect ratio kept.
    const double scale = std::min(static_cast<double>(cell.width) / s.width,
                                  static_cast<double>(cell.height) / s.height);
    const int w = std::clamp(static_cast<int>(std::lround(s.width * scale)), 1, cell.width);
    const int h = std::clamp(static_cast<int>(std::lround(s.height * scale)), 1, cell.height);
    const Image thumb = resizeImage(s, w, h);
    const int x0 = cell.x + (cell.width - w) / 2, y0 = cell.y + (cell.height - h) / 2;
    for (int y = 0; y < h; ++y) {
      std::copy_n(thumb.rgba.data() + static_cast<std::size_t>(y) * w * 4,
                  static_cast<std::size_t>(w) * 4,
                  sheet.rgba.data() + (static_cast<std::size_t>(y0 + y) * L.width + x0) * 4);
    }
  }
  return sheet;
}

}  // namespace gesturelab::render
