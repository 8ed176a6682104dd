#include "sim/render/bitmap_font.h"

#include <gtest/gtest.h>

#include "sim/render/overlay.h"

namespace rehearse::sim {
namespace {

constexpr std::array<uint8_t, 4> kBlack{0, 0, 0, 255};

// The picture of `text` at scale 1 as rows of '#' and '.'.
std::vector<std::string> Ascii(const std::string& text) {
  Image image = Image::Filled(TextWidth(text, 1), kGlyphHeight, kBlack);
  DrawText(&image, 0, 0, text, 1, {255, 255, 255});
  std::vector<std::string> rows;
  for (int y = 0; y < image.height; ++y) {
    std::string row;
    for (int x = 0; x < image.width; ++x) row += image.Pixel(x, y)[0] == 255 ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

TEST(BitmapFontTest, DrawsGlyphsPixelForPixel) {
  const std::vector<std::string> expected = {
      ".###..####.", "#...#.#...#", "#...#.#...#", "#...#.####.",
      "#####.#...#", "#...#.#...#", "#...#.####.",
  };
  EXPECT_EQ(Ascii("AB"), expected);
}

TEST(BitmapFontTest, EveryPrintableCharacterHasItsOwnGlyph) {
  for (int a = 33; a <= 126; ++a) {
    EXPECT_NE(Glyph(static_cast<char>(a)), Glyph(' ')) << static_cast<char>(a);
    for (int b = a + 1; b <= 126; ++b) {
      EXPECT_NE(Glyph(static_cast<char>(a)), Glyph(static_cast<char>(b)))
          << static_cast<char>(a) << " and " << static_cast<char>(b) << " look the same";
    }
  }
  // Bytes outside printable ASCII (UTF-8 included) show as '?'.
  EXPECT_EQ(Glyph('\xc3'), Glyph('?'));
  EXPECT_EQ(Glyph('\n'), Glyph('?'));
}

TEST(BitmapFontTest, ScaleAndClipping) {
  EXPECT_EQ(TextWidth("", 2), 0);
  EXPECT_EQ(TextWidth("ab", 1), 11);
  EXPECT_EQ(TextWidth("ab", 3), 33);
  Image image = Image::Filled(8, 8, kBlack);
  // Drawn partly outside: no crash, the inside part is drawn.
  DrawText(&image, -3, -3, "W", 2, {255, 255, 255});
  int lit = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] == 255 ? 1 : 0;
  EXPECT_GT(lit, 0);
}

TEST(BitmapFontTest, WrapsAtSpacesAndCutsLongWords) {
  EXPECT_EQ(WrapText("the quick brown fox", 10),
            (std::vector<std::string>{"the quick", "brown fox"}));
  EXPECT_EQ(WrapText("abcdefghijkl xy", 5), (std::vector<std::string>{"abcde", "fghij", "kl xy"}));
  EXPECT_EQ(WrapText("one\ntwo  three", 20), (std::vector<std::string>{"one", "two three"}));
  EXPECT_TRUE(WrapText("", 10).empty());
}

TEST(OverlayTest, DrawsTimeSubtitleAndVerdictWhereTheyBelong) {
  const Image blank = Image::Filled(320, 240, {128, 128, 128, 255});
  Image image = blank;
  DrawOverlay({}, &image);
  EXPECT_EQ(image.Hash(), blank.Hash()) << "an empty overlay draws nothing";

  FrameOverlay overlay;
  overlay.time_s = 2.5;
  Image timed = blank;
  DrawOverlay(overlay, &timed);
  // Something white in the top-left corner, nothing at the bottom.
  bool white_top_left = false;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 80; ++x) white_top_left |= timed.Pixel(x, y)[0] == 255;
  }
  EXPECT_TRUE(white_top_left);
  EXPECT_EQ(timed.Pixel(160, 230), blank.Pixel(160, 230));

  overlay.subtitle = "Nice to meet you";
  overlay.verdict = "joint limit";
  Image full = blank;
  DrawOverlay(overlay, &full);
  bool white_bottom = false;
  bool red_top_right = false;
  for (int y = 200; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) white_bottom |= full.Pixel(x, y)[0] == 255;
  }
  for (int y = 0; y < 20; ++y) {
    for (int x = 240; x < 320; ++x) {
      const auto p = full.Pixel(x, y);
      red_top_right |= p[0] > 200 && p[1] < 80;
    }
  }
  EXPECT_TRUE(white_bottom);
  EXPECT_TRUE(red_top_right);
}

}  // namespace
}  // namespace rehearse::sim
