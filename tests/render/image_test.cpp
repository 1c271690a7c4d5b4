// PNG stills, resizing and contact sheets.
#include "render/image.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "render/error.h"

namespace gesturelab::render {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder per test, removed afterwards.
class ImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gesturelab_image_test_" + std::string(info->name()) + "_" +
                                        std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    return names;
  }
  fs::path dir_;
};

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = r;
    img.rgba[i + 1] = g;
    img.rgba[i + 2] = b;
    img.rgba[i + 3] = 255;
  }
  return img;
}

const std::uint8_t* pixel(const Image& img, int x, int y) {
  return &img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4];
}

TEST_F(ImageTest, PngRoundTripKeepsEveryByte) {
  Image img;
  img.width = 37;  // odd sizes: rows are not padded
  img.height = 23;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      img.rgba.push_back(static_cast<std::uint8_t>(x * 7));
      img.rgba.push_back(static_cast<std::uint8_t>(y * 11));
      img.rgba.push_back(static_cast<std::uint8_t>((x * y) & 0xff));
      img.rgba.push_back(static_cast<std::uint8_t>(255 - x - y));  // alpha survives too
    }
  }
  const std::string path = (dir_ / "still.png").string();
  writePng(img, path);
  EXPECT_EQ(listing(), std::vector<std::string>{"still.png"});  // no temporary file left
  const Image back = readPng(path);
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgba, img.rgba);
  // Row 0 is the top row in both.
  EXPECT_EQ(pixel(back, 0, 0)[1], 0);
  EXPECT_EQ(pixel(back, 0, 22)[1], 22 * 11);
  // Overwriting replaces the file.
  writePng(solid(2, 2, 1, 2, 3), path);
  EXPECT_EQ(readPng(path).width, 2);
}

TEST_F(ImageTest, PngGetsTheUsualPermissions) {
  // Like every other output (0666 less the umask).
  const mode_t old = umask(022);
  const std::string path = (dir_ / "perm.png").string();
  writePng(solid(4, 4, 9, 9, 9), path);
  umask(old);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(ImageTest, WritingIntoAMissingFolderThrowsAndLeavesNothing) {
  const fs::path missing = dir_ / "no" / "such" / "dir";
  const std::string path = (missing / "x.png").string();
  try {
    writePng(solid(4, 4, 9, 9, 9), path);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageTest, AFolderAtTheTargetLeavesNoTemporaryFile) {
  // The target is a non-empty folder: refused, and nothing is left beside it.
  fs::create_directories(dir_ / "taken" / "inside");
  EXPECT_THROW(writePng(solid(4, 4, 1, 1, 1), (dir_ / "taken").string()), RenderError);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken"});
  EXPECT_TRUE(fs::is_directory(dir_ / "taken" / "inside"));
}

TEST_F(ImageTest, MalformedImagesAndFilesAreRenderErrors) {
  Image bad = solid(4, 4, 0, 0, 0);
  bad.rgba.pop_back();
  EXPECT_THROW(writePng(bad, (dir_ / "bad.png").string()), RenderError);
  EXPECT_THROW(writePng(Image{}, (dir_ / "empty.png").string()), RenderError);
  EXPECT_TRUE(listing().empty());

  const std::string missing = (dir_ / "missing.png").string();
  try {
    readPng(missing);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    EXPECT_EQ(e.subject(), missing);
  }
  try {
    readPng(dir_.string());
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), dir_.string());
  }
  const std::string text = (dir_ / "text.png").string();
  std::ofstream(text) << "not a png";
  EXPECT_THROW(readPng(text), RenderError);
}

TEST(ResizeImageTest, AveragesAreasAndKeepsSolidColours) {
  Image checker;
  checker.width = 2;
  checker.height = 2;
  checker.rgba = {0, 0, 0, 255, 200, 100, 40, 255, 200, 100, 40, 255, 0, 0, 0, 255};
  const Image one = resizeImage(checker, 1, 1);
  ASSERT_EQ(one.rgba.size(), 4u);
  EXPECT_EQ(one.rgba, (std::vector<std::uint8_t>{100, 50, 20, 255}));
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {3, 5}, {17, 9}, {40, 40}}) {
    const Image r = resizeImage(solid(13, 7, 10, 20, 30), w, h);
    ASSERT_EQ(r.width, w);
    ASSERT_EQ(r.height, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(pixel(r, x, y)[0], 10);
        ASSERT_EQ(pixel(r, x, y)[2], 30);
      }
    }
  }
  EXPECT_THROW(resizeImage(checker, 0, 1), RenderError);
}

