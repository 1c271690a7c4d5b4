// 8-bit RGBA images, PNG stills (libpng) and contact sheets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gesturelab::render {

// Row 0 is the top row; 4 bytes per pixel (R, G, B, A), rows tightly packed:
// rgba.size() == width * height * 4.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

// Writes `img` as an 8-bit RGBA PNG through a base::AtomicFile: `path` is replaced only when the
// file is complete, so a failure leaves nothing new on disk. Throws RenderError naming `path`
// (missing folder, unwritable file, malformed image).
void writePng(const Image& img, const std::string& path);

// Reads any PNG libpng understands (grey, palette, 16-bit, ...) converted to 8-bit RGBA.
// Throws RenderError naming `path`.
Image readPng(const std::string& path);

// Area-average (box filter) resampling to width x height (both >= 1); also upsamples.
// Throws RenderError for a malformed image or a non-positive size.
Image resizeImage(const Image& src, int width, int height);

// Where contactSheet() puts things, pixel rectangles (x, y = top-left, y down).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};
struct ContactSheetLayout {
  int width = 0, height = 0;
  int thumb_width = 0, thumb_height = 0;  // the cell size of one thumbnail
  std::vector<PixelRect> cells;           // per still, row-major: the thumbnail cell
  std::vector<PixelRect> captions;        // per still, the caption strip under its cell; empty
                                          // when the sheet has no captions
};
inline constexpr int kContactSheetGap = 8;             // px between and around the cells
inline constexpr int kContactSheetCaptionHeight = 24;  // px, caption strip under each cell
inline constexpr std::uint8_t kContactSheetGrey = 72;  // background R = G = B

// Layout of a sheet of `count` stills in `columns` columns (fewer when there are fewer stills).
// Cells are thumb_width wide and as tall as the first still's aspect ratio makes them
// (still_width x still_height). Throws RenderError for count < 1, columns < 1, thumb_width < 1 or
// a non-positive still size.
ContactSheetLayout contactSheetLayout(int count, int still_width, int still_height, int columns,
                                      int thumb_width, bool with_captions);

// A grid of the stills, downscaled (area average) to fit their cells with aspect ratio kept and
// centred, row-major, on a grey background (kContactSheetGrey, opaque). `captions` is empty or
// has one entry per still: with captions, a caption strip is reserved under each cell (see
// contactSheetLayout) but no text is drawn here — labels belong to the composite module, which
// can draw into ContactSheetLayout::captions. Throws RenderError for malformed stills, a
// captions count that matches neither 0 nor stills.size(), or a bad layout argument.
Image contactSheet(const std::vector<Image>& stills, const std::vector<std::string>& captions,
                   int columns, int thumb_width);

}  // namespace gesturelab::render