TEST(ContactSheetTest, LayoutIsAGridWithGaps) {
  const ContactSheetLayout L = contactSheetLayout(5, 64, 48, 3, 32, false);
  const int g = kContactSheetGap;
  EXPECT_EQ(L.thumb_width, 32);
  EXPECT_EQ(L.thumb_height, 24);
  EXPECT_EQ(L.width, 3 * 32 + 4 * g);
  EXPECT_EQ(L.height, 2 * 24 + 3 * g);
  ASSERT_EQ(L.cells.size(), 5u);
  EXPECT_TRUE(L.captions.empty());
  EXPECT_EQ(L.cells[0].x, g);
  EXPECT_EQ(L.cells[0].y, g);
  EXPECT_EQ(L.cells[2].x, g + 2 * (32 + g));
  EXPECT_EQ(L.cells[3].x, g);  // row-major: the fourth still starts the second row
  EXPECT_EQ(L.cells[3].y, g + 24 + g);

  const ContactSheetLayout C = contactSheetLayout(5, 64, 48, 3, 32, true);
  EXPECT_EQ(C.height, 2 * (24 + kContactSheetCaptionHeight) + 3 * g);
  ASSERT_EQ(C.captions.size(), 5u);
  EXPECT_EQ(C.captions[4].y, C.cells[4].y + 24);
  EXPECT_EQ(C.captions[4].height, kContactSheetCaptionHeight);

  // Fewer stills than columns: the sheet is only as wide as it needs.
  EXPECT_EQ(contactSheetLayout(2, 64, 48, 4, 32, false).width, 2 * 32 + 3 * g);
  EXPECT_THROW(contactSheetLayout(0, 64, 48, 3, 32, false), RenderError);
  EXPECT_THROW(contactSheetLayout(1, 64, 48, 0, 32, false), RenderError);
  EXPECT_THROW(contactSheetLayout(1, 64, 48, 3, 0, false), RenderError);
}

TEST(ContactSheetTest, PlacesDownscaledStillsOnGrey) {
  const std::vector<Image> stills = {solid(64, 48, 255, 0, 0), solid(64, 48, 0, 255, 0),
                                     solid(64, 48, 0, 0, 255), solid(64, 48, 255, 255, 0)};
  const Image sheet = contactSheet(stills, {}, 3, 32);
  const ContactSheetLayout L = contactSheetLayout(4, 64, 48, 3, 32, false);
  ASSERT_EQ(sheet.width, L.width);
  ASSERT_EQ(sheet.height, L.height);
  ASSERT_EQ(sheet.rgba.size(), static_cast<std::size_t>(L.width) * L.height * 4);
  for (std::size_t i = 0; i < stills.size(); ++i) {
    const PixelRect& c = L.cells[i];
    for (const auto& [x, y] :
         std::vector<std::pair<int, int>>{{c.x, c.y},
                                          {c.x + c.width - 1, c.y + c.height - 1},
                                          {c.x + c.width / 2, c.y + c.height / 2}}) {
      EXPECT_EQ(std::vector<std::uint8_t>(pixel(sheet, x, y), pixel(sheet, x, y) + 4),
                std::vector<std::uint8_t>(pixel(stills[i], 0, 0), pixel(stills[i], 0, 0) + 4))
          << "still " << i << " at " << x << "," << y;
    }
  }
  // Gaps and the empty sixth cell are grey.
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{
           {0, 0}, {L.cells[0].x + 32, L.cells[0].y + 5}, {L.width - 1, L.height - 1}}) {
    EXPECT_EQ(pixel(sheet, x, y)[0], kContactSheetGrey) << x << "," << y;
    EXPECT_EQ(pixel(sheet, x, y)[1], kContactSheetGrey);
    EXPECT_EQ(pixel(sheet, x, y)[3], 255);
  }
}

TEST(ContactSheetTest, KeepsAspectRatioOfOddStillsAndChecksCaptions) {
  // A tall still in a wide cell is fitted and centred: grey on both sides.
  const std::vector<Image> stills = {solid(64, 48, 10, 10, 10), solid(24, 48, 250, 250, 250)};
  const Image sheet = contactSheet(stills, {"a", "b"}, 2, 32);
  const ContactSheetLayout L = contactSheetLayout(2, 64, 48, 2, 32, true);
  ASSERT_EQ(sheet.height, L.height);
  const PixelRect& c = L.cells[1];  // 32 x 24 cell, the still becomes 12 x 24
  EXPECT_EQ(pixel(sheet, c.x + 16, c.y + 12)[0], 250);
  EXPECT_EQ(pixel(sheet, c.x + 1, c.y + 12)[0], kContactSheetGrey);
  EXPECT_EQ(pixel(sheet, c.x + 30, c.y + 12)[0], kContactSheetGrey);
  // The caption strip is reserved (grey here: labels belong to the composite module).
  EXPECT_EQ(pixel(sheet, L.captions[0].x + 3, L.captions[0].y + 3)[0], kContactSheetGrey);

  EXPECT_THROW(contactSheet(stills, {"only one"}, 2, 32), RenderError);
  EXPECT_THROW(contactSheet({}, {}, 2, 32), RenderError);
  Image broken = solid(4, 4, 0, 0, 0);
  broken.rgba.resize(3);
  EXPECT_THROW(contactSheet({broken}, {}, 2, 32), RenderError);
}

}  // namespace
}  // namespace gesturelab::render
